/*
 * cmd_unproject.c - `camcal unproject`: pixels back to rays through a
 * camera file, the inverse of `camcal project`.  A streaming filter like
 * it: a line out for each line in, in constant memory.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd.h"
#include "output.h"

enum { O_NAN = 256, O_NORM, O_UNDIST, O_WORLD, O_VIEW, O_CAMERA };

static const struct option longopts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "nan", no_argument, NULL, O_NAN },
	{ "normalized", no_argument, NULL, O_NORM },
	{ "undistort", no_argument, NULL, O_UNDIST },
	{ "world", no_argument, NULL, O_WORLD },
	{ "view", required_argument, NULL, O_VIEW },
	{ "camera", required_argument, NULL, O_CAMERA },
	{ NULL, 0, NULL, 0 }
};

/* What a line out holds. */
typedef enum { OUT_RAY, OUT_NORM, OUT_UNDIST, OUT_WORLD } out_kind;

static const int out_cols[] = { 3, 2, 2, 6 };

typedef struct {
	const cc_calib *c;
	cc_camera cam;    /* the intrinsics and distortion; the pose of
	                     --world (the camera's or a view's) */
	double K[3][3];
	double O[3];      /* --world: the camera centre */
	const char *name;
	out_kind out;
	const char *view; /* --view N or NAME */
	const char *camera; /* --camera NAME: a rig's */
	int nan;          /* --nan: a line of nan for a pixel without a ray,
	                     and go on */
	unsigned long long failed; /* an endless stream passes 2^31 */
} unproject_ctx;

/*
 * The output of one ray (a unit vector of the camera frame) in v;
 * 0, or -1 when the output needs a normalised point and the ray has none
 * (a fisheye ray at or past 90 degrees).
 */
static int convert(const unproject_ctx *uc, const double ray[3], double *v)
{
	double xn[2];

	switch (uc->out) {
	case OUT_RAY:
		memcpy(v, ray, 3 * sizeof *v);
		return 0;
	case OUT_WORLD:
		memcpy(v, uc->O, 3 * sizeof *v);
		for (int i = 0; i < 3; i++) /* R^T ray */
			v[3 + i] = uc->cam.R[0][i] * ray[0] +
			           uc->cam.R[1][i] * ray[1] +
			           uc->cam.R[2][i] * ray[2];
		return 0;
	default:
		break;
	}
	if (!(ray[2] > 0))
		return -1;
	xn[0] = ray[0] / ray[2];
	xn[1] = ray[1] / ray[2];
	if (uc->out == OUT_NORM) {
		v[0] = xn[0], v[1] = xn[1];
	} else { /* the ideal pixel under the same K */
		v[0] = uc->K[0][0] * xn[0] + uc->K[0][1] * xn[1] + uc->K[0][2];
		v[1] = uc->K[1][1] * xn[1] + uc->K[1][2];
	}
	return 0;
}

static cc_status unproject_row(const double *v, int k, long line, void *ctx,
                               cc_error *err)
{
	unproject_ctx *uc = ctx;
	int n = out_cols[uc->out];
	double ray[3], o[6];
	int ok;

	if (k != 2)
		return cli_fail(err, CC_ERR_PARSE, uc->name, line,
		                "%d columns: expected 2 (x y, a pixel)", k);
	ok = cc_unproject(&uc->cam, v, ray) == CC_OK &&
	     convert(uc, ray, o) == 0;
	if (!ok && !uc->nan)
		return cli_fail(err, CC_ERR_NUMERIC, uc->name, line,
		                "pixel (%.17g, %.17g) has no %s: past the fold of "
		                "the lens model or where its inverse does not "
		                "converge (--nan writes nan and goes on)", v[0],
		                v[1], uc->out == OUT_NORM || uc->out == OUT_UNDIST
		                ? "ray in front of the camera" : "ray");
	if (!ok) {
		uc->failed++;
		for (int i = 0; i < n; i++)
			fputs(i + 1 < n ? "nan " : "nan\n", stdout);
	} else {
		for (int i = 0; i < n; i++)
			printf(i + 1 < n ? "%.17g " : "%.17g\n", o[i]);
	}
	if (ferror(stdout))
		return cli_fail(err, CC_ERR_IO, "standard output", 0,
		                "write error: %s", strerror(errno));
	return CC_OK;
}

/*
 * The pose of --world: the camera's, or view N's (or the view named so)
 * of a joint file.  -1 to go on, else an exit status after a message.
 */
static int choose_pose(unproject_ctx *uc, const char *name)
{
	const cc_calib *c = uc->c;
	long k = 0;

	if (c->affine) {
		cli_msg("%s: an affine camera has no centre: its pixels do not "
		        "unproject to rays through one point", name);
		return EXIT_FAIL;
	}
	uc->cam = c->cam;
	cc_camera_K(&uc->cam.in, uc->K);
	if (uc->out != OUT_WORLD)
		return -1;
	if (uc->view != NULL) {
		/* found in the file, after reading it: exit 1 (EXIT STATUS) */
		if ((k = cli_view(c, uc->view, name)) == 0)
			return EXIT_FAIL;
		memcpy(uc->cam.R, c->views[k - 1].cam.R, sizeof uc->cam.R);
		memcpy(uc->cam.t, c->views[k - 1].cam.t, sizeof uc->cam.t);
	} else if (!c->has_pose) {
		cli_msg("%s: --world needs a camera with a pose (this file has "
		        "none: OpenCV's, ROS's and Kalibr's layouts hold none)",
		        name);
		return EXIT_FAIL;
	}
	cc_camera_center(&uc->cam, uc->O);
	return -1;
}

/* The output option, once: 0, or -1 after a usage message. */
static int set_out(unproject_ctx *uc, out_kind k, int *set)
{
	if (*set && uc->out != k) {
		cli_msg("unproject: --normalized, --undistort and --world are "
		        "different outputs: give one");
		return -1;
	}
	uc->out = k;
	*set = 1;
	return 0;
}

/* The options and operands: CAMERA [FILE]; -1 to go on, else a status. */
static int parse(int argc, char **argv, unproject_ctx *uc, const char **cam,
                 const char **in)
{
	int c, set = 0, bad = 0;

	optind = 1;
	while ((c = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
		if (c == 'h')
			return cmd_help(CMD_UNPROJECT_USAGE, CMD_UNPROJECT_OPTIONS);
		if (c == O_NAN)
			uc->nan = 1;
		else if (c == O_NORM)
			bad |= set_out(uc, OUT_NORM, &set);
		else if (c == O_UNDIST)
			bad |= set_out(uc, OUT_UNDIST, &set);
		else if (c == O_WORLD)
			bad |= set_out(uc, OUT_WORLD, &set);
		else if (c == O_VIEW)
			uc->view = optarg;
		else if (c == O_CAMERA)
			uc->camera = optarg;
		else
			return cmd_usage_error(CMD_UNPROJECT_USAGE);
	}
	if (bad)
		return EXIT_USAGE;
	if (cli_camera_view(uc->camera, uc->view) != 0)
		return EXIT_USAGE;
	if (uc->view != NULL && uc->out != OUT_WORLD) {
		cli_msg("unproject: --view is the pose of --world; without it the "
		        "rays are in the camera frame");
		return EXIT_USAGE;
	}
	if (argc - optind < 1 || argc - optind > 2)
		return cmd_usage_error(CMD_UNPROJECT_USAGE);
	*cam = argv[optind];
	*in = argc - optind == 2 ? argv[optind + 1] : "-";
	return cli_filter_paths(*cam, *in, "pixels");
}

int cmd_unproject(int argc, char **argv)
{
	const char *campath = NULL, *in = NULL;
	unproject_ctx uc;
	cc_error err;
	cc_status s;
	FILE *f;
	int rc;

	memset(&uc, 0, sizeof uc);
	if ((rc = parse(argc, argv, &uc, &campath, &in)) >= 0)
		return rc;
	if ((uc.c = cli_load_camera_named(campath, uc.camera, NULL)) == NULL)
		return EXIT_FAIL;
	if ((rc = choose_pose(&uc, cli_display_name(campath))) >= 0) {
		cli_free_camera((cc_calib *)uc.c);
		return rc;
	}
	uc.name = cli_display_name(in);
	f = strcmp(in, "-") == 0 ? stdin : fopen(in, "r");
	rc = EXIT_FAIL;
	memset(&err, 0, sizeof err);
	if (f == NULL) {
		cli_msg("%s: %s", in, strerror(errno));
	} else {
		cli_stream_stdout(f);
		s = cc_table_read(f, uc.name, 0, NULL, unproject_row, &uc, &err);
		if (s != CC_OK)
			cli_error(&err, s, uc.name);
		else
			rc = cmd_flush();
		if (f != stdin)
			fclose(f);
	}
	if (rc == EXIT_OK && uc.failed > 0)
		cli_msg("warning: %llu pixels have no ray (nan)", uc.failed);
	cli_free_camera((cc_calib *)uc.c);
	return rc;
}
