/*
 * cmd_info.c - `camcal info`: what a camera file says, in figures a
 * person wants: focal lengths, fields of view, distortion.
 */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd.h"
#include "output.h"

#define PI 3.14159265358979323846

enum { O_SENSOR = 256, O_SIZE };

static const struct option info_opts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "sensor", required_argument, NULL, O_SENSOR },
	{ "image-size", required_argument, NULL, O_SIZE },
	{ NULL, 0, NULL, 0 }
};

/*
 * The field of view along one axis exactly as OpenCV's
 * cv::calibrationMatrixValues computes it: the angles from the optical
 * axis to the two image edges, each by atan2 of the principal point's
 * offset, so an off-centre principal point is accounted for.  |f| so
 * that a mirrored axis (f < 0) has the same field of view.
 */
static double fov_deg(double c, double f, double size)
{
	double fov = atan2(c, fabs(f)) + atan2(size - c, fabs(f));

	return fov * (180.0 / PI);
}

/*
 * One figure, or the pair a b (sep between them, b NULL for one), with 15
 * digits; a figure that overflows or is undefined for the file's numbers
 * (a focal length of 1e-300 px, a principal point at 1e308) is said to be
 * so rather than printed as inf or nan.
 */
static void put_fig(FILE *f, const char *label, double a, const char *sep,
                    const double *b)
{
	if (!isfinite(a) || (b != NULL && !isfinite(*b))) {
		fprintf(f, "%s: not finite for these intrinsics\n", label);
		return;
	}
	fprintf(f, "%s: %.15g", label, a);
	if (b != NULL)
		fprintf(f, "%s%.15g", sep, *b);
	fputc('\n', f);
}

static double dot3(const double *a, const double *b)
{
	return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The ray K^-1 (u, v, 1) of a pixel, skew included. */
static void ray(const cc_intrinsics *in, double u, double v, double d[3])
{
	double p[2] = { u, v };

	cc_camera_ray(in, p, d);
	d[2] = 1;
}

/* The angle between the rays of the corners (0, 0) and (w, h). */
static double diag_fov_deg(const cc_intrinsics *in, double w, double h)
{
	double a[3], b[3], x[3];

	ray(in, 0, 0, a);
	ray(in, w, h, b);
	x[0] = a[1] * b[2] - a[2] * b[1];
	x[1] = a[2] * b[0] - a[0] * b[2];
	x[2] = a[0] * b[1] - a[1] * b[0];
	return atan2(sqrt(dot3(x, x)), dot3(a, b)) * (180.0 / PI);
}

static void print_intrinsics(FILE *f, const cc_calib *c, double K[3][3])
{
	const cc_intrinsics *in = &c->cam.in;

	fprintf(f, "fx: %.15g\n", K[0][0]);
	fprintf(f, "fy: %.15g\n", K[1][1]);
	fprintf(f, "cx: %.15g\n", K[0][2]);
	fprintf(f, "cy: %.15g\n", K[1][2]);
	if (K[0][1] != 0)
		fprintf(f, "skew (K01): %.15g\n", K[0][1]);
	put_fig(f, "aspect ratio", in->alpha / in->beta, NULL, NULL);
	put_fig(f, "skew angle (deg)", fabs(in->theta_deg - 90), NULL, NULL);
	fprintf(f, "mirrored: %s\n", c->cam.mirrored ? "yes" : "no");
}

/*
 * The angle off the optical axis of the ray of pixel (u, v) through the
 * lens (fisheye); < 0 when the pixel is past the model's fold.
 */
static double off_axis(const cc_camera *cam, double u, double v)
{
	double p[2] = { u, v }, xd[2], ray[3];

	cc_camera_ray(&cam->in, p, xd);
	if (cc_undistort_ray(&cam->dist, xd, ray) != CC_OK)
		return -1;
	return atan2(hypot(ray[0], ray[1]), ray[2]) * (180.0 / PI);
}

/* Two edges' angles off the axis, summed: a fisheye's field of view. */
static void print_fisheye_fov(FILE *f, const char *what, double a, double b)
{
	char label[32];

	snprintf(label, sizeof label, "%s fov (deg)", what);
	if (a < 0 || b < 0)
		fprintf(f, "%s: past the lens model's fold at the image edge\n",
		        label);
	else
		put_fig(f, label, a + b, NULL, NULL);
}

/*
 * A fisheye lens bends the rays far from the pinhole's: its fields of
 * view are the rays' angles at the edges (and corners), through the
 * principal point's row and column, past 180 degrees when the lens does.
 */
static void print_fisheye(FILE *f, const cc_camera *cam, double K[3][3])
{
	double w = cam->width, h = cam->height, cx = K[0][2], cy = K[1][2];

	print_fisheye_fov(f, "horizontal", off_axis(cam, 0, cy),
	                  off_axis(cam, w, cy));
	print_fisheye_fov(f, "vertical", off_axis(cam, cx, 0),
	                  off_axis(cam, cx, h));
	print_fisheye_fov(f, "diagonal", off_axis(cam, 0, 0),
	                  off_axis(cam, w, h));
}

/* What needs the image size: FOV, principal point offset, sensor. */
static void print_geometry(FILE *f, const cc_camera *cam, double K[3][3],
                           const double *sensor)
{
	double w = cam->width, h = cam->height, oy;

	if (cam->width <= 0 || cam->height <= 0) {
		fprintf(f, "field of view: needs the image size, which the "
		           "file does not give\n");
		if (sensor != NULL)
			fprintf(f, "focal length (mm): needs the image size\n");
		return;
	}
	oy = K[1][2] - h / 2;
	put_fig(f, "principal point offset (px)", K[0][2] - w / 2, " ", &oy);
	if (cam->dist.model == CC_DIST_FISHEYE) {
		print_fisheye(f, cam, K);
	} else {
		put_fig(f, "horizontal fov (deg)", fov_deg(K[0][2], K[0][0], w),
		        NULL, NULL);
		put_fig(f, "vertical fov (deg)", fov_deg(K[1][2], K[1][1], h),
		        NULL, NULL);
		put_fig(f, "diagonal fov (deg)", diag_fov_deg(&cam->in, w, h),
		        NULL, NULL);
	}
	if (sensor == NULL)
		return;
	/* OpenCV's mx, my: pixels per millimetre along each axis */
	put_fig(f, "focal length (mm)", K[0][0] / (w / sensor[0]), NULL, NULL);
	put_fig(f, "focal length y (mm)", fabs(K[1][1]) / (h / sensor[1]),
	        NULL, NULL);
	oy = K[1][2] / (h / sensor[1]);
	put_fig(f, "principal point (mm)", K[0][2] / (w / sensor[0]), " ", &oy);
	oy = sensor[1] / h;
	put_fig(f, "pixel size (mm)", sensor[0] / w, " x ", &oy);
	put_fig(f, "pixel aspect", (sensor[0] / w) / (sensor[1] / h), NULL,
	        NULL);
}

/*
 * Where the model folds (cc_dist_fold): past it a pixel has no ray on
 * the branch that starts at the axis.  Said for the models where it
 * decides what the camera sees: fisheye (an angle off the axis) and
 * rational (its denominator may vanish).
 */
static void print_fold(FILE *f, const cc_distortion *d)
{
	double lim;

	if ((d->model != CC_DIST_FISHEYE && d->model != CC_DIST_RATIONAL) ||
	    cc_dist_fold(d, &lim) != CC_OK)
		return;
	if (d->model == CC_DIST_FISHEYE)
		fprintf(f, "distortion valid to (deg off axis): %.15g\n",
		        lim * (180.0 / PI));
	else if (lim == HUGE_VAL)
		fprintf(f, "distortion valid to (normalised radius): "
		        "everywhere\n");
	else
		fprintf(f, "distortion valid to (normalised radius): %.15g "
		        "(%.15g deg off axis)\n", lim, atan(lim) * (180.0 / PI));
}

static void print_distortion(FILE *f, const cc_distortion *d)
{
	const char *name = cc_dist_name(d->model);
	int n = cc_dist_count(d);

	fprintf(f, "distortion model: %s\n", name != NULL ? name : "none");
	if (n == 0)
		return;
	fprintf(f, "distortion coefficients:");
	for (int i = 0; i < n; i++)
		fprintf(f, " %s=%.15g", cc_dist_coef_name(d->model, i), d->k[i]);
	fputc('\n', f);
	print_fold(f, d);
}

/* An affine camera: its weak-perspective forms (1.22), both signs. */
static void print_affine(FILE *f, const cc_calib *c)
{
	const cc_affine_wp *w[2] = { &c->aff.wp, &c->aff.wp_alt };

	fprintf(f, "model: affine\n");
	for (int i = 0; i < 2; i++)
		fprintf(f, "weak perspective%s: k %.15g, s %.15g, scale %.15g "
		        "px/unit, t2 (%.15g, %.15g)\n", i ? " (other sign)" : "",
		        w[i]->k, w[i]->s, w[i]->scale, w[i]->t2[0], w[i]->t2[1]);
	fprintf(f, "field of view: undefined for an affine camera\n");
}

static void print_info(FILE *f, const cc_calib *c, cc_format fmt,
                       const double *sensor)
{
	double K[3][3];

	if (c->affine) {
		fprintf(f, "format: %s\n", cc_format_name(fmt));
		print_affine(f, c);
		if (c->final.n > 0 || c->final.rms > 0)
			fprintf(f, "fit rms (px): %.15g\n", c->final.rms);
		return;
	}
	cc_camera_K(&c->cam.in, K);
	fprintf(f, "format: %s\n", cc_format_name(fmt));
	if (c->camera_name[0] != '\0') {
		/* a file may say anything there: nothing may reach the terminal
		   raw, nor start a line of its own */
		fputs("camera name: ", f);
		cli_put_escaped(f, c->camera_name);
		fputc('\n', f);
	}
	if (c->cam.width > 0 && c->cam.height > 0)
		fprintf(f, "image size: %dx%d\n", c->cam.width, c->cam.height);
	else
		fprintf(f, "image size: unknown\n");
	print_intrinsics(f, c, K);
	print_geometry(f, &c->cam, K, sensor);
	print_distortion(f, &c->cam.dist);
	if (c->final.n > 0)
		fprintf(f, "fit points: %zu\nfit max (px): %.15g\n", c->final.n,
		        c->final.max);
	if (c->final.n > 0 || c->final.rms > 0)
		fprintf(f, "fit rms (px): %.15g\n", c->final.rms);
}

/* --image-size: the size for the figures; a file's own differs: said. */
static void use_size(cc_calib *cal, const double size[2])
{
	cc_camera *cam = &cal->cam;

	if (cam->width > 0 && (cam->width != (int)size[0] ||
	                       cam->height != (int)size[1]))
		cli_msg("warning: the file says %dx%d; using --image-size %dx%d",
		        cam->width, cam->height, (int)size[0], (int)size[1]);
	cam->width = (int)size[0], cam->height = (int)size[1];
}

int cmd_info(int argc, char **argv)
{
	double sensor[2], size[2];
	int c, have_sensor = 0, have_size = 0, rc;
	cc_format fmt = CC_FMT_CAMCAL;
	cc_calib *cal;
	cli_out out;

	optind = 1;
	while ((c = getopt_long(argc, argv, "h", info_opts, NULL)) != -1) {
		if (c == 'h')
			return cmd_help(CMD_INFO_USAGE, NULL);
		if (c == O_SENSOR &&
		    cli_size(optarg, &sensor[0], &sensor[1], 0) == 0) {
			have_sensor = 1;
			continue;
		}
		if (c == O_SIZE && cli_size(optarg, &size[0], &size[1], 1) == 0) {
			have_size = 1;
			continue;
		}
		if (c == O_SENSOR || c == O_SIZE)
			cli_msg("invalid argument for --%s: '%s' (WxH, %s)",
			        c == O_SENSOR ? "sensor" : "image-size", optarg,
			        c == O_SENSOR ? "millimetres" : "whole pixels");
		return cmd_usage_error(CMD_INFO_USAGE);
	}
	if (argc - optind != 1) {
		cli_msg("info: one CAMERA file, please");
		return cmd_usage_error(CMD_INFO_USAGE);
	}
	if ((cal = cli_load_camera(argv[optind], &fmt)) == NULL)
		return EXIT_FAIL;
	if (have_size)
		use_size(cal, size);
	rc = EXIT_FAIL;
	if (cli_out_open(&out, NULL) == 0) {
		print_info(out.f, cal, fmt, have_sensor ? sensor : NULL);
		rc = cli_out_commit(&out) == 0 ? EXIT_OK : EXIT_FAIL;
	}
	cli_free_camera(cal);
	return rc;
}
