/*
 * yaml_opencv.c - (in progress)
 */
#include "internal.h"

typedef int cc_placeholder_yaml_opencv;
