/*
 * cmd_calibrate.c - `camcal calibrate`: the options, and everything that
 * can be checked before any work (values, combinations, the layout the
 * camera goes to, the output paths against the inputs); then one of the
 * runs of calibrate_run.c.
 *
 * The rule for options (camcal(1)): a value out of range, options that
 * conflict, and an option that cannot apply to the run asked for (it
 * would be ignored) are usage errors, exit 2, before anything is read.
 */
#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "calibrate.h"
#include "cli.h"
#include "cmd.h"

enum {
	O_FIRST = 256,
	O_LINEAR = O_FIRST, O_NONORM, O_DIST, O_RADIAL, O_TANG, O_ZSKEW,
	O_UASP, O_FIXC, O_MAXIT, O_XTOL, O_FTOL, O_GTOL, O_FORMAT, O_SIZE,
	O_NAME, O_RESID, O_PLOT, O_MODEL, O_JOINT, O_REJECT, O_LOSS, O_LSCALE,
	O_RANSAC, O_SEED, O_RTHR, O_BOARD, O_SQUARE, O_PRISM, O_TILT, O_FIXD,
	O_WARP, O_RIG, O_CAMERA, O_SKIP, O_ALPHA, O_LAST
};
typedef char cli_given_fits[O_LAST - O_FIRST <= 64 ? 1 : -1];

#define GIVEN(o, opt) (((o)->given >> ((opt) - O_FIRST)) & 1ull)

static const struct option longopts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "verbose", no_argument, NULL, 'v' },
	{ "output", required_argument, NULL, 'o' },
	{ "output-dir", required_argument, NULL, 'O' },
	{ "linear", no_argument, NULL, O_LINEAR },
	{ "no-normalize", no_argument, NULL, O_NONORM },
	{ "distortion", required_argument, NULL, O_DIST },
	{ "radial", required_argument, NULL, O_RADIAL },
	{ "tangential", no_argument, NULL, O_TANG },
	{ "thin-prism", no_argument, NULL, O_PRISM },
	{ "tilt", no_argument, NULL, O_TILT },
	{ "fix", required_argument, NULL, O_FIXD },
	{ "zero-skew", no_argument, NULL, O_ZSKEW },
	{ "unit-aspect", no_argument, NULL, O_UASP },
	{ "fix-center", no_argument, NULL, O_FIXC },
	{ "max-iter", required_argument, NULL, O_MAXIT },
	{ "xtol", required_argument, NULL, O_XTOL },
	{ "ftol", required_argument, NULL, O_FTOL },
	{ "gtol", required_argument, NULL, O_GTOL },
	{ "format", required_argument, NULL, O_FORMAT },
	{ "image-size", required_argument, NULL, O_SIZE },
	{ "camera-name", required_argument, NULL, O_NAME },
	{ "residuals", required_argument, NULL, O_RESID },
	{ "plot", required_argument, NULL, O_PLOT },
	{ "model", required_argument, NULL, O_MODEL },
	{ "joint", no_argument, NULL, O_JOINT },
	{ "reject", required_argument, NULL, O_REJECT },
	{ "loss", required_argument, NULL, O_LOSS },
	{ "loss-scale", required_argument, NULL, O_LSCALE },
	{ "ransac", no_argument, NULL, O_RANSAC },
	{ "seed", required_argument, NULL, O_SEED },
	{ "ransac-threshold", required_argument, NULL, O_RTHR },
	{ "board", required_argument, NULL, O_BOARD },
	{ "square", required_argument, NULL, O_SQUARE },
	{ "board-warp", no_argument, NULL, O_WARP },
	{ "rig", no_argument, NULL, O_RIG },
	{ "camera", required_argument, NULL, O_CAMERA },
	{ "skip", no_argument, NULL, O_SKIP },
	{ "alpha", required_argument, NULL, O_ALPHA },
	{ NULL, 0, NULL, 0 }
};

/* The usage error of an invalid value: what was given, what would do. */
static int bad_arg(const char *opt, const char *arg, const char *valid)
{
	cli_msg("invalid argument for %s: '%s' (%s)", opt, arg, valid);
	cmd_usage(CMD_CALIBRATE_USAGE, stderr);
	return EXIT_USAGE;
}

static int tolerance(const char *opt, const char *arg, double *v)
{
	return cli_double(arg, v) != 0 || !(*v >= 0)
	               ? bad_arg(opt, arg, "a number >= 0") : 0;
}

/* A positive number within [lo, hi]. */
static int positive(const char *opt, const char *arg, double lo, double hi,
                    double *v)
{
	char valid[64];

	if (cli_double(arg, v) == 0 && *v >= lo && *v <= hi && *v > 0)
		return 0;
	snprintf(valid, sizeof valid, "a number from %g to %g", lo, hi);
	return bad_arg(opt, arg, valid);
}

static int choice(const char *opt, const char *arg, const char *const *names,
                  int n, const char *valid, int *v)
{
	for (int i = 0; i < n; i++)
		if (strcmp(arg, names[i]) == 0) {
			*v = i;
			return 0;
		}
	return bad_arg(opt, arg, valid);
}

/* The robustness and joint options. */
static int robust_option(options *o, int c, const char *arg)
{
	static const char *const models[] = { "perspective", "affine" };
	static const char *const losses[] = { "none", "huber", "cauchy" };
	int v = 0, rc;
	long l;

	switch (c) {
	case O_JOINT: o->joint = 1; return 0;
	case O_MODEL:
		rc = choice("--model", arg, models, 2, "perspective or affine", &v);
		o->co.affine = v;
		return rc;
	case O_REJECT:
		return positive("--reject", arg, 1e-3, 1e6, &o->co.reject);
	case O_LOSS:
		rc = choice("--loss", arg, losses + 1, 2, "huber or cauchy", &v);
		o->co.loss = (cc_loss)(v + 1);
		return rc;
	case O_LSCALE:
		return positive("--loss-scale", arg, 1e-6, 1e6,
		                &o->co.loss_scale);
	case O_RANSAC: o->co.ransac = 1; return 0;
	case O_SEED:
		if (cli_long(arg, 0, 2147483647L, &l) != 0)
			return bad_arg("--seed", arg, "an integer from 0 to "
			               "2147483647");
		o->co.seed = (unsigned long)l;
		return 0;
	case O_RTHR:
		return positive("--ransac-threshold", arg, 1e-6, 1e6,
		                &o->co.ransac_threshold);
	}
	cmd_usage(CMD_CALIBRATE_USAGE, stderr);
	return EXIT_USAGE;
}

/* The model and solver options. */
static int model_option(options *o, int c, const char *arg)
{
	long l;

	switch (c) {
	case O_LINEAR: o->co.nonlinear = 0; return 0;
	case O_NONORM: o->co.dlt_flags |= CC_DLT_NO_NORMALIZE; return 0;
	case O_DIST:
		if (cc_dist_parse(arg, &o->dist) != CC_OK ||
		    o->dist == CC_DIST_NONE)
			return bad_arg("--distortion", arg,
			               "fp, brown, rational or fisheye");
		return 0;
	case O_RADIAL:
		if (cli_long(arg, 0, 4, &l) != 0)
			return bad_arg("--radial", arg, "0 to 3, 4 with fisheye");
		o->radial = (int)l;
		return 0;
	case O_TANG: o->tangential = 1; return 0;
	case O_PRISM: o->dflags |= CC_DIST_THIN_PRISM; return 0;
	case O_TILT: o->dflags |= CC_DIST_TILT; return 0;
	case O_FIXD: o->fix = arg; return 0;
	case O_ZSKEW: o->co.fix |= CC_FIX_SKEW; return 0;
	case O_UASP: o->co.fix |= CC_FIX_RATIO; return 0;
	case O_FIXC: o->co.fix |= CC_FIX_CENTER; return 0;
	case O_MAXIT:
		if (cli_long(arg, 1, 1000000, &l) != 0)
			return bad_arg("--max-iter", arg, "1 to 1000000");
		o->max_iter = (int)l;
		return 0;
	case O_XTOL: return tolerance("--xtol", arg, &o->co.lm.xtol);
	case O_FTOL: return tolerance("--ftol", arg, &o->co.lm.ftol);
	case O_GTOL: return tolerance("--gtol", arg, &o->co.lm.gtol);
	}
	return robust_option(o, c, arg);
}

/*
 * A camera's name: also the base of its ROS file (-O DIR/NAME.yaml), so
 * no '.' first (".", "..", hidden files), no space or control character,
 * no no-break space, no / \ : or quote.
 */
static int rig_name_ok(const char *name)
{
	size_t n = strlen(name);

	if (n == 0 || n >= CC_RIG_NAMELEN || name[0] == '.' || !cli_utf8(name) ||
	    strpbrk(name, "/\\:\"'") != NULL || strstr(name, "\xc2\xa0"))
		return 0;
	for (size_t i = 0; i < n; i++)
		if ((unsigned char)name[i] <= ' ' || name[i] == 0x7f)
			return 0;
	return 1;
}

/* --camera NAME: the next operands are its views. */
static int rig_camera(options *o, const char *name)
{
	if (o->ncams == CC_RIG_MAXCAMS) {
		cli_msg("--camera: a rig has at most %d cameras", CC_RIG_MAXCAMS);
		return EXIT_USAGE;
	}
	if (!rig_name_ok(name))
		return bad_arg("--camera", name, "a name of 1 to 63 bytes of "
		               "UTF-8 text, not starting with '.', without "
		               "spaces, slashes, backslashes, colons, quotes or "
		               "control characters");
	for (int k = 0; k < o->ncams; k++)
		if (strcmp(o->cams[k].name, name) == 0)
			return bad_arg("--camera", name, "each camera once");
	o->cams[o->ncams++].name = name;
	return 0;
}

/* The lens options and the image size: after a --rig's --camera NAME,
   that camera's own. */
static int lens_option(int c)
{
	return c == O_DIST || c == O_RADIAL || c == O_TANG || c == O_PRISM ||
	       c == O_TILT || c == O_FIXD || c == O_ZSKEW || c == O_UASP ||
	       c == O_FIXC || c == O_SIZE;
}

/*
 * Camera k's lens options (cam, parsed from the options before the first
 * --camera and after its own) over everything else o holds.
 */
static void camera_options(const options *o, const options *cam,
                           options *x)
{
	*x = *o;
	x->dist = cam->dist, x->radial = cam->radial;
	x->tangential = cam->tangential, x->dflags = cam->dflags;
	x->fix = cam->fix;
	x->co.fix = cam->co.fix;
	x->width = cam->width, x->height = cam->height;
	x->given |= cam->given;
}

/* An operand of --rig: a view of the current camera (NULL: --skip). */
static int rig_file(options *o, const char *path, const char *what)
{
	struct rig_camera *c = &o->cams[o->ncams > 0 ? o->ncams - 1 : 0];
	const char **f;

	if (o->ncams == 0) {
		cli_msg("%s before any --camera NAME: --rig takes --camera NAME "
		        "FILE... for each camera", what);
		cmd_usage(CMD_CALIBRATE_USAGE, stderr);
		return EXIT_USAGE;
	}
	if ((f = realloc(c->files, ((size_t)c->nfiles + 1) * sizeof *f)) ==
	    NULL) {
		cli_msg("out of memory");
		return EXIT_FAIL;
	}
	c->files = f;
	c->files[c->nfiles++] = path;
	return 0;
}

/* One option; returns 0, or the exit status to leave with. */
static int option(options *o, int c, const char *arg)
{
	double w, h;

	if (c >= O_FIRST)
		o->given |= 1ull << (c - O_FIRST);
	switch (c) {
	case 'v': o->verbose = 1; return 0;
	case 'o': o->output = arg; return 0;
	case 'O': o->outdir = arg; return 0;
	case O_FORMAT:
		if (cc_format_parse(arg, &o->format) != CC_OK)
			return bad_arg("--format", arg,
			               "camcal, opencv, ros or kalibr");
		return 0;
	case O_SIZE:
		if (cli_size(arg, &w, &h, 1) != 0)
			return bad_arg("--image-size", arg, "WxH, two whole numbers "
			               "of pixels from 1 to 1000000, e.g. 768x576");
		o->width = (int)w, o->height = (int)h;
		return 0;
	case O_NAME: o->camera_name = arg; return 0;
	case O_BOARD:
		if (cli_size(arg, &w, &h, 1) != 0 || w < 2 || h < 2 || w > 1e4 ||
		    h > 1e4)
			return bad_arg("--board", arg, "COLSxROWS, the inner corners, "
			               "2 to 10000 each, e.g. 9x6");
		o->board.cols = (int)w, o->board.rows = (int)h;
		o->joint = 1; /* the views of a board are views of one camera */
		return 0;
	case O_SQUARE:
		return positive("--square", arg, 1e-12, 1e12, &o->board.square);
	case O_WARP: return 0; /* the extent once the board is known */
	case O_RESID: o->residuals = arg; return 0;
	case O_PLOT: o->plot = arg; return 0;
	case O_RIG: o->rig = 1; return 0;
	case O_CAMERA: return rig_camera(o, arg);
	case O_SKIP: return rig_file(o, NULL, "--skip");
	case O_ALPHA:
		if (cli_double(arg, &w) != 0 || !(w == -1 || (w >= 0 && w <= 1)))
			return bad_arg("--alpha", arg, "-1, or 0 to 1");
		o->alpha = w;
		return 0;
	}
	return model_option(o, c, arg);
}

/* ------------------------------------------------------------------ */
/* Before any work                                                     */

static int usage_error(const char *msg)
{
	cli_msg("%s", msg);
	cmd_usage(CMD_CALIBRATE_USAGE, stderr);
	return EXIT_USAGE;
}

/* The first of opts[] (O_ values, 0-terminated) that was given, or 0. */
static int any_given(const options *o, const int *opts)
{
	for (; *opts; opts++)
		if (GIVEN(o, *opts))
			return *opts;
	return 0;
}

static const char *option_name(int opt)
{
	for (const struct option *l = longopts; l->name; l++)
		if (l->val == opt)
			return l->name;
	return "?";
}

/* An option that has nothing to act on in this run. */
static int inapplicable(const options *o)
{
	static const int refine[] = { O_DIST, O_RADIAL, O_TANG, O_PRISM,
		O_TILT, O_FIXD, O_ZSKEW, O_UASP, O_FIXC, O_MAXIT, O_XTOL, O_FTOL,
		O_GTOL, O_LOSS, O_LSCALE, 0 };
	static const int affine[] = { O_LINEAR, O_NONORM, O_REJECT, O_RANSAC,
		O_SEED, O_RTHR, O_JOINT, 0 };
	char msg[160];
	int opt = 0;
	const char *why = "";

	if (o->co.affine && ((opt = any_given(o, refine)) ||
	                     (opt = any_given(o, affine))))
		why = "an affine camera is a linear least-squares fit";
	else if (!o->co.nonlinear && (opt = any_given(o, refine)))
		why = "--linear has no refinement";
	else if (GIVEN(o, O_LSCALE) && !GIVEN(o, O_LOSS))
		opt = O_LSCALE, why = "it needs --loss";
	else if ((GIVEN(o, O_SEED) || GIVEN(o, O_RTHR)) && !o->co.ransac)
		opt = GIVEN(o, O_SEED) ? O_SEED : O_RTHR,
		why = "it needs --ransac";
	else if (GIVEN(o, O_NAME) && o->format != CC_FMT_ROS)
		opt = O_NAME, why = "only the ROS layout has a camera name";
	else if (GIVEN(o, O_SQUARE) && !GIVEN(o, O_BOARD))
		opt = O_SQUARE, why = "it needs --board";
	else if (GIVEN(o, O_WARP) && !GIVEN(o, O_BOARD))
		opt = O_WARP, why = "it needs --board (the warp is the board's)";
	else if (GIVEN(o, O_WARP) && !o->co.nonlinear)
		opt = O_WARP, why = "--linear has no refinement";
	else if (GIVEN(o, O_WARP) && (o->board.cols < 3 || o->board.rows < 3))
		opt = O_WARP, why = "a board 2 corners wide or tall has no "
		                    "corner inside for the warp to bow";
	if (opt == 0)
		return 0;
	snprintf(msg, sizeof msg, "--%s does not apply: %s", option_name(opt),
	         why);
	return usage_error(msg);
}

/*
 * A layout given without the model options: calibrate the model it can
 * hold (OpenCV's and ROS's: brown; zero skew, except a fisheye camera in
 * OpenCV's layout, whose K carries cv::fisheye's skew alpha), saying so;
 * each option given still wins, and one the layout cannot hold is
 * refused below.  Returns what it chose (LAYOUT_DIST, LAYOUT_SKEW), for
 * layout_note once the run goes ahead.
 */
enum { LAYOUT_DIST = 1, LAYOUT_SKEW = 2 };

static int layout_defaults(options *o)
{
	int dist = !GIVEN(o, O_DIST), skew = !GIVEN(o, O_ZSKEW);

	if (o->format == CC_FMT_CAMCAL || o->co.affine || !o->co.nonlinear)
		return 0;
	if (!dist && o->dist == CC_DIST_FISHEYE && o->format == CC_FMT_OPENCV)
		skew = 0; /* the layout holds the fisheye skew */
	if (!dist && !skew)
		return 0;
	if (dist)
		o->dist = CC_DIST_BROWN;
	if (skew)
		o->co.fix |= CC_FIX_SKEW;
	/* Kalibr's radtan: k1 k2 r1 r2 (brown's default --radial 2 leaves
	   k3 at 0), the tangential pair freed */
	if (dist && o->format == CC_FMT_KALIBR)
		o->tangential = 1;
	return (dist ? LAYOUT_DIST : 0) | (skew ? LAYOUT_SKEW : 0);
}

/* What layout_defaults chose, said once no check refuses the run. */
static void layout_note(const options *o, int chose)
{
	int dist = chose & LAYOUT_DIST, skew = chose & LAYOUT_SKEW;

	if (chose == 0)
		return;
	cli_msg("--format %s: calibrating with %s%s%s%s (what the layout "
	        "holds)", cc_format_name(o->format), dist ? "the brown model"
	        : "", dist && o->format == CC_FMT_KALIBR ? " (k1 k2 p1 p2, k3 "
	        "fixed at 0)" : "", dist && skew ? " and " : "",
	        skew ? "zero skew" : "");
}

/*
 * --fix LIST: comma-separated coefficient names of the model, each fixed
 * at 0 (OpenCV's CALIB_FIX_K1 ..); 0, or a usage error's exit status.
 */
static int fix_terms(options *o)
{
	const char *p = o->fix;

	while (p != NULL && *p != '\0') {
		size_t len = strcspn(p, ",");
		char name[16];
		int j;
		snprintf(name, sizeof name, "%.*s", (int)(len < 15 ? len : 15), p);
		j = len < 15 ? cc_dist_coef_index(o->co.dist, name) : -1;
		if (j < 0) {
			cli_msg("--fix: the %s model has no coefficient '%.*s'",
			        cc_dist_name(o->co.dist), (int)len, p);
			cmd_usage(CMD_CALIBRATE_USAGE, stderr);
			return EXIT_USAGE;
		}
		o->co.dist_fix |= 1u << j;
		p += len + (p[len] == ',');
	}
	return 0;
}

/* The lens options that cannot apply to the model chosen. */
static const char *lens_conflict(const options *o)
{
	const cc_calib_opts *c = &o->co;
	int poly = c->dist == CC_DIST_BROWN || c->dist == CC_DIST_RATIONAL;

	if (o->tangential && !poly)
		return c->dist == CC_DIST_FISHEYE
		       ? "--tangential needs --distortion brown or rational"
		       : "--tangential needs --distortion brown";
	if (o->dflags && !poly)
		return "--thin-prism and --tilt need --distortion brown or "
		       "rational";
	if (c->nrad > 3 && c->dist != CC_DIST_FISHEYE)
		return "--radial: 0 to 3 with fp, brown and rational; 4 needs "
		       "--distortion fisheye (k1..k4)";
	if (c->dist == CC_DIST_FISHEYE && (c->ransac || !c->nonlinear))
		return "--distortion fisheye is not linear: not with --ransac "
		       "or --linear (a fisheye lens breaks the DLT)";
	return NULL;
}

/*
 * The lens model with the terms its tools free by default
 * (cc_calib_opts_dist), then the terms the options name.
 */
static int resolve_distortion(options *o)
{
	const char *why;

	cc_calib_opts_dist(&o->co, o->dist);
	if (o->max_iter > 0)
		o->co.lm.max_iter = o->max_iter;
	if (o->radial >= 0)
		o->co.nrad = o->radial;
	if (o->tangential)
		o->co.tangential = 1;
	o->co.dist_flags = o->dflags;
	if ((why = lens_conflict(o)) != NULL)
		return usage_error(why);
	return fix_terms(o);
}

/* The library's policy and the layout the camera goes to. */
static int policy(const options *o, int nviews)
{
	cc_error err;

	memset(&err, 0, sizeof err);
	if (!o->co.nonlinear && !o->co.affine && o->format != CC_FMT_CAMCAL)
		return usage_error("a linear camera has skew, which the OpenCV, "
		                   "ROS and Kalibr layouts cannot hold: calibrate "
		                   "without --linear, with --distortion brown "
		                   "--zero-skew");
	if (cc_calib_check(&o->co, nviews, &err) != CC_OK ||
	    cc_format_check_opts(o->format, &o->co, o->width, o->height,
	                         &err) != CC_OK) {
		cli_error(&err, CC_ERR_INVAL, NULL);
		cmd_usage(CMD_CALIBRATE_USAGE, stderr);
		return EXIT_USAGE;
	}
	if (o->camera_name != NULL && o->camera_name[0] == '\0')
		return usage_error("--camera-name: an empty name");
	if (o->camera_name != NULL && !cli_utf8(o->camera_name))
		return usage_error("--camera-name: not UTF-8 text");
	if (o->camera_name != NULL && strlen(o->camera_name) > 255)
		return usage_error("--camera-name: longer than 255 bytes");
	return 0;
}

/* The output paths: not empty, not an input, not each other. */
static int paths(const options *o, int nin, char **in)
{
	static const char *const names[3] = { "-o", "--residuals", "--plot" };
	const char *outs[3] = { o->output, o->residuals, o->plot };
	const char *const stdin_only[1] = { "-" };
	int rc;

	if (outs[0] == NULL && o->outdir == NULL)
		outs[0] = "-"; /* the camera goes to standard output */
	if ((rc = cli_out_paths(outs, names, 3,
	                        nin > 0 ? (const char *const *)in : stdin_only,
	                        nin > 0 ? nin : 1)) != 0)
		return rc;
	return cli_out_check("-O", o->outdir);
}

static int cmp_str(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The batch's outputs against its inputs and each other. */
static int batch_targets(char **names, int nfiles, char **files)
{
	const char **opt = malloc((size_t)nfiles * sizeof *opt);
	int rc;

	if (opt == NULL)
		return cli_msg("out of memory"), EXIT_FAIL;
	for (int i = 0; i < nfiles; i++)
		opt[i] = "-O";
	rc = cli_out_paths((const char *const *)names, opt, nfiles,
	                   (const char *const *)files, nfiles);
	free(opt);
	return rc;
}

/* -O: a directory; one output per input, none of them an input. */
static int batch_paths(const options *o, int nfiles, char **files)
{
	char **names = calloc((size_t)nfiles + 1, sizeof *names);
	struct stat st;
	int rc = 0;

	if (names == NULL)
		return cli_msg("out of memory"), EXIT_FAIL;
	for (int i = 0; i < nfiles && rc == 0; i++) {
		if (strcmp(files[i], "-") == 0)
			rc = usage_error("-O takes files, not standard input");
		else if ((names[i] = batch_path(o->outdir, files[i])) == NULL)
			rc = EXIT_FAIL;
	}
	if (rc == 0) {
		qsort(names, (size_t)nfiles, sizeof *names, cmp_str);
		for (int i = 1; i < nfiles && rc == 0; i++)
			if (strcmp(names[i - 1], names[i]) == 0) {
				cli_msg("two inputs would both write %s: rename one",
				        names[i]);
				rc = EXIT_USAGE;
			}
	}
	if (rc == 0) /* each target, resolved: links in DIR included */
		rc = batch_targets(names, nfiles, files);
	for (int i = 0; i < nfiles; i++)
		free(names[i]);
	free(names);
	if (rc == 0 && (stat(o->outdir, &st) != 0 || !S_ISDIR(st.st_mode))) {
		cli_msg("%s: %s (-O makes no directories)", o->outdir,
		        errno == ENOENT ? "no such directory" : "not a directory");
		rc = EXIT_FAIL;
	}
	return rc;
}

/* One file given as the views of two cameras: a usage error. */
static int shared_view(const options *o)
{
	for (int a = 0; a < o->ncams; a++)
		for (int b = a + 1; b < o->ncams; b++)
			for (int i = 0; i < o->cams[a].nfiles; i++)
				for (int j = 0; j < o->cams[b].nfiles; j++) {
					const char *x = o->cams[a].files[i];
					const char *y = o->cams[b].files[j];
					struct stat sx, sy;
					char msg[300];
					if (x == NULL || y == NULL)
						continue;
					if (strcmp(x, y) != 0 &&
					    (stat(x, &sx) != 0 || stat(y, &sy) != 0 ||
					     sx.st_dev != sy.st_dev || sx.st_ino != sy.st_ino))
						continue;
					snprintf(msg, sizeof msg, "--rig: %.100s is a view of "
					         "two cameras, %.63s and %.63s", y,
					         o->cams[a].name, o->cams[b].name);
					return usage_error(msg);
				}
	return 0;
}

/*
 * Options after a --camera NAME are that camera's: one typed at the end
 * of the line out of habit applies to the last camera only.  Said when
 * only some cameras have an image size (their rectification and the ROS,
 * OpenCV and Kalibr layouts need it), and, as a note, when the lens
 * models differ.
 */
static void mixed_cameras(const options *o)
{
	int sized = 0, same = 1;

	for (int k = 0; k < o->ncams; k++) {
		sized += o->cams[k].width > 0;
		same &= o->cams[k].co.dist == o->cams[0].co.dist;
	}
	if (sized > 0 && sized < o->ncams)
		cli_msg("warning: only %d of the %d cameras have an image size: "
		        "--image-size after --camera NAME is that camera's (give "
		        "it before the first --camera for all)", sized, o->ncams);
	if (!same) {
		char list[300] = "";
		size_t n = 0;
		for (int k = 0; k < o->ncams && n < sizeof list; k++)
			n += (size_t)snprintf(list + n, sizeof list - n, "%s%s %s",
			                      k ? ", " : "", o->cams[k].name,
			                      cc_dist_name(o->cams[k].co.dist));
		cli_msg("lens models: %s (lens options after --camera NAME are "
		        "that camera's)", list);
	}
}

/* --rig: cameras with views, and the options that apply to a rig. */
static int rig_checks(const options *o, int argc)
{
	static const int robust[] = { O_REJECT, O_LOSS, O_LSCALE, O_RANSAC,
		O_SEED, O_RTHR, 0 };
	static const int plain[] = { O_LINEAR, O_MODEL, O_JOINT, 0 };
	static const int outs[] = { O_RESID, O_PLOT, 0 };
	int opt;
	char msg[200];

	if (!o->rig) {
		opt = GIVEN(o, O_CAMERA) ? O_CAMERA : GIVEN(o, O_SKIP) ? O_SKIP
		    : GIVEN(o, O_ALPHA) ? O_ALPHA : 0;
		if (opt == 0)
			return 0;
		snprintf(msg, sizeof msg, "--%s does not apply: it needs --rig",
		         option_name(opt));
		return usage_error(msg);
	}
	if ((opt = any_given(o, robust)) != 0 || (opt = any_given(o, plain)) ||
	    (opt = any_given(o, outs)) || (GIVEN(o, O_NAME) && (opt = O_NAME))) {
		snprintf(msg, sizeof msg, "--%s does not apply: %s",
		         option_name(opt), any_given(o, robust) == opt
		         ? "a rig is refined without outlier rejection, robust "
		           "losses or RANSAC" : any_given(o, plain) == opt
		         ? "a rig is perspective cameras, each calibrated from "
		           "its own views, then refined together"
		         : any_given(o, outs) == opt
		         ? "a rig writes no residuals or plot"
		         : "the cameras are named by --camera NAME");
		return usage_error(msg);
	}
	if (argc > 0)
		return usage_error("--rig: every FILE follows the --camera NAME "
		                   "whose view it is");
	if (o->ncams < 2)
		return usage_error("--rig needs two cameras or more: --camera "
		                   "NAME FILE... each");
	if ((opt = shared_view(o)) != 0)
		return opt;
	for (int k = 0; k < o->ncams; k++) {
		int seen = 0;
		for (int j = 0; j < o->cams[k].nfiles; j++)
			seen |= o->cams[k].files[j] != NULL;
		if (!seen) {
			snprintf(msg, sizeof msg, "--camera %s: no view (FILE...)",
			         o->cams[k].name);
			return usage_error(msg);
		}
	}
	return 0;
}

/* -O DIR's DIR/NAME.yaml of each camera against the inputs. */
static int ros_targets(const options *o, const char **in, int nin)
{
	char *outs[CC_RIG_MAXCAMS];
	const char *opt[CC_RIG_MAXCAMS];
	int rc = 0;

	for (int k = 0; k < o->ncams; k++) {
		outs[k] = dir_yaml(o->outdir, o->cams[k].name,
		                   strlen(o->cams[k].name));
		opt[k] = "-O";
		rc |= outs[k] == NULL ? -1 : 0;
	}
	if (rc != 0)
		cli_msg("out of memory"), rc = EXIT_FAIL;
	else
		rc = cli_out_paths((const char *const *)outs, opt, o->ncams,
		                   (const char *const *)in, nin);
	for (int k = 0; k < o->ncams; k++)
		free(outs[k]);
	return rc;
}

/* A rig's outputs: -o FILE, or -O DIR with one ROS file per camera. */
static int rig_paths(const options *o)
{
	int nin = 0, rc;
	const char **in;
	const char *out = o->output ? o->output : "-";
	static const char *const name[1] = { "-o" };

	if (o->format == CC_FMT_ROS && (o->outdir == NULL || o->output))
		return usage_error("--rig --format ros writes one file per "
		                   "camera: -O DIR (DIR/NAME.yaml), not -o");
	if (o->format != CC_FMT_ROS && o->outdir != NULL)
		return usage_error("-O DIR goes with --rig --format ros; the "
		                   "other layouts hold every camera in one file "
		                   "(-o FILE)");
	if (o->format == CC_FMT_OPENCV && o->ncams != 2)
		return usage_error("--format opencv holds a stereo pair: two "
		                   "cameras (use camcal or kalibr for more)");
	for (int k = 0; k < o->ncams; k++)
		nin += o->cams[k].nfiles;
	if ((in = calloc((size_t)nin + 1, sizeof *in)) == NULL)
		return cli_msg("out of memory"), EXIT_FAIL;
	nin = 0;
	for (int k = 0; k < o->ncams; k++)
		for (int j = 0; j < o->cams[k].nfiles; j++)
			if (o->cams[k].files[j] != NULL)
				in[nin++] = o->cams[k].files[j];
	if (o->outdir == NULL)
		rc = cli_out_paths(&out, name, 1, in, nin);
	else if ((rc = cli_out_check("-O", o->outdir)) == 0)
		rc = ros_targets(o, in, nin);
	free(in);
	return rc;
}

/* Which run, with what inputs; the checks that depend on it. */
static int dispatch(options *o, const options *camopt, int argc,
                    char **argv)
{
	int rc, chose;

	if (GIVEN(o, O_BOARD) && !GIVEN(o, O_SQUARE))
		return usage_error("--board needs --square, the size of a square");
	if ((rc = rig_checks(o, argc)) != 0)
		return rc;
	if (o->rig) {
		if (GIVEN(o, O_WARP))
			return usage_error("--board-warp does not apply: a rig's "
			                   "board is flat");
		o->joint = 0;
		for (int k = 0; k < o->ncams; k++) {
			options x;
			camera_options(o, &camopt[k], &x);
			chose = layout_defaults(&x);
			if ((rc = resolve_distortion(&x)) || (rc = policy(&x, 2)))
				return rc;
			if (k == 0)
				layout_note(&x, chose);
			o->cams[k].co = x.co;
			o->cams[k].width = x.width, o->cams[k].height = x.height;
		}
		mixed_cameras(o);
		if (GIVEN(o, O_ALPHA) && (o->ncams != 2 || o->cams[0].width == 0 ||
		                          o->cams[1].width == 0))
			return usage_error("--alpha does not apply: the rectification "
			                   "is of two cameras whose --image-size is "
			                   "given");
		if ((rc = rig_paths(o)) != 0)
			return rc;
		cli_out_signals();
		return calibrate_rig(o);
	}
	if (o->joint && !GIVEN(o, O_JOINT) && (o->outdir != NULL || argc == 0))
		return usage_error("--board takes one or more input files (a "
		                   "detector's corners: a corners.vnl, or a file "
		                   "a view) and no -O");
	if (o->joint && (o->outdir != NULL || argc == 0))
		return usage_error("--joint takes one or more input files (one "
		                   "view each) and no -O");
	if (o->outdir != NULL && (o->output || o->residuals || o->plot ||
	                          argc == 0))
		return usage_error("-O DIR takes one or more input files, and no "
		                   "-o, --residuals or --plot");
	if (!o->joint && o->outdir == NULL && argc > 1)
		return usage_error("one input at a time (use -O DIR for a "
		                   "batch, --joint for views of one camera)");
	if ((rc = inapplicable(o)) != 0)
		return rc;
	if (GIVEN(o, O_WARP)) { /* design §4.12: the corners' extent */
		o->co.warp_extent[0] = (o->board.cols - 1) * o->board.square;
		o->co.warp_extent[1] = (o->board.rows - 1) * o->board.square;
	}
	chose = layout_defaults(o);
	if ((rc = resolve_distortion(o)) ||
	    (rc = policy(o, o->joint ? argc : 0)) ||
	    (rc = paths(o, argc, argv)))
		return rc;
	layout_note(o, chose);
	cli_out_signals();
	if (o->joint)
		return calibrate_joint(o, argc, argv);
	if (o->outdir != NULL)
		return (rc = batch_paths(o, argc, argv)) != 0
		               ? rc : calibrate_batch(o, argc, argv);
	return calibrate_single(o, argc == 1 ? argv[0] : "-");
}

static void free_options(options *o)
{
	for (int k = 0; k < o->ncams; k++)
		free(o->cams[k].files);
}

/*
 * The operands in order ("-" first in the option string): with --camera
 * given, each belongs to the camera named last; the others are the
 * inputs, collected into ops.
 */
static int operand(options *o, char *arg, char **ops, int *nops)
{
	if (o->ncams > 0)
		return rig_file(o, arg, arg);
	ops[(*nops)++] = arg;
	return 0;
}

int cmd_calibrate(int argc, char **argv)
{
	static options camopt[CC_RIG_MAXCAMS];
	options o;
	int c, rc = 0, nops = 0;
	char **ops = calloc((size_t)argc + 1, sizeof *ops);

	if (ops == NULL)
		return cli_msg("out of memory"), EXIT_FAIL;
	memset(&o, 0, sizeof o);
	o.co = cc_calib_default_opts();
	o.dist = o.co.dist;
	o.radial = -1;
	o.alpha = -1;
	optind = 1;
	while (rc == 0 &&
	       (c = getopt_long(argc, argv, "-hvo:O:", longopts, NULL)) != -1) {
		if (c == 'h') {
			free_options(&o);
			free(ops);
			return cmd_help(CMD_CALIBRATE_USAGE, CMD_CALIBRATE_OPTIONS);
		} else if (c == 1)
			rc = operand(&o, optarg, ops, &nops);
		else if (o.ncams > 0 && lens_option(c))
			rc = option(&camopt[o.ncams - 1], c, optarg);
		else
			rc = option(&o, c, optarg);
		if (c == O_CAMERA && rc == 0)
			camopt[o.ncams - 1] = o; /* the lens options so far */
	}
	for (int k = optind; rc == 0 && k < argc; k++) /* after "--" */
		rc = operand(&o, argv[k], ops, &nops);
	if (rc == 0)
		rc = dispatch(&o, camopt, nops, ops);
	free_options(&o);
	free(ops);
	return rc;
}
