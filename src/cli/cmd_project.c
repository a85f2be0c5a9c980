/*
 * cmd_project.c - `camcal project`: 3D points through a camera file, a
 * streaming filter: a line out for each line in, in constant memory.
 * With --sigma each pixel is followed by its first-order 1-sigma ellipse
 * (design §4.13): sx sy rho.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd.h"
#include "imagemap.h"
#include "output.h"

enum { O_NAN = 256, O_CFRAME, O_VIEW, O_SIGMA, O_CAMERA };

static const struct option longopts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "nan", no_argument, NULL, O_NAN },
	{ "camera-frame", no_argument, NULL, O_CFRAME },
	{ "view", required_argument, NULL, O_VIEW },
	{ "camera", required_argument, NULL, O_CAMERA },
	{ "sigma", no_argument, NULL, O_SIGMA },
	{ NULL, 0, NULL, 0 }
};

typedef struct {
	const cc_calib *c;
	cc_camera cam;   /* the camera projected through: its pose, a view's,
	                    or none (camera-frame points) */
	const char *name;
	int cframe;      /* --camera-frame */
	const char *view; /* --view N or NAME */
	const char *camera; /* --camera NAME: a rig's */
	int nan;         /* --nan: "nan nan" for a point that cannot be
	                    projected, and go on */
	int sigma;       /* --sigma: x y sx sy rho */
	int cov_frame;   /* --sigma through a view's or no pose: the points
	                    go to cc_project_cov in the camera frame */
	unsigned long long unprojected; /* an endless stream passes 2^31 */
	double fold;     /* fp, brown, rational: the radial fold's radius
	                    (cc_dist_fold), HUGE_VAL when none */
} project_ctx;

/*
 * Past the radial part's fold a pinhole lens model maps a point back
 * inwards, to a pixel that also belongs to a point inside the fold: that
 * pixel is not where the point is seen.  (A fisheye refuses such points
 * in cc_project itself.)
 */
static int past_fold(const project_ctx *pc, const double X[3])
{
	const cc_camera *c = &pc->cam;
	double Xc[3];

	if (pc->fold == HUGE_VAL)
		return 0;
	for (int i = 0; i < 3; i++)
		Xc[i] = c->R[i][0] * X[0] + c->R[i][1] * X[1] +
		        c->R[i][2] * X[2] + c->t[i];
	return Xc[2] > 0 && hypot(Xc[0], Xc[1]) > pc->fold * Xc[2];
}

/*
 * The pixel of v and its 1-sigma ellipse: sd = (sx, sy, rho).  Through a
 * view's pose or none the point is first carried to the camera frame,
 * where the covariance's pose rows (the frame's shift) apply (design
 * §4.13).
 */
static cc_status sigma_of(const project_ctx *pc, const double *v,
                          double p[2], double sd[3])
{
	double X[3], S[3];
	cc_status s;

	for (int i = 0; i < 3; i++)
		X[i] = pc->cam.R[i][0] * v[0] + pc->cam.R[i][1] * v[1] +
		       pc->cam.R[i][2] * v[2] + pc->cam.t[i];
	s = pc->cov_frame ? cc_project_cov(pc->c, X, 1, p, S, NULL)
	                  : cc_project_cov(pc->c, v, 0, p, S, NULL);
	if (s != CC_OK)
		return s;
	sd[0] = sqrt(S[0]), sd[1] = sqrt(S[2]);
	sd[2] = map_rho(S, sd[0], sd[1]);
	return CC_OK;
}

static cc_status project_row(const double *v, int k, long line, void *ctx,
                             cc_error *err)
{
	project_ctx *pc = ctx;
	double p[2], sd[3] = { 0, 0, 0 };
	int ok = 1;

	if (k != 3 && k != 5) /* X Y Z, or the calibration's X Y Z x y */
		return cli_fail(err, CC_ERR_PARSE, pc->name, line,
		                "%d columns: expected 3 (X Y Z) or 5 (X Y Z x "
		                "y, the pixels ignored)", k);
	if (pc->c->affine)
		cc_affine_project(&pc->c->aff, v, p);
	else if (pc->sigma)
		ok = sigma_of(pc, v, p, sd) == CC_OK;
	else
		ok = cc_project(&pc->cam, v, p) == CC_OK;
	/* a point on the camera plane projects to infinity */
	ok = ok && isfinite(p[0]) && isfinite(p[1]);
	ok = ok && (pc->c->affine || !past_fold(pc, v));
	if (!ok && !pc->nan)
		return cli_fail(err, CC_ERR_NUMERIC, pc->name, line,
		                "the point cannot be projected: behind the "
		                "camera, on its plane, past the fold of its lens "
		                "model, or where its distortion cannot be "
		                "inverted (--nan writes nan nan and goes on)");
	if (!ok) {
		pc->unprojected++;
		printf(pc->sigma ? "nan nan nan nan nan\n" : "nan nan\n");
	} else if (pc->sigma) {
		printf("%.17g %.17g %.17g %.17g %.17g\n", p[0], p[1], sd[0], sd[1],
		       sd[2]);
	} else {
		printf("%.17g %.17g\n", p[0], p[1]);
	}
	if (ferror(stdout))
		return cli_fail(err, CC_ERR_IO, "standard output", 0,
		                "write error: %s", strerror(errno));
	return CC_OK;
}

/*
 * The pose the points are projected through: the camera's, view N's (or
 * the view named so) of a joint file, or none at all (the points are in
 * the camera frame: --camera-frame, or a file without a pose, as OpenCV's
 * and ROS's).  -1 to go on, else an exit status after a message.
 */
static int choose_pose(project_ctx *pc, const char *name)
{
	const cc_calib *c = pc->c;
	long k = 0;

	if (c->affine && (pc->cframe || pc->view)) {
		cli_msg("%s: an affine camera has no camera frame or views",
		        name);
		return EXIT_USAGE;
	}
	pc->cam = c->cam;
	if (pc->view != NULL) {
		/* found in the file, after reading it: exit 1 */
		if ((k = cli_view(c, pc->view, name)) == 0)
			return EXIT_FAIL;
		memcpy(pc->cam.R, c->views[k - 1].cam.R, sizeof pc->cam.R);
		memcpy(pc->cam.t, c->views[k - 1].cam.t, sizeof pc->cam.t);
		pc->cov_frame = 1;
	} else if (pc->cframe || (!c->has_pose && !c->affine)) {
		memset(pc->cam.R, 0, sizeof pc->cam.R);
		memset(pc->cam.t, 0, sizeof pc->cam.t);
		for (int i = 0; i < 3; i++)
			pc->cam.R[i][i] = 1;
		pc->cov_frame = 1;
	}
	return -1;
}

/*
 * --sigma needs the covariance: a camcal file from a nonlinear fit.  -1
 * to go on, else an exit status after a message.
 */
static int check_sigma(const project_ctx *pc, const char *name,
                       cc_format fmt)
{
	const cc_calib *c = pc->c;

	if (!pc->sigma || c->cov.n > 0)
		return -1;
	if (fmt != CC_FMT_CAMCAL)
		cli_msg("%s: --sigma needs the covariance of the calibration, "
		        "which %s files cannot hold: use the camcal file "
		        "calibrate wrote", name, fmt == CC_FMT_ROS ? "ROS"
		        : fmt == CC_FMT_OPENCV ? "OpenCV" : "Kalibr");
	else if (c->affine)
		cli_msg("%s: --sigma: an affine camera has no covariance", name);
	else
		cli_msg("%s: --sigma: the file has no covariance (a linear "
		        "fit, parameters the data do not determine, or a "
		        "camera converted from another layout)", name);
	return EXIT_FAIL;
}

/* The options and operands: CAMERA [FILE]; -1 to go on, else a status. */
static int parse(int argc, char **argv, project_ctx *pc, const char **cam,
                 const char **in)
{
	int c;

	optind = 1;
	while ((c = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
		if (c == 'h')
			return cmd_help(CMD_PROJECT_USAGE, CMD_PROJECT_OPTIONS);
		if (c == O_NAN)
			pc->nan = 1;
		else if (c == O_CFRAME)
			pc->cframe = 1;
		else if (c == O_VIEW)
			pc->view = optarg;
		else if (c == O_CAMERA)
			pc->camera = optarg;
		else if (c == O_SIGMA)
			pc->sigma = 1;
		else
			return cmd_usage_error(CMD_PROJECT_USAGE);
	}
	if (argc - optind < 1 || argc - optind > 2)
		return cmd_usage_error(CMD_PROJECT_USAGE);
	if (pc->cframe && pc->view != NULL) {
		cli_msg("--camera-frame and --view conflict: the points are in "
		        "the camera's frame or in a view's world frame");
		return EXIT_USAGE;
	}
	if (cli_camera_view(pc->camera, pc->view) != 0)
		return EXIT_USAGE;
	*cam = argv[optind];
	*in = argc - optind == 2 ? argv[optind + 1] : "-";
	return cli_filter_paths(*cam, *in, "points");
}

int cmd_project(int argc, char **argv)
{
	const char *campath = NULL, *in = NULL;
	project_ctx pc;
	cc_format fmt = CC_FMT_CAMCAL;
	cc_error err;
	cc_status s;
	FILE *f;
	int rc;

	memset(&pc, 0, sizeof pc);
	if ((rc = parse(argc, argv, &pc, &campath, &in)) >= 0)
		return rc;
	if ((pc.c = cli_load_camera_named(campath, pc.camera, &fmt)) == NULL)
		return EXIT_FAIL;
	if ((rc = choose_pose(&pc, cli_display_name(campath))) >= 0 ||
	    (rc = check_sigma(&pc, cli_display_name(campath), fmt)) >= 0) {
		cli_free_camera((cc_calib *)pc.c);
		return rc;
	}
	pc.fold = HUGE_VAL;
	if (!pc.c->affine && pc.c->cam.dist.model != CC_DIST_FISHEYE &&
	    cc_dist_fold(&pc.c->cam.dist, &pc.fold) != CC_OK)
		pc.fold = HUGE_VAL;
	pc.name = cli_display_name(in);
	f = strcmp(in, "-") == 0 ? stdin : fopen(in, "r");
	rc = EXIT_FAIL;
	memset(&err, 0, sizeof err);
	if (f == NULL) {
		cli_msg("%s: %s", in, strerror(errno));
	} else {
		cli_stream_stdout(f);
		s = cc_table_read(f, pc.name, 0, NULL, project_row, &pc, &err);
		if (s != CC_OK)
			cli_error(&err, s, pc.name);
		else
			rc = cmd_flush();
		if (f != stdin)
			fclose(f);
	}
	if (rc == EXIT_OK && pc.unprojected > 0)
		cli_msg("warning: %llu points could not be projected (nan nan)",
		        pc.unprojected);
	cli_free_camera((cc_calib *)pc.c);
	return rc;
}
