/*
 * camcal.h - geometric camera calibration (Forsyth & Ponce, ch. 1).
 *
 * The one public header of libcamcal.  Equation numbers (1.x) refer to
 * the chapter.  Conventions used throughout:
 *   - small geometric matrices are C arrays, row-major: double M[3][4];
 *     such arguments are never modified unless the comment says so (they
 *     are not declared const: C99 cannot pass double[3][4] as const);
 *   - work matrices handed to LAPACK are column-major (LAPACK_COL_MAJOR);
 *   - a function that can fail returns a cc_status and fills the cc_error
 *     the caller passes (which may be NULL) with where and why; the few
 *     that cannot fail (or, like cc_lm_solve, have no error record) say so;
 *   - pointers a result keeps into the caller's memory are named as such;
 *   - nothing here prints, exits or keeps global state.
 * design §n refers to doc/design.md, the project's reference of the
 * mathematics and algorithms; camcal(5) specifies the files.
 */
#ifndef CAMCAL_H
#define CAMCAL_H

#include <stddef.h>
#include <stdio.h>

#define CAMCAL_VERSION "0.1.0"

/* ------------------------------------------------------------------ */
/* Status and errors                                                   */

typedef enum {
	CC_OK = 0,
	CC_ERR_NOMEM,      /* out of memory */
	CC_ERR_IO,         /* a read or write failed */
	CC_ERR_PARSE,      /* a malformed input line */
	CC_ERR_TOOFEW,     /* fewer points than the method needs */
	CC_ERR_DEGENERATE, /* the points do not determine the camera */
	CC_ERR_NUMERIC,    /* a numerical failure (LAPACK, non-finite) */
	CC_ERR_NOCONV,     /* the solver did not converge */
	CC_ERR_FORMAT,     /* a camera file is malformed */
	CC_ERR_UNSUPPORTED,/* the camera cannot be written in that format */
	CC_ERR_LIMIT,      /* the input exceeds a documented limit */
	CC_ERR_INVAL       /* an invalid argument */
} cc_status;

/* A human-readable name of the status; never NULL. */
const char *cc_strerror(cc_status s);

/*
 * What a caller can do about a failure, when the library knows: a front
 * end turns it into advice (which option to use); the message itself
 * describes the problem.
 */
typedef enum {
	CC_WHY_NONE = 0,
	CC_WHY_COPLANAR,   /* one view of a plane: calibrate several jointly */
	CC_WHY_LAYOUT,     /* the file layout cannot hold the camera's model */
	CC_WHY_IMAGE_SIZE, /* the file layout needs the image size */
	CC_WHY_NOT_RIG     /* cc_rig_read: the file is not a rig's layout (one
	                      camera's file, not YAML): read it as a camera */
} cc_why;

/*
 * Where and why something failed.  `where` is a file name (or "<stdin>"),
 * `line` the 1-based line number or 0 when it does not apply (LONG_MAX
 * for any line past it: 2^31 - 1 where long is 32 bits), `msg` the
 * explanation, `why` its kind when the caller can act on it.  Warnings
 * (non-fatal) accumulate in `warn`, '\n'-separated.  Zero it before use.
 */
typedef struct {
	char where[256];
	long line;
	char msg[512];
	cc_why why;
	char warn[1024];
} cc_error;

/* ------------------------------------------------------------------ */
/* Correspondences (io.c)                                              */

/* One correspondence: world point (X, Y, Z) and its pixel (x, y). */
typedef struct {
	double X, Y, Z;
	double x, y;
} cc_corr;

/* A growable array of correspondences; zero-initialise before use. */
typedef struct {
	cc_corr *p;
	size_t n, cap;
} cc_points;

/*
 * Largest number of points accepted from one input, and by one
 * calibration (cc_calibrate's n, cc_calibrate_joint's views together):
 * CC_ERR_LIMIT past it.  The bound keeps every size computed from it in
 * range on 32-bit systems too.
 */
#define CC_MAX_POINTS ((size_t)50000000)

/*
 * Read `X Y Z x y` lines from f (design §1) and append them to pts.  `name`
 * is used in messages.  On error pts is left as it was before the call.
 */
cc_status cc_points_read(FILE *f, const char *name, cc_points *pts,
                         cc_error *err);
/* As cc_points_read on the file at path; "-" is standard input. */
cc_status cc_points_load(const char *path, cc_points *pts, cc_error *err);
/*
 * The reader underneath: a table of numbers, a row a line, with the same
 * rules (comments, separators, CRLF; a header, which must name as many
 * columns as the first data row has, and the coordinates' own names in
 * the order X Y Z x y, design §1).  ncol > 0 requires exactly
 * that many columns (cols names them in messages); 0 accepts any number up
 * to CC_TABLE_MAXCOL.  fn is called for every data row with its k values
 * and line number (LONG_MAX past it, as in cc_error); a status other than CC_OK stops the read and is
 * returned (fn fills err).
 */
#define CC_TABLE_MAXCOL 64
typedef cc_status (*cc_row_fn)(const double *v, int k, long line, void *ctx,
                               cc_error *err);
cc_status cc_table_read(FILE *f, const char *name, int ncol,
                        const char *cols, cc_row_fn fn, void *ctx,
                        cc_error *err);
/* Release the array; pts becomes empty.  NULL is a no-op. */
void cc_points_free(cc_points *pts);

/* ------------------------------------------------------------------ */
/* Planar boards and corner detectors (board.c)                        */

/*
 * A chessboard's inner corners (or a grid of dots): cols x rows of them,
 * square world units apart, on the plane Z = 0.
 */
typedef struct {
	int cols, rows;
	double square;
} cc_board;

/* CC_OK, or CC_ERR_INVAL for a board of fewer than 2 x 2 corners, more
   than 10000 a side, or a square that is not positive. */
cc_status cc_board_check(const cc_board *b, cc_error *err);
/*
 * Corner k's object point: (square (k mod cols), square (k div cols), 0),
 * row-major with the column fastest, as OpenCV's findChessboardCorners and
 * mrgingham list the corners.  Cannot fail.
 */
void cc_board_corner(const cc_board *b, size_t k, double P[3]);
/*
 * One view of board b from f: "x y" lines, the detector's order (what
 * np.savetxt writes of OpenCV's corners), exactly cols x rows of them
 * (else CC_ERR_PARSE naming the count), appended to pts as
 * correspondences with their object points.  On error pts is as it was.
 */
cc_status cc_board_read_xy(FILE *f, const char *name, const cc_board *b,
                           cc_points *pts, cc_error *err);
/*
 * mrgingham's corners.vnl (mrcal's too): "image x y [level]" lines, the
 * rows of an image together, "image - - -" where no board was found; #
 * starts a comment (the "# filename x y level" header).  fn is called for
 * each image in order: with its cols x rows correspondences, or with
 * pts NULL and n 0 when the image has no board; its status other than
 * CC_OK stops the read.  An image with another number of corners is
 * CC_ERR_PARSE naming it.
 */
typedef cc_status (*cc_board_view_fn)(const char *image, const cc_corr *pts,
                                      size_t n, void *ctx, cc_error *err);
cc_status cc_board_read_vnl(FILE *f, const char *name, const cc_board *b,
                            cc_board_view_fn fn, void *ctx, cc_error *err);
/*
 * A board's warp (model.c, design §4.12; mrcal's calobject_warp): each
 * board point (X, Y, 0) of a board whose corners span [0, extent[0]] x
 * [0, extent[1]] ((cols - 1) square by (rows - 1) square) moves to
 * Z += k[0] (1 - xn^2) + k[1] (1 - yn^2), xn = 2 X / extent[0] - 1,
 * yn = 2 Y / extent[1] - 1: a bow of k[0] along the rows and k[1] along
 * the columns at the centre, 0 at the edges, in world units.  Applied to
 * n points in place (what a joint calibration with warp predicts).
 */
void cc_board_warp(const double extent[2], const double k[2], cc_corr *pts,
                   size_t n);

/* ------------------------------------------------------------------ */
/* Linear calibration: DLT (dlt.c)                                     */

#define CC_DLT_NO_NORMALIZE 1u /* solve the chapter's raw system (1.24) */

typedef struct {
	double M[3][4];   /* projection matrix, scaled so that ||a3|| = 1 */
	double sv[12];    /* singular values of the (reduced) system, desc. */
	double cond;      /* sv[0] / sv[10]: conditioning of the solution */
	double gap;       /* sv[11] / sv[10]: 0 for exact data */
	double planarity; /* smallest / largest singular value of the
	                     centred 3D points (0 = coplanar) */
	int normalized;   /* 1 when Hartley normalisation was used */
} cc_dlt_result;

/*
 * Estimate M from n >= 6 correspondences (§1.3.1).  Memory does not grow
 * with n: the 2n x 12 system is reduced by blocks to a 12 x 12 triangle.
 * Refuses coplanar, collinear, coincident and otherwise rank-deficient
 * sets with CC_ERR_DEGENERATE and a reason in err.
 */
cc_status cc_dlt(const cc_corr *pts, size_t n, unsigned flags,
                 cc_dlt_result *res, cc_error *err);

/* ------------------------------------------------------------------ */
/* Cameras (camera.c, decompose.c)                                     */

/*
 * The lens models (design §3.3-§3.8, camcal(1) "Which lens model"):
 *   fp        the chapter's radial model (1.31)-(1.32);
 *   brown     OpenCV's plumb_bob: k1 k2 p1 p2 k3;
 *   rational  OpenCV's CALIB_RATIONAL_MODEL, ROS rational_polynomial:
 *             k1 k2 p1 p2 k3 k4 k5 k6 (k4..k6 divide);
 *   fisheye   Kannala-Brandt as cv::fisheye, ROS equidistant, Kalibr
 *             equi: theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8),
 *             valid beyond 90 degrees off the axis.
 */
typedef enum {
	CC_DIST_NONE = 0, CC_DIST_FP, CC_DIST_BROWN, CC_DIST_RATIONAL,
	CC_DIST_FISHEYE
} cc_dist_model;

/* The most coefficients a model has: OpenCV's 14. */
#define CC_DIST_MAXK 14

/* Extra terms of brown and rational (cc_distortion.flags). */
#define CC_DIST_THIN_PRISM 1u /* s1 s2 s3 s4: OpenCV's 12 coefficients */
#define CC_DIST_TILT       2u /* tau_x tau_y: OpenCV's 14 coefficients */

/*
 * Distortion.  k holds the coefficients in the order the files write
 * them (cc_dist_coef_name names slot j):
 *   fp:       kappa_1 .. kappa_nrad (design §3.3);
 *   brown:    k1 k2 p1 p2 k3, OpenCV's order; with thin prism or tilt
 *             OpenCV's 12 or 14 slots, k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3
 *             s4 tau_x tau_y, with k4 = k5 = k6 = 0;
 *   rational: the same slots, k4..k6 in use (8, 12 or 14 of them);
 *   fisheye:  k1 k2 k3 k4.
 * Unused slots are 0.  cc_dist_count() is how many a file holds.
 */
typedef struct {
	cc_dist_model model;
	int nrad;       /* radial terms in use: fp, brown, rational 0..3
	                   (rational: k1..kN with k4..k(N+3)), fisheye 0..4 */
	int tangential; /* brown, rational: p1, p2 in use */
	double k[CC_DIST_MAXK];
	unsigned flags; /* CC_DIST_THIN_PRISM, CC_DIST_TILT (brown, rational):
	                   the slots the camera has */
} cc_distortion;

/*
 * Intrinsics of (1.14): magnifications in pixels (beta < 0 for mirrored
 * axes), the angle between the image axes in degrees (90 exactly means no
 * skew, and gives an exactly zero K[0][1]), the principal point in pixels.
 */
typedef struct {
	double alpha, beta, theta_deg;
	double x0, y0;
} cc_intrinsics;

typedef struct {
	cc_intrinsics in;
	cc_distortion dist;
	double R[3][3]; /* world to camera, a proper rotation */
	double t[3];    /* in world units */
	int mirrored;   /* pixel frame mirrored relative to the world */
	int width, height; /* image size in pixels, 0 when unknown */
} cc_camera;

/* Theorem 1 diagnostics of a 3x4 matrix, each scale-free. */
typedef struct {
	double det_a;      /* det A / (|a1||a2||a3|), in [-1, 1]: 0 = not a camera */
	double skew_resid; /* (a1xa3).(a2xa3) / (|a1xa3||a2xa3|): 0 = no skew */
	double aspect_resid; /* (|a1xa3|-|a2xa3|)/(|a1xa3|+|a2xa3|) when the
	                        skew is 0: 0 = unit aspect */
	size_t behind;     /* points behind the camera (0 when none given) */
} cc_diag;

/* The calibration matrix K of (1.14). */
void cc_camera_K(const cc_intrinsics *in, double K[3][3]);
/* The 3x4 matrix K (R t), scaled so that ||a3|| = 1. */
void cc_camera_M(const cc_camera *cam, double M[3][4]);
/* The camera centre O = -R^T t. */
void cc_camera_center(const cc_camera *cam, double O[3]);
/*
 * The normalised image point K^-1 (x, y, 1) of pixel p, skew included,
 * distortion not (the ray's direction is (xn[0], xn[1], 1)).
 */
void cc_camera_ray(const cc_intrinsics *in, const double p[2],
                   double xn[2]);
/* Theorem 1 diagnostics of M. */
void cc_diagnose(double M[3][4], cc_diag *d);

/*
 * Decompose M into K, R, t by (1.27)-(1.30).  When pts is not NULL, the
 * sign epsilon puts the majority of the points in front of the camera and
 * d->behind counts the others; otherwise the world origin is taken to be
 * in front (t3 > 0).  A mirrored pixel frame gives beta < 0 and
 * mirrored = 1, with a camera that reproduces M.  Distortion is none.
 */
cc_status cc_decompose(double M[3][4], const cc_corr *pts, size_t n,
                       cc_camera *cam, cc_diag *d, cc_error *err);

/*
 * Project world point P through cam, distortion included.  Returns
 * CC_ERR_NUMERIC when P is not in the model's domain: on or behind the
 * camera plane (all models but fisheye), where the fp distortion cannot
 * be inverted, at a pole of the rational model, where the tilted
 * sensor's depth is not positive, or (fisheye) at or past the angle
 * where the model folds (cc_dist_fold).  A fisheye camera projects points behind
 * the camera plane as long as they are inside that angle.
 */
cc_status cc_project(const cc_camera *cam, const double P[3], double p[2]);

/*
 * The inverse of cc_project without the pose: the unit ray (X, Y, Z) of
 * the camera frame that projects to pixel p, by K^-1 (skew included) and
 * cc_undistort_ray (design §3.9: converged to 1e-12 max(1, |x_d|) in
 * normalised units).
 * A fisheye pixel past 90 degrees gives Z < 0.  CC_ERR_NUMERIC for a
 * pixel that is not finite, past the fold of the model or where the
 * inverse does not converge; CC_ERR_INVAL for a model that does not
 * exist.  The world ray is the centre cc_camera_center and R^T ray.
 */
cc_status cc_unproject(const cc_camera *cam, const double p[2],
                       double ray[3]);

/*
 * The residual observed - predicted pixel of one correspondence under cam.
 * For fp cameras lambda comes from the observed pixel (design §3), as in the
 * refinement.  CC_ERR_NUMERIC when the point is not in front of cam.
 */
cc_status cc_residual(const cc_camera *cam, const cc_corr *c, double r[2]);

/* ------------------------------------------------------------------ */
/* Lens distortion (distort.c): design §3.3-§3.8                       */

/* "none", "fp", "brown", "rational", "fisheye" (camcal(5)); NULL if bad. */
const char *cc_dist_name(cc_dist_model m);
/* The inverse of cc_dist_name; CC_ERR_INVAL for another word. */
cc_status cc_dist_parse(const char *s, cc_dist_model *m);
/*
 * How many coefficients d has, in file order: fp nrad, brown 5, rational
 * 8, either 12 with CC_DIST_THIN_PRISM and 14 with CC_DIST_TILT, fisheye
 * 4, none 0.
 */
int cc_dist_count(const cc_distortion *d);
/*
 * The name of slot j of model m ("k1", "p2", "s3", "tau_x", "kappa1"),
 * as camcal(5) and info write it; NULL past the model's last slot.
 */
const char *cc_dist_coef_name(cc_dist_model m, int j);
/* The slot of a coefficient name for model m, or -1. */
int cc_dist_coef_index(cc_dist_model m, const char *name);

/*
 * The distortion of an ideal normalised point xn = (X/Z, Y/Z) of the
 * camera frame: the distorted normalised point xd, to which K applies
 * (design §3).  CC_ERR_NUMERIC outside the model's domain (cc_project).
 * For fisheye, xn is the ray (xn, 1): rays at or past 90 degrees have no
 * normalised point (use the ray forms below).
 */
cc_status cc_distort(const cc_distortion *d, const double xn[2],
                     double xd[2]);
/*
 * The inverse: the ideal normalised point xn whose distortion is xd,
 * by a converged Newton iteration (design §3.9): |D(xn) - xd| <= 1e-12
 * max(1, |xd|) in normalised units, on the branch of the model that starts at the
 * optical axis.  CC_ERR_NUMERIC where there is none: past the fold of
 * the model (cc_dist_fold), where Newton does not converge, and for a
 * fisheye ray at or past 90 degrees (cc_undistort_ray gives it).
 * xn may be xd.
 */
cc_status cc_undistort(const cc_distortion *d, const double xd[2],
                       double xn[2]);
/*
 * The same as a unit ray (X, Y, Z) of the camera frame, defined for
 * every fisheye angle before the fold (Z <= 0 past 90 degrees).
 */
cc_status cc_undistort_ray(const cc_distortion *d, const double xd[2],
                           double ray[3]);
/* Distortion of a camera-frame direction X (any length, fisheye: any
   angle before the fold). */
cc_status cc_distort_ray(const cc_distortion *d, const double X[3],
                         double xd[2]);
/*
 * Where the model stops being invertible (design §3.9), in *limit:
 * fisheye, the angle off the optical axis in radians where theta_d stops
 * increasing (pi when it never does before); fp, brown and rational, the
 * radius of the ideal normalised point where the radial part r rad(r)
 * stops increasing or the rational denominator vanishes (HUGE_VAL when
 * neither happens); none: HUGE_VAL.  Tangential, thin-prism and tilt
 * terms are judged point by point (cc_undistort).  CC_ERR_INVAL for a
 * model that does not exist.
 */
cc_status cc_dist_fold(const cc_distortion *d, double *limit);

/* Rotation vector (axis times angle) <-> rotation matrix. */
void cc_rodrigues(const double w[3], double R[3][3]);
/* R: 9 entries, row-major (&R[0][0] of a double[3][3]). */
void cc_rotation_log(const double *R, double w[3]);

/* Reprojection errors (design §5) of cam, distortion included. */
#define CC_NWORST 5 /* the worst points a cc_reproj lists */
typedef struct {
	size_t index;    /* in the points given (a view's, for a view) */
	double err;      /* its error, pixels */
} cc_worst;
typedef struct {
	size_t n;
	double rms, max; /* pixels */
	double sse;      /* sum of squared errors, pixels^2 */
	size_t failed;   /* points that could not be projected */
	cc_worst worst[CC_NWORST]; /* the largest errors, descending (ties:
	                    the earlier point first) */
	int nworst;      /* how many: min(CC_NWORST, points projected) */
} cc_reproj;
void cc_reprojection(const cc_camera *cam, const cc_corr *pts, size_t n,
                     cc_reproj *out);
/* Reprojection errors of a plain projection matrix. */
void cc_reprojection_M(double M[3][4], const cc_corr *pts, size_t n,
                       cc_reproj *out);

/* ------------------------------------------------------------------ */
/* Levenberg-Marquardt (lm.c) - generic, knows nothing of cameras      */

/*
 * Dense form: fill r (m residuals) at p and, when J is not NULL, the m x n
 * Jacobian dr/dp, column-major (J[i + m*j]).  Return 0, or non-zero when p
 * is outside the model's domain (the step is then rejected).
 */
typedef int (*cc_lm_residual_fn)(const double *p, double *r, double *J,
                                 void *ctx);
/*
 * Normal-equation form, for problems too large for a stored Jacobian:
 * set *sse = sum r^2 at p and, when JtJ is not NULL, accumulate the n x n
 * matrix J^T J (column-major, both triangles) and Jtr = J^T r.  Same return
 * convention.
 */
typedef int (*cc_lm_normal_fn)(const double *p, double *sse, double *JtJ,
                               double *Jtr, void *ctx);

typedef struct {
	int n;                      /* parameters */
	int m;                      /* residuals (>= n) */
	cc_lm_residual_fn residual; /* exactly one of residual / normal */
	cc_lm_normal_fn normal;
	void *ctx;
	/*
	 * Optional arrow structure of J^T J (normal form only): the first
	 * arrow_shared parameters couple to all, the rest come in blocks of
	 * arrow_block that couple only to themselves and the shared ones (a
	 * pose per view).  When set (and there are two blocks or more),
	 * steps eliminate the blocks (Schur complement) instead of factoring
	 * the whole matrix, and cov receives only its leading shared block
	 * (the rest is zero).  The solver then zeroes only the blocks
	 * before each call: the callback must leave the rest of JtJ alone
	 * (it stays zero).  Zero for a dense problem.
	 */
	int arrow_shared, arrow_block;
} cc_lm_problem;

typedef struct {
	int max_iter; /* trial steps, accepted or not (default 200) */
	double xtol;  /* relative step ||D dp|| <= xtol (||D p|| + xtol) (1e-10) */
	double ftol;  /* relative SSE change, actual and predicted (1e-14) */
	double gtol;  /* max cosine between r and a column of J (1e-12) */
	double tau;   /* initial damping, relative to the scaled J^T J (1e-3) */
	double max_step; /* a step with ||D dp|| > max_step ||D p|| counts as
	                    failed (10; 0: no bound) */
} cc_lm_params;

typedef enum {
	CC_LM_SMALL_STEP = 0,
	CC_LM_SMALL_COST_CHANGE,
	CC_LM_SMALL_GRADIENT,
	CC_LM_ZERO_RESIDUAL,
	CC_LM_MAX_ITER,
	CC_LM_NO_PROGRESS, /* damping overflowed: no step reduces the cost */
	CC_LM_BAD_START,   /* the callback failed at the starting point */
	CC_LM_NUMERIC      /* a LAPACK failure or a non-finite value */
} cc_lm_reason;

typedef struct {
	cc_lm_reason reason;
	int converged;   /* reason is one of the first four */
	int iterations;  /* trial steps taken */
	int jacobians;   /* Jacobian evaluations */
	double sse0;     /* sum of squares at the start */
	double sse;      /* and at the solution */
	int cov_ok;      /* the covariance was computed (J^T J invertible) */
} cc_lm_info;

/* The documented defaults above. */
cc_lm_params cc_lm_default_params(void);
/* Short, stable name of a reason, e.g. "small_step". */
const char *cc_lm_reason_str(cc_lm_reason r);
/*
 * Bytes of workspace cc_lm_solve needs for this problem; 0 when the
 * problem is invalid or its workspace has more bytes than size_t counts
 * (m x n x 8 past 4 GiB on a 32-bit system), never a wrapped size.
 */
size_t cc_lm_worksize(const cc_lm_problem *pb);
/*
 * Minimise sum r(p)^2 from p (n values, overwritten by the solution).
 * work: cc_lm_worksize() bytes aligned for double, or NULL to let the
 * solver allocate it once.  cov: NULL, or n x n column-major, receives
 * sigma^2 (J^T J)^-1 with sigma^2 = SSE / (m - n) at the solution.
 * Returns CC_OK when the run ended (see info->converged); CC_ERR_INVAL for
 * an invalid problem (n < 1, n > INT_MAX / 2, m < n, not exactly one
 * callback, or an arrow structure whose blocks do not tile the
 * parameters, or with the dense form); CC_ERR_LIMIT when its workspace
 * cannot be sized (cc_lm_worksize 0 for a valid problem); CC_ERR_NOMEM.  The solver is generic and has no error record:
 * the status is the whole report.
 */
cc_status cc_lm_solve(const cc_lm_problem *pb, double *p,
                      const cc_lm_params *par, void *work, double *cov,
                      cc_lm_info *info);

/* ------------------------------------------------------------------ */
/* Affine cameras (affine.c): §1.2.5, Theorem 2                        */

/*
 * One weak-perspective solution of (1.22).  For a perspective camera
 * K (R t) with reference depth Z_r, scale = (beta / sin theta) / Z_r,
 * k = alpha sin(theta) / beta and s = -alpha cos(theta) / beta: K2 of
 * the chapter with its (2, 2) entry pulled out into the scale.
 */
typedef struct {
	double k;       /* aspect ratio, > 0 */
	double s;       /* skew, dimensionless (0: rectangular pixels) */
	double scale;   /* 1/Z_r in pixels per world unit; either sign */
	double R[3][3]; /* rows r1, r2 are R2; r3 = r1 x r2, so R is a proper
	                   rotation (r3 is not observable: any completion
	                   reproduces M, this one has det +1) */
	double t2[2];   /* first two coordinates of t, world units */
} cc_affine_wp;

/*
 * An affine camera fitted to correspondences, with both weak-perspective
 * forms.  wp has scale > 0 (the reference point in front, Z_r > 0);
 * wp_alt is the other sign of Theorem 2: scale, R2 and t2 negated, k, s
 * and r3 unchanged (the camera turned by pi about its optical axis).
 */
typedef struct {
	double M[2][4];     /* (A b): p = A P + b, pixels */
	double sv[2];       /* singular values of A, descending */
	double planarity;   /* smallest / largest singular value of the
	                       centred 3D points (0 = coplanar), as in DLT */
	double rms, max;    /* reprojection error of M on the fitted points,
	                       pixels (design §5: per point, Euclidean) */
	cc_affine_wp wp;    /* scale > 0 */
	cc_affine_wp wp_alt;/* scale < 0 */
	double rebuild;     /* largest relative difference between M and the
	                       M rebuilt from wp or wp_alt (<= CC_AFFINE_TOL) */
} cc_affine;

/* A decomposition must reproduce M to this relative accuracy. */
#define CC_AFFINE_TOL 1e-12

/*
 * Fit M to n >= 4 non-coplanar correspondences by linear least squares
 * (Hartley-normalised, memory constant in n), decompose it, and record
 * the reprojection error.  CC_ERR_TOOFEW below 4 points;
 * CC_ERR_DEGENERATE, with the reason in err, for coincident, collinear or
 * coplanar 3D points, identical pixels, or an A of rank below 2;
 * CC_ERR_INVAL for non-finite input; CC_ERR_NUMERIC when LAPACK fails or
 * a decomposition does not reproduce M.  A nearly coplanar set is fitted
 * with a warning in err->warn.  err may be NULL.
 */
cc_status cc_affine_fit(const cc_corr *pts, size_t n, cc_affine *a,
                        cc_error *err);

/*
 * The two weak-perspective forms of an affine matrix M (not modified):
 * wp with scale > 0, alt with scale < 0 (alt may be NULL).  Both are
 * checked to rebuild M within CC_AFFINE_TOL; *rebuild (may be NULL)
 * receives the worst relative difference.  CC_ERR_DEGENERATE when A has
 * rank below 2 (sigma2 / sigma1 < 1e-10), CC_ERR_INVAL for non-finite M,
 * CC_ERR_NUMERIC when a form does not rebuild M.
 */
cc_status cc_affine_decompose(double M[2][4], cc_affine_wp *wp,
                              cc_affine_wp *alt, double *rebuild,
                              cc_error *err);

/* M = scale [k s; 0 1] (R2 t2) of (1.22). */
void cc_affine_wp_M(const cc_affine_wp *w, double M[2][4]);

/* p = A P + b: pixel of world point P (never fails: no depth). */
void cc_affine_project(const cc_affine *a, const double P[3], double p[2]);

/*
 * RMS and max (design §5) of the per-point Euclidean residual of a->M on
 * n points, pixels; both 0 when n = 0.  rms or max may be NULL.
 */
void cc_affine_reprojection(const cc_affine *a, const cc_corr *pts,
                            size_t n, double *rms, double *max);

/* ------------------------------------------------------------------ */
/* Calibration (calib.c)                                               */

#define CC_FIX_SKEW   1u /* theta = 90 degrees */
#define CC_FIX_RATIO 2u /* alpha = |beta|: unit aspect ratio */
#define CC_FIX_CENTER 4u /* x0, y0 stay at their initial values */

typedef enum { CC_LOSS_NONE = 0, CC_LOSS_HUBER, CC_LOSS_CAUCHY } cc_loss;

typedef struct {
	int affine;               /* fit an affine camera (design §6) instead */
	unsigned dlt_flags;       /* CC_DLT_* */
	int nonlinear;            /* 0: linear only */
	cc_dist_model dist;       /* model refined (nonlinear only) */
	int nrad;                 /* radial terms: 0..3, fisheye 0..4 (see
	                             cc_distortion.nrad) */
	int tangential;           /* p1, p2: brown and rational only */
	unsigned dist_flags;      /* CC_DIST_THIN_PRISM, CC_DIST_TILT: brown
	                             and rational only; their terms are free */
	unsigned dist_fix;        /* bit j: slot j (cc_dist_coef_name) stays
	                             0, as OpenCV's CALIB_FIX_K1.. flags */
	unsigned fix;             /* CC_FIX_* */
	cc_lm_params lm;
	/* robustness (all off by default) */
	cc_loss loss;             /* robust loss on each point's error */
	double loss_scale;        /* its scale in pixels; 0 (the default):
	                             0.95 x the robust RMS point error,
	                             iterated (1 px with reject, ransac or
	                             joint calibration) */
	double reject;            /* > 0: drop points whose error exceeds
	                             reject x the robust RMS point error
	                             (1.2011 x the median), refit, until the
	                             kept set is stable */
	int ransac;               /* RANSAC DLT over 6-point samples first
	                             (at most 20000 samples, design §8.4) */
	unsigned long seed;       /* its generator's seed (default 1) */
	double ransac_threshold;  /* its inlier threshold in pixels (2) */
	/*
	 * NULL (the default), or called by RANSAC as it draws samples, for
	 * a front end's progress display: done samples of total (the
	 * current number needed, which falls as the consensus grows; at
	 * most 20000).  Called every 64 samples and after each sample
	 * scored on all the points (done < total), then once at the end
	 * with done == total, also when RANSAC fails.  That can be
	 * thousands of times a second: throttle what you print.
	 */
	void (*progress)(void *ctx, long done, long total);
	void *progress_ctx;       /* its first argument */
	/*
	 * NULL, or n bytes (the points of all views, in order, for joint
	 * calibration) that receive 1 for each point kept and 0 for each
	 * rejected (reject, ransac); cc_calib.inliers (and each view's
	 * inliers) then point here.
	 */
	unsigned char *inliers;
	/*
	 * Joint calibration of a board (cc_board_warp): both > 0 to refine
	 * the board's warp k, shared by every view, with the camera; 0 (the
	 * default) for a flat board.  Every view's points must be the
	 * board's (X, Y, 0).
	 */
	double warp_extent[2];
	/*
	 * 1: a start to be refined again (cc_calibrate_rig's own camera
	 * fits): no probe of the linearisation at +-2 sigma nor the
	 * restarts it drives (design §4.7), no kept covariance.  0 (the
	 * default): the full uncertainty.
	 */
	int quick;
} cc_calib_opts;

/* Parameters that can carry a 1-sigma; the index into cc_calib.sigma. */
enum {
	CC_P_ALPHA, CC_P_BETA, CC_P_THETA, CC_P_X0, CC_P_Y0,
	CC_P_D0, /* distortion slot j is CC_P_D0 + j, j < CC_DIST_MAXK */
	CC_P_COUNT = CC_P_D0 + CC_DIST_MAXK
};

/*
 * The covariance of a calibration's free parameters (design §4.13), in
 * the parameters camcal(5)'s `covariance` names: the intrinsics
 * (alpha, beta, theta in radians, x0, y0: CC_P_ALPHA..CC_P_Y0), the
 * distortion slots (CC_P_D0 + j) and, when the camera has a pose, a
 * perturbation of it: R' = exp([r]x) R (r = CC_P_RX..CC_P_RZ, radians)
 * and t' = t + dt (CC_P_TX..CC_P_TZ, world units).  For a joint
 * calibration the pose rows are not view 1's own but the mean shift of
 * the views' frames that the projection uncertainty needs (design
 * §4.13).  Fixed parameters have no row; with unit aspect alpha and beta
 * both have one, their rows equal up to sign.
 */
enum { CC_P_RX = CC_P_COUNT, CC_P_RY, CC_P_RZ, CC_P_TX, CC_P_TY, CC_P_TZ,
       CC_P_ALL };
typedef struct {
	int n;              /* rows, 0 when there is no covariance */
	int idx[CC_P_ALL];  /* the parameter of each row, ascending */
	double C[CC_P_ALL * CC_P_ALL]; /* n x n, row-major, symmetric */
} cc_covariance;

/*
 * The name of parameter i (CC_P_*, CC_P_RX..CC_P_TZ) of a camera with
 * distortion model m, as camcal(5) writes it: "alpha", "beta",
 * "theta_rad", "x0", "y0", the coefficient names, "rx".."tz"; NULL for a
 * slot the model does not have.
 */
const char *cc_param_name(cc_dist_model m, int i);

/*
 * A calibration result.  Which fields hold what:
 *   always:       cam.width, cam.height (the caller's), final, ninput,
 *                 camera_name;
 *   perspective (affine == 0):
 *                 cam; has_pose (1 after cc_calibrate; 0 for a camera
 *                 file without R, t); dlt, diag, linear (the linear
 *                 estimate; dlt.sv[0] == 0 when there was none, as in a
 *                 file from OpenCV or ROS);
 *     nonlinear:  lm, sigma, sigma_fy, sigma_hat, cov, nfree;
 *     robust:     nrejected, inliers (reject / RANSAC), ransac_iterations,
 *                 loss, loss_scale;
 *     joint:      nviews, views, view_names (cc_calibrate_joint); cam
 *                 then carries view 1's pose; warp, warp_k, warp_sigma,
 *                 warp_extent with opts.warp_extent;
 *   affine (affine == 1): aff, final; cam holds no camera.
 * inliers, views and view_names point into the caller's memory (the
 * options' inliers buffer, cc_calibrate_joint's vres, names the caller
 * sets): the result does not own them and is valid while they are.  A
 * result read from a camera file owns them instead (cc_calib_free).
 */
typedef struct {
	cc_camera cam;
	cc_dlt_result dlt;
	cc_diag diag;          /* Theorem 1 diagnostics of the DLT's M */
	cc_reproj linear;      /* reprojection of the linear camera */
	cc_reproj final;       /* and of the returned camera, over the
	                          points kept */
	size_t ninput;         /* points given: kept and rejected */
	int nonlinear;
	cc_lm_info lm;
	double sigma[CC_P_COUNT]; /* 1 sigma (theta in radians); < 0: fixed */
	double sigma_fy;       /* 1 sigma of K[1][1] = beta / sin(theta) */
	double sigma_hat;      /* sqrt(SSE / (2n - p)) in pixels */
	cc_covariance cov;     /* of the free parameters; cov.n = 0: none */
	int nfree;             /* free parameters p */
	int has_pose;          /* R, t are known (not for files without) */
	size_t nrejected;      /* points dropped by reject / ransac */
	const unsigned char *inliers; /* opts.inliers (caller's), or NULL */
	int ransac_iterations; /* samples drawn */
	int affine;            /* an affine camera (model affine): see aff */
	cc_affine aff;
	cc_loss loss;          /* the robust loss used */
	double loss_scale;     /* and its scale, pixels */
	char camera_name[256]; /* from a ROS file, else empty */
	int nviews;            /* joint calibration: the views' results */
	const struct cc_view_result *views; /* caller's vres */
	const char *const *view_names; /* caller's; may be NULL */
	int warp;              /* the board's warp was refined: */
	double warp_k[2];      /* its k (cc_board_warp), world units */
	double warp_sigma[2];  /* their 1 sigma; < 0: unknown */
	double warp_extent[2]; /* the board's extent it applies to */
	void *owned;           /* what cc_camera_read allocated for the views,
	                          their names and the kept-point masks:
	                          released by cc_calib_free */
} cc_calib;

/*
 * Release what a result owns (a camera file's views, names and masks;
 * results of cc_calibrate own nothing) and empty those pointers.  NULL is
 * a no-op.  Cannot fail.
 */
void cc_calib_free(cc_calib *c);

/*
 * The pixel p of point P and its first-order covariance S (Sxx, Sxy,
 * Syy, pixels^2) from c->cov (design §4.13): P is a world point of
 * c->cam's pose, or with camera_frame a point of the camera frame.  With
 * pose rows in c->cov the pose's share (a joint calibration's: the
 * shift of the reference frame) is included; without, only the lens's.
 * J (may be NULL) receives d p / d(parameter of row k) in J[0][k],
 * J[1][k].  CC_ERR_INVAL when c has no covariance, CC_ERR_NUMERIC
 * where cc_project fails.
 */
cc_status cc_project_cov(const cc_calib *c, const double P[3],
                         int camera_frame, double p[2], double S[3],
                         double J[2][CC_P_ALL]);

/* Defaults: normalised DLT, nonlinear with fp, 2 radial terms. */
cc_calib_opts cc_calib_default_opts(void);
/*
 * Select model m with the terms its usual tools free by default:
 * fp and brown camcal's 2 radial terms, no tangential (as before);
 * rational all eight (OpenCV's CALIB_RATIONAL_MODEL: 3 radial pairs and
 * p1, p2); fisheye k1..k4 (cv::fisheye::calibrate).  dist_flags and
 * dist_fix are cleared.  For rational the solver's max_iter becomes at
 * least 1000: its valley takes 100 to 450 trial steps on typical data.
 */
void cc_calib_opts_dist(cc_calib_opts *o, cc_dist_model m);
/*
 * Check options before any work: CC_ERR_INVAL, with the reason, for a
 * value out of range or a combination that cannot apply (tangential terms
 * without brown or rational, thin prism or tilt without them, a fixed
 * slot the model does not have; an affine camera with outlier options or
 * several views; joint calibration (nviews > 0) linear only or with
 * RANSAC; fisheye linear only or with RANSAC: a fisheye lens breaks the
 * DLT).  nviews is 0 for cc_calibrate.  cc_calibrate and
 * cc_calibrate_joint call it too.
 */
cc_status cc_calib_check(const cc_calib_opts *o, int nviews, cc_error *err);
/*
 * Calibrate from n correspondences: DLT (or RANSAC over DLTs),
 * decomposition and (if asked) LM refinement, with outlier rejection when
 * asked.  A fisheye camera starts instead from the radial alignment of
 * design §3.10 (no DLT figures).  The fit figures are over the points
 * kept.  Fails with
 * CC_ERR_NOCONV when the refinement does not converge rather than return
 * an unrefined camera as refined; CC_ERR_LIMIT for n > CC_MAX_POINTS.
 */
cc_status cc_calibrate(const cc_corr *pts, size_t n, const cc_calib_opts *o,
                       cc_calib *out, cc_error *err);

/* ------------------------------------------------------------------ */
/* Several views of one camera (joint.c)                               */

/* One view: its correspondences (a 3D rig, or a plane: any plane). */
typedef struct {
	const cc_corr *pts;
	size_t n;
} cc_view_data;

typedef struct cc_view_result {
	cc_camera cam;  /* the shared intrinsics and distortion, its pose */
	cc_reproj fit;  /* its errors under the joint camera, over the points
	                   kept */
	int planar;     /* initialised by a homography */
	size_t n;       /* its points, kept and rejected */
	const unsigned char *inliers; /* NULL, or n bytes (1 kept, 0
	                   rejected): a slice of the caller's opts.inliers */
} cc_view_result;

/*
 * Calibrate one camera from several views: shared intrinsics and
 * distortion, a pose each, refined together (the LM eliminates the poses
 * by Schur complement).  Non-planar views start from their DLT; if all are
 * planar, K comes from Zhang's closed form (3 views, 2 with
 * CC_FIX_SKEW).  A fisheye camera starts from design §3.10 for all
 * views, planar or not.  vres has nviews entries; out->views points to it and
 * out->cam carries the intrinsics with view 1's pose.  The options are
 * those of cc_calibrate except affine, ransac and linear-only.  The views
 * together hold at most CC_MAX_POINTS points (CC_ERR_LIMIT).
 */
cc_status cc_calibrate_joint(const cc_view_data *views, int nviews,
                             const cc_calib_opts *o, cc_calib *out,
                             cc_view_result *vres, cc_error *err);

/* ------------------------------------------------------------------ */
/* Camera files (camfile.c, yaml_camcal.c, yaml_opencv.c, yaml_ros.c)  */

typedef enum {
	CC_FMT_CAMCAL = 0, CC_FMT_OPENCV, CC_FMT_ROS, CC_FMT_KALIBR
} cc_format;

/* "camcal", "opencv", "ros" or "kalibr" to a format; CC_ERR_INVAL
   otherwise. */
cc_status cc_format_parse(const char *s, cc_format *fmt);
const char *cc_format_name(cc_format fmt);

/* Largest image width or height accepted from a camera file, in pixels. */
#define CC_MAX_SIDE 1000000

/*
 * Whether a calibration with options o can be written in layout fmt,
 * decided before calibrating: CC_OK, or the refusal cc_camera_write would
 * give (CC_ERR_UNSUPPORTED for skew not fixed at 90 degrees, fp terms or
 * an affine camera in OpenCV or ROS; CC_ERR_INVAL for ROS without the
 * image size, width x height in pixels, 0 when unknown).
 */
cc_status cc_format_check_opts(cc_format fmt, const cc_calib_opts *o,
                               int width, int height, cc_error *err);

/*
 * Write a calibration result as a camera file.  camera_name is used by the
 * ROS layout (NULL: c->camera_name, or "camera" when that is empty).
 * CC_ERR_UNSUPPORTED, with a message saying how to get a compatible
 * camera, when the format cannot hold the camera exactly (skew, the fp
 * model or an affine camera in OpenCV or ROS): terms are never dropped.
 * An affine camera (c->affine) is written as camcal "model: affine" with
 * its 2x4 matrix and both weak-perspective forms.  Numbers are written
 * with %.17g, so that reading them back gives the same doubles.
 */
cc_status cc_camera_write(FILE *f, const cc_calib *c, cc_format fmt,
                          const char *camera_name, cc_error *err);
/* The camcal layout of camcal(5). */
cc_status cc_yaml_write_camcal(FILE *f, const cc_calib *c, cc_error *err);
/*
 * OpenCV FileStorage YAML, as OpenCV's calibration sample writes it:
 * image_width and image_height (when known), fisheye_model: 1 for a
 * fisheye camera, camera_matrix and distortion_coefficients as
 * !!opencv-matrix (1 x 5 k1 k2 p1 p2 k3, none being five zeros; 1 x 8,
 * 12 or 14 for rational, thin prism and tilt; 4 x 1 k1..k4 for fisheye,
 * whose K may carry cv::fisheye's skew fx alpha), avg_reprojection_error
 * (when known).
 */
cc_status cc_yaml_write_opencv(FILE *f, const cc_calib *c, cc_error *err);
/*
 * ROS camera_info YAML (plumb_bob, rational_polynomial or equidistant;
 * rectification I, projection [K | 0]).  CC_ERR_INVAL when the image
 * size is unknown: ROS needs it.  ROS has no skew, thin-prism or tilt
 * terms (CC_ERR_UNSUPPORTED).
 */
cc_status cc_yaml_write_ros(FILE *f, const cc_calib *c,
                            const char *camera_name, cc_error *err);
/*
 * Kalibr camchain YAML: cam0 with camera_model pinhole, intrinsics [fu,
 * fv, pu, pv], distortion_model radtan (k1 k2 p1 p2: brown with k3 = 0),
 * equidistant (fisheye) or none, distortion_coeffs, resolution [w, h].
 * CC_ERR_INVAL when the image size is unknown; CC_ERR_UNSUPPORTED for
 * skew, k3, the fp, rational, thin-prism and tilt terms, an affine
 * camera.
 */
cc_status cc_yaml_write_kalibr(FILE *f, const cc_calib *c, cc_error *err);

/*
 * Read a camera file of any of the four formats, told apart by its keys:
 * `camcal` (camcal), camera_matrix tagged !!opencv-matrix (OpenCV),
 * camera_matrix, distortion_model or projection_matrix untagged (ROS), a
 * mapping cam0 (or cam1 ..: a Kalibr camchain, whose cam0 is read).
 * name is used in messages.  *fmt (fmt may be NULL) receives the format.
 *
 * Filled: cam.in (theta_deg = 90 exactly when K01 = 0), cam.dist (from
 * OpenCV: fisheye with fisheye_model 1, else by the coefficient count: 4
 * and 5 brown, 8 rational, 12 and 14 rational with thin prism (and tilt),
 * or brown when k4..k6 are 0; from ROS: plumb_bob brown,
 * rational_polynomial rational, equidistant fisheye; from Kalibr: radtan
 * brown (k3 = 0), equidistant fisheye, none; nrad and tangential
 * those of the nonzero terms), cam.width and height (0 when unknown),
 * cam.mirrored, final.rms
 * and final.n when the file has them, camera_name; from a camcal file also
 * R, t (has_pose = 1 when present), the fit, the uncertainty and the DLT
 * figures it holds, so that writing it again gives the same bytes.
 * Without a pose R = I, t = 0 and has_pose = 0; a missing sigma is -1.
 *
 * A malformed file (wrong types or shapes, missing keys, non-finite
 * numbers, aliases, duplicate keys, a K that disagrees with the camcal
 * intrinsics, an R that is not a rotation) is CC_ERR_FORMAT; one larger
 * than 1 MiB, nested more than 32 deep or with a mapping of more than 256
 * keys CC_ERR_LIMIT; a camera camcal cannot hold (a newer version, an
 * unknown ROS distortion model) CC_ERR_UNSUPPORTED.  An affine camcal
 * file is read (c->affine, c->aff).  err names
 * the file, the line and the key.  On error *c is left as it was.
 */
cc_status cc_camera_read(FILE *f, const char *name, cc_calib *c,
                         cc_format *fmt, cc_error *err);
/* As cc_camera_read on the file at path; "-" is standard input. */
cc_status cc_camera_load(const char *path, cc_calib *c, cc_format *fmt,
                         cc_error *err);

/* ------------------------------------------------------------------ */
/* Residual plot (svg.c)                                               */

/*
 * An SVG picture like the chapter's Figures 1.18-1.19: the image frame,
 * observed points as circles, reprojected points as dots, residual vectors
 * magnified by a stated factor, the RMS in the title.  kept (NULL: all)
 * marks the points the fit kept (cc_calib.inliers): the rejected ones are
 * grey crosses, and the title and the magnification are the kept ones'.
 */
cc_status cc_svg_write(FILE *f, const cc_camera *cam, const cc_corr *pts,
                       size_t n, const unsigned char *kept, cc_error *err);
/*
 * The same for an affine camera (model affine): predictions A P + b, the
 * image width x height (0 x 0: unknown, the frame of the points).
 */
cc_status cc_svg_write_affine(FILE *f, const cc_affine *a, int width,
                              int height, const cc_corr *pts, size_t n,
                              cc_error *err);
/* The same for a joint calibration: one panel per view, stacked. */
cc_status cc_svg_write_views(FILE *f, const cc_view_result *vr,
                             const cc_view_data *d, int nviews, cc_error *err);

/* The difference of two cameras' projections (cc_camera_diff). */
typedef struct {
	double rms, max;   /* pixels, over the nodes compared */
	double max_at[2];  /* the node of the largest difference */
	int n, skipped;    /* nodes compared; those without a ray or pixel */
	double R[3][3];    /* B's camera frame from A's, b = R a (I unfitted) */
	double w[3];       /* its rotation vector, radians */
} cc_diff;

/*
 * How differently cameras a and b project (design §4.14): for each
 * node (i w / (n - 1), j h / (n - 1)) of an n x n grid over a's image
 * (a->width, a->height, needed), a's ray of the pixel, turned by R, is
 * projected through b's intrinsics and distortion (their poses are not
 * used), and d[j n + i] receives its distance from the node in pixels
 * (NAN where a has no ray or b no pixel).  With fit, R is the rotation
 * that best aligns a's rays with b's over the grid (least squares,
 * Kabsch), which removes the part of the difference that is only the
 * orientation of the camera frame; without, R = I.  CC_ERR_INVAL for
 * n < 2 or no image size, CC_ERR_NUMERIC when no node compares.
 */
cc_status cc_camera_diff(const cc_camera *a, const cc_camera *b, int n,
                         int fit, double *d, cc_diff *out, cc_error *err);

/*
 * A figure over the image as a heat map (`info --sigma-map`, `diff`):
 * val holds n x n values (n >= 2) at the pixels (i w / (n - 1),
 * j h / (n - 1)), row j after row, non-finite (drawn grey) where there is
 * none; a logarithmic colour scale with its bar labelled unit; the
 * observed pixels of pts (may be NULL) on top.  cam gives the image size,
 * which is needed (CC_ERR_INVAL without), and whether it is mirrored.
 */
cc_status cc_svg_write_map(FILE *f, const cc_camera *cam, int n,
                           const double *val, const cc_corr *pts,
                           size_t npts, const char *title, const char *unit,
                           cc_error *err);

/* ------------------------------------------------------------------ */
/* Several cameras on one rig (rig.c, rectify.c, rig files)            */

/* Most cameras of a rig, and the longest camera name. */
#define CC_RIG_MAXCAMS 16
#define CC_RIG_NAMELEN 64

/*
 * One camera's input: its views of the target, one per instant of the
 * rig (views[i].n == 0 where it did not see the target then), its
 * options (model, fixed terms and the solver's limits of its own
 * calibration; no outlier rejection, robust loss, RANSAC or warp) and its
 * image size (0 x 0 when unknown).  The rig's refinement takes the
 * reference camera's limits, with the largest max_iter of any camera.
 */
typedef struct {
	const char *name;
	const cc_view_data *views;
	cc_calib_opts opts;
	int width, height;
} cc_rig_input;

/*
 * Stereo rectification of two cameras, as OpenCV's stereoRectify defines
 * it.  R1, R2 turn each camera's frame into its rectified frame; P1, P2
 * are the rectified cameras (P2[0][3] = -fx B, or P2[1][3] for a
 * vertical pair); Q maps (x, y, disparity, 1) to homogeneous 3D points
 * of the first rectified frame.  E and F are the pair's essential and
 * fundamental matrices (x2^T F x1 = 0, F[2][2] = 1 when it is not 0).
 */
typedef struct {
	double R1[3][3], R2[3][3];
	double P1[3][4], P2[3][4];
	double Q[4][4];
	double E[3][3], F[3][3];
	double alpha;      /* as asked: -1 no scaling, 0 only valid pixels,
	                      1 all pixels kept, between: in between */
	int width, height; /* the rectified images' size */
	int vertical;      /* 1: one camera above the other */
	/*
	 * 1: a corner or grid pixel the rectification samples is past a
	 * lens's fold (a fitted lens that folds before the image's corners,
	 * where no point was seen); it was taken where its line to the
	 * principal point meets the fold.  Not written to files.
	 */
	int folded;
} cc_stereo_rect;

/* One camera of a calibrated rig. */
typedef struct {
	char name[CC_RIG_NAMELEN];
	/*
	 * Intrinsics, distortion and image size; R, t carry this camera's
	 * frame from the reference camera's (camera 0): x = R x_ref + t
	 * (I and 0 for the reference itself).
	 */
	cc_camera cam;
	double sigma[CC_P_COUNT]; /* 1 sigma (theta in radians); < 0 fixed */
	double sigma_fy;
	/* 1 sigma of R (the rotation r of R' = exp([r]x) R, radians) and
	   of t, as CC_P_RX..CC_P_TZ; < 0 for the reference */
	double sigma_pose[6];
	double baseline;       /* |c|, its centre's distance from the
	                          reference's, in the target's units */
	double sigma_baseline; /* its 1 sigma; < 0 for the reference */
	/* its intrinsics, distortion and pose rows (R, t above), without
	   the correlations with the other cameras */
	cc_covariance cov;
	cc_reproj fit;         /* its errors over its views */
	int nviews;            /* instants it saw */
	int planar;            /* its views are planar (a board) */
} cc_rig_camera;

typedef struct {
	int ncams;
	cc_rig_camera cams[CC_RIG_MAXCAMS];
	int ninstants;      /* instants some camera saw (target poses) */
	cc_lm_info lm;
	double sigma_hat;   /* per coordinate, pixels */
	cc_reproj final;    /* over every camera's points */
	int nfree;
	size_t used;        /* points used, over all cameras */
	int rectified;      /* rect holds cameras 0 and 1's rectification */
	cc_stereo_rect rect;
} cc_rig;

/*
 * Calibrate a rig of ncams cameras (2 to CC_RIG_MAXCAMS) that saw one
 * target at ninstants instants: one set of intrinsics and distortion per
 * camera, one pose of the target per instant, one fixed transform per
 * camera from the reference (in[0]), refined together by one LM that
 * eliminates the instants' poses by Schur complement.  Each camera
 * starts from its own joint calibration, each transform from the median
 * of the instants' relative poses.  Every camera must share an instant
 * with the reference.  board (NULL, or ninstants entries) receives the
 * target's pose at each instant in the reference frame, x_ref = R P + t,
 * as a 3 x 4 [R | t] (zeros for an instant no camera saw).
 */
cc_status cc_calibrate_rig(const cc_rig_input *in, int ncams, int ninstants,
                           cc_rig *out, double (*board)[3][4],
                           cc_error *err);

/*
 * Rectify two cameras: c1 and c2 give the intrinsics, the distortion
 * and the image size (c1's; c2's must be the same or unknown); R, T
 * carry camera 2's frame from camera 1's (x2 = R x1 + T).  alpha as in
 * cc_stereo_rect; width x height the rectified images' size (0 x 0: the
 * input's).  CC_ERR_INVAL without an image size, for alpha outside -1
 * or [0, 1], or T = 0.
 */
cc_status cc_stereo_rectify(const cc_camera *c1, const cc_camera *c2,
                            const double R[3][3], const double T[3],
                            double alpha, int width, int height,
                            cc_stereo_rect *out, cc_error *err);

/*
 * A rig's camera as a calibration result (intrinsics, distortion, the
 * pose from the reference frame, sigma, covariance, fit), for the
 * commands that take one camera.  k < r->ncams.  The reference's
 * covariance has no pose rows (its transform is fixed): to write it as a
 * camera file with a pose, which camcal(5) wants to have them, add six
 * zero rows rx..tz (the command line does).
 */
void cc_rig_camera_calib(const cc_rig *r, int k, cc_calib *c);
/* The camera called name, or -1. */
int cc_rig_find(const cc_rig *r, const char *name);

/*
 * Write a rig: the camcal layout holds every camera, its transform from
 * the reference, sigma and covariance, and the rectification; opencv
 * writes OpenCV's stereo file (two cameras: M1 D1 M2 D2 R T E F, and R1
 * R2 P1 P2 Q when rectified); kalibr a camchain, cam0..camN with
 * T_cn_cnm1; ros the camera_info of camera cam alone, with its
 * rectification and projection (P2 with Tx = -fx B).  cam is used by
 * ros only.
 */
cc_status cc_rig_write(FILE *f, const cc_rig *r, cc_format fmt, int cam,
                       cc_error *err);
/*
 * Read a rig file of the camcal, opencv (stereo) or kalibr (camchain)
 * layouts; CC_ERR_FORMAT (naming file, line and key) for a file that is
 * not one (err->why CC_WHY_NOT_RIG: a camera file, say, or not YAML),
 * or a rig's that is malformed.  What the layout does not hold is zero or -1
 * (sigma).
 */
cc_status cc_rig_read(FILE *f, const char *name, cc_rig *r, cc_format *fmt,
                      cc_error *err);
/* As cc_rig_read on the file at path; "-" is standard input. */
cc_status cc_rig_load(const char *path, cc_rig *r, cc_format *fmt,
                      cc_error *err);

#endif
