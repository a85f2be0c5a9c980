/*
 * model.h - the camera model as parameter blocks, its residuals and their
 * analytic Jacobian (design §3).  Internal: used by the refinement, the
 * reprojection figures and the tests.
 *
 * A view's parameters are three blocks:
 *   intrinsics  [alpha, beta, theta, x0, y0]              CC_NI = 5
 *   distortion  the model's slots in file order (distort.h):
 *               fp [kappa1, kappa2, kappa3], brown [k1, k2, p1, p2, k3],
 *               rational and the extras OpenCV's 14, fisheye [k1..k4]
 *                                                         CC_ND = 14
 *   pose        [w (3), t (3)]: camera point = exp([w]x) R0 P + t,
 *               with R0 a reference rotation (the linear estimate), so
 *               that w stays small and far from the rotation vector's
 *               singularities                             CC_NPOSE = 6
 * Several views share the first two blocks and each has its own pose.
 */
#ifndef CCI_MODEL_H
#define CCI_MODEL_H

#include "camcal.h"
#include "distort.h"

enum { CC_NI = 5, CC_NPOSE = 6, CC_NVIEW = CC_NI + CC_ND + CC_NPOSE };

/* Column offsets in a point's Jacobian row. */
enum { CC_J_IN = 0, CC_J_DIST = CC_NI, CC_J_POSE = CC_NI + CC_ND };

/*
 * R0 is the reference rotation, 9 entries row-major; dflags the extra
 * terms (CC_DIST_THIN_PRISM, CC_DIST_TILT) of brown and rational.
 * Residual r = observed - predicted pixel of one correspondence, and when
 * J is not NULL its 2 x CC_NVIEW Jacobian dr/d(intr, dist, pose), row-major
 * (the distortion columns past the model's slot count are not written).
 * Returns 0, or -1 when the point is outside the model's domain (not in
 * front of the camera; for fisheye, at or past the fold).
 */
int cci_model_residual(cc_dist_model dm, unsigned dflags,
                       const double intr[CC_NI], const double dist[CC_ND],
                       const double pose[CC_NPOSE], const double *R0,
                       const cc_corr *c, double r[2], double J[2][CC_NVIEW]);

/*
 * A view's constants, computed once per evaluation rather than per point:
 * the prepared distortion; the camera point is exp([w]x) R0 P' + t with
 * P' = s (P - c), the world point in the frame the refinement works in
 * (design §4.10; c = 0 and s = 1 after cci_model_prepare_shared, which is
 * the world frame itself); R = exp([w]x) R0, the rotation's left
 * Jacobian, K's entries and their derivatives.  cci_model_residual() is
 * cci_model_prepare() followed by cci_model_residual_v().  Views that
 * share intrinsics and distortion prepare them once
 * (cci_model_prepare_shared) and set each pose (cci_model_set_pose).
 */
typedef struct {
	cci_dist d;
	double R[3][3], t[3], Jl[3][3];
	double k5[5], dk5[5][3]; /* (fx, s, fy, cx, cy), d k5 / d(alpha,
	                            beta, theta) */
	double K[3][3];          /* the same as a matrix, (1.14) */
	double c[3], s;          /* the world frame the pose acts on:
	                            P' = s (P - c) (0 and 1 unless set) */
} cci_model_view;

void cci_model_prepare(cc_dist_model dm, unsigned dflags,
                       const double intr[CC_NI], const double dist[CC_ND],
                       const double pose[CC_NPOSE], const double *R0,
                       cci_model_view *v);
void cci_model_prepare_shared(cc_dist_model dm, unsigned dflags,
                              const double intr[CC_NI],
                              const double dist[CC_ND], cci_model_view *v);
void cci_model_set_pose(cci_model_view *v, const double pose[CC_NPOSE],
                        const double *R0);
int cci_model_residual_v(const cci_model_view *v, const cc_corr *c,
                         double r[2], double J[2][CC_NVIEW]);
/*
 * The projection p of camera-frame point Xc through cam's intrinsics and
 * distortion (cc_project without the pose), and its Jacobian: columns
 * [0, CC_NI) by (alpha, beta, theta in radians, x0, y0), the next CC_ND
 * by the distortion slots (0 past the model's), the last 3 by Xc
 * (design §4.13).  0, or -1 outside the model's domain.
 */
enum { CCI_NJP = CC_NI + CC_ND + 3 };
int cci_project_jac(const cc_camera *cam, const double Xc[3], double p[2],
                    double J[2][CCI_NJP]);
/*
 * A board's warp (design §4.12): board point (X, Y, 0) of a board whose
 * corners span [0, extent[0]] x [0, extent[1]] moves to Z = k[0] b[0] +
 * k[1] b[1] with b = (1 - xn^2, 1 - yn^2), xn = 2 X / extent[0] - 1,
 * yn = 2 Y / extent[1] - 1 (mrcal's calobject_warp).  cci_warp_basis
 * gives b; cci_model_residual_warp is cci_model_residual_v of the warped
 * point, with (when J and Jw are not NULL) the 2 x 2 Jacobian Jw =
 * dr/d(k0, k1) besides J.
 */
void cci_warp_basis(const double extent[2], const cc_corr *c, double b[2]);
int cci_model_residual_warp(const cci_model_view *v, const double extent[2],
                            const double k[2], const cc_corr *c,
                            double r[2], double J[2][CC_NVIEW],
                            double Jw[2][2]);
/* The view of a camera: its intrinsics, distortion and pose R, t. */
void cci_model_prepare_camera(const cc_camera *cam, cci_model_view *v);

/*
 * fp, projecting a new point: the distorted normalised radius r_d with
 * lambda(r_d^2) r_d = r_ideal, by Newton (distort.c).  Returns 0, or -1
 * when there is no root on the monotone branch of the polynomial.
 */
int cci_fp_undistort_radius(const double kappa[3], double r_ideal,
                            double *r_d);

#endif
