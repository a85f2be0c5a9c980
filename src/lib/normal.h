/*
 * normal.h - one view's points into the normal equations by blocks
 * (normal.c).  Internal.
 */
#ifndef CCI_NORMAL_H
#define CCI_NORMAL_H

#include "model.h"

/* Whether cci_normal_view takes the view's lens model: fp, and brown and
   rational without the thin prism and the tilt. */
int cci_normal_fast(const cci_model_view *mv);

/*
 * The n points pts (those whose mask byte is set; mask may be NULL) of
 * the view mv: cost += sum |r|^2 and, when A is not NULL, A += J^T J
 * (its upper triangle, leading dimension lda) and g += J^T r over the m
 * columns col[] of the model's Jacobian layout (CC_J_*).  The rows of A
 * below the diagonal, up to the next multiple of 4, are scratch.  0, or
 * -1 when a point leaves the model's domain (behind the camera, on a
 * rational pole).
 */
int cci_normal_view(const cci_model_view *mv, const cc_corr *pts,
                    const unsigned char *mask, size_t n, int m,
                    const int *col, int lda, double *A, double *g,
                    double *cost);

#endif
