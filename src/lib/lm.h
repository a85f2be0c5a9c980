/*
 * lm.h - the solver's internal entry point (lm.c).
 */
#ifndef CCI_LM_H
#define CCI_LM_H

#include "camcal.h"

/*
 * cc_lm_solve, and in normal form (A not NULL, n x n, column-major) the
 * J^T J the callback accumulated at the solution p: the last accepted
 * point's, bit for bit what the callback would give there again.  With
 * arrow structure only its blocks are set; the rest is zero.  A is left
 * alone when the start itself fails (info->reason CC_LM_BAD_START).
 */
cc_status cci_lm_solve(const cc_lm_problem *pb, double *p,
                       const cc_lm_params *par, void *work, double *cov,
                       double *A, cc_lm_info *info);

#endif
