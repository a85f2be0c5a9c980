/*
 * rig.h - the rig's refinement (rig.c).  Internal: for the tests.
 */
#ifndef CCI_RIG_H
#define CCI_RIG_H

#include "camcal.h"

/*
 * The largest relative difference between the analytic J^T r of the
 * rig's cost and the central differences of the cost, over every
 * parameter, at the rig's start moved by shift (relative) off the
 * minimum; -1 when the start fails.
 */
double cci_rig_gradient_error(const cc_rig_input *in, int ncams, int ninst,
                              double shift);

#endif
