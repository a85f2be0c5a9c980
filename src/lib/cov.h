/*
 * cov.h - the covariance a calibration keeps (design §4.13).  Internal:
 * the refinement forms it, cc_project_cov uses it (cov.c).
 */
#ifndef CCI_COV_H
#define CCI_COV_H

#include "camcal.h"

/*
 * B = H^-1 B for an nf x nf symmetric positive definite H with the arrow
 * shape of design §4.5 (ns shared parameters, then blocks of 6), both
 * triangles given, column-major; H is destroyed.  B is nf x nrhs,
 * column-major.  0, or -1 when a block is not positive definite (or
 * memory fails).
 */
int cci_cov_arrow_solve(double *H, int nf, int ns, double *B, int nrhs);
/* The same in two steps: factor H in place (0, or -1 as above), then
   B = H^-1 B with the factor, as often as needed. */
int cci_cov_arrow_factor(double *H, int nf, int ns);
int cci_cov_arrow_apply(const double *H, int nf, int ns, double *B,
                        int nrhs);
/*
 * The reciprocal 1-norm condition number of H from its factor and
 * anorm = |H|_1, estimated as LAPACK's dpocon does (Higham's dlacn2, its
 * solves by blocks); 0, or -1 when a solve or memory fails.
 */
int cci_cov_arrow_rcond(const double *H, int nf, int ns, double anorm,
                        double *rc);

/*
 * Whether C (n x n, row-major) can be a covariance (design §4.13): 0;
 * 1 not symmetric at (*bi, *bj); 2 a negative or non-finite diagonal at
 * *bi; 3 not positive semidefinite, *eig the smallest eigenvalue of the
 * correlation matrix; 4 the variance at *bi is zero but the covariance
 * at (*bi, *bj) is not (not positive semidefinite either); -1 a size
 * out of range.
 */
int cci_cov_validate(const double *C, int n, int *bi, int *bj, double *eig);

/*
 * C (n x n, row-major) with the negative eigenvalues of its correlation
 * matrix set to 0, for a covariance that rounding left a little below
 * positive semidefinite (a nearly singular J^T J).  0, or -1 when LAPACK
 * fails.
 */
int cci_cov_make_psd(double *C, int n);

#endif
