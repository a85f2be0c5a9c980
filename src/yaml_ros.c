/*
 * yaml_ros.c - (in progress)
 */
#include "internal.h"

typedef int cc_placeholder_yaml_ros;
