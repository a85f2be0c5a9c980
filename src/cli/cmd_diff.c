/*
 * cmd_diff.c - `camcal diff`: how differently two cameras project, over
 * a grid of the image, after the rotation between their frames is fitted
 * away (design §4.14).
 */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd.h"
#include "imagemap.h"
#include "output.h"

#define PI 3.14159265358979323846

enum { O_GRID = 256, O_NOROT, O_SIZE, O_PLOT };

static const struct option diff_opts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "grid", required_argument, NULL, O_GRID },
	{ "no-rotation", no_argument, NULL, O_NOROT },
	{ "image-size", required_argument, NULL, O_SIZE },
	{ "plot", required_argument, NULL, O_PLOT },
	{ NULL, 0, NULL, 0 }
};

typedef struct {
	int grid, norot, have_size;
	double size[2];
	const char *plot;
} diff_args;

static int parse_diff(int argc, char **argv, diff_args *da)
{
	long g;
	int c;

	memset(da, 0, sizeof *da);
	da->grid = MAP_GRID;
	optind = 1;
	while ((c = getopt_long(argc, argv, "h", diff_opts, NULL)) != -1) {
		if (c == 'h')
			return cmd_help(CMD_DIFF_USAGE, CMD_DIFF_OPTIONS);
		if (c == O_GRID && cli_long(optarg, 2, MAP_GRID_MAX, &g) == 0)
			da->grid = (int)g;
		else if (c == O_NOROT)
			da->norot = 1;
		else if (c == O_SIZE &&
		         cli_size(optarg, &da->size[0], &da->size[1], 1) == 0)
			da->have_size = 1;
		else if (c == O_PLOT && cli_out_check("--plot", optarg) == 0)
			da->plot = optarg;
		else {
			if (c == O_GRID || c == O_SIZE)
				cli_msg("invalid argument for --%s: '%s' (%s)",
				        c == O_GRID ? "grid" : "image-size", optarg,
				        c == O_GRID ? "2 to 200 nodes a side"
				                    : "WxH, whole pixels");
			return cmd_usage_error(CMD_DIFF_USAGE);
		}
	}
	if (argc - optind != 2) {
		cli_msg("diff: two CAMERA files, please");
		return cmd_usage_error(CMD_DIFF_USAGE);
	}
	if (cli_is_stdin(argv[optind]) && cli_is_stdin(argv[optind + 1])) {
		cli_msg("diff: the two cameras cannot both be standard input "
		        "(it is read once)");
		return EXIT_USAGE;
	}
	if (da->plot != NULL) {
		const char *outs[1] = { da->plot }, *names[1] = { "--plot" };
		if (cli_out_paths(outs, names, 1,
		                  (const char *const *)argv + optind, 2))
			return EXIT_USAGE;
	}
	return -1;
}

/* The image both are compared over: --image-size, or the files' own. */
static int image_size(cc_calib *a, cc_calib *b, const diff_args *da,
                      const char *na, const char *nb)
{
	cc_camera *ca = &a->cam, *cb = &b->cam;

	if (da->have_size) {
		ca->width = cb->width = (int)da->size[0];
		ca->height = cb->height = (int)da->size[1];
		return 0;
	}
	if (ca->width > 0 && cb->width > 0 &&
	    (ca->width != cb->width || ca->height != cb->height)) {
		cli_msg("%s is %dx%d but %s is %dx%d: not one image (--image-size "
		        "WxH compares them over one)", na, ca->width, ca->height,
		        nb, cb->width, cb->height);
		return -1;
	}
	if (ca->width <= 0)
		ca->width = cb->width, ca->height = cb->height;
	if (ca->width <= 0) {
		cli_msg("diff: neither file gives the image size (--image-size "
		        "WxH)");
		return -1;
	}
	return 0;
}

static void report(FILE *f, const cc_diff *d, const cc_camera *a, int n,
                   int norot)
{
	double ang = sqrt(d->w[0] * d->w[0] + d->w[1] * d->w[1] +
	                  d->w[2] * d->w[2]);

	fprintf(f, "grid: %d x %d over %d x %d px\n", n, n, a->width,
	        a->height);
	if (norot)
		fprintf(f, "rotation: none (--no-rotation)\n");
	else
		fprintf(f, "rotation fitted (deg): %.17g about %.17g %.17g %.17g\n",
		        ang * (180 / PI), ang > 0 ? d->w[0] / ang : 0,
		        ang > 0 ? d->w[1] / ang : 0, ang > 0 ? d->w[2] / ang : 1);
	fprintf(f, "pixels compared: %d", d->n);
	if (d->skipped > 0)
		fprintf(f, " (%d without a ray or pixel in one of them)",
		        d->skipped);
	fprintf(f, "\nrms (px): %.17g\nmax (px): %.17g at %.17g %.17g\n",
	        d->rms, d->max, d->max_at[0], d->max_at[1]);
}

static int compare(cc_calib *a, cc_calib *b, const diff_args *da,
                   FILE *out, FILE *plot)
{
	double *v = malloc((size_t)da->grid * (size_t)da->grid * sizeof *v);
	cc_error err;
	cc_diff d;
	cc_status s;
	int rc = EXIT_FAIL;

	memset(&err, 0, sizeof err);
	if (v == NULL) {
		cli_msg("out of memory");
		return EXIT_FAIL;
	}
	s = cc_camera_diff(&a->cam, &b->cam, da->grid, !da->norot, v, &d, &err);
	if (s != CC_OK) {
		cli_error(&err, s, "diff");
	} else {
		report(out, &d, &a->cam, da->grid, da->norot);
		rc = EXIT_OK;
		if (plot != NULL &&
		    cc_svg_write_map(plot, &a->cam, da->grid, v, NULL, 0,
		                     da->norot ? "Projection difference (px)"
		                     : "Projection difference (px), the rotation "
		                       "between the frames fitted away", "px",
		                     &err) != CC_OK) {
			cli_error(&err, CC_ERR_IO, da->plot);
			rc = EXIT_FAIL;
		}
	}
	free(v);
	return rc;
}

int cmd_diff(int argc, char **argv)
{
	diff_args da;
	cc_calib *a = NULL, *b = NULL;
	cli_out out, plot;
	int rc, opened = 0;

	if ((rc = parse_diff(argc, argv, &da)) >= 0)
		return rc;
	if (da.plot != NULL && cli_out_open(&plot, da.plot) != 0)
		return EXIT_FAIL;
	rc = EXIT_FAIL;
	if ((opened = cli_out_open(&out, NULL) == 0) &&
	    (a = cli_load_camera(argv[optind], NULL)) != NULL &&
	    (b = cli_load_camera(argv[optind + 1], NULL)) != NULL) {
		if (a->affine || b->affine)
			cli_msg("diff: an affine camera has no rays to compare");
		else if (image_size(a, b, &da, cli_display_name(argv[optind]),
		                    cli_display_name(argv[optind + 1])) == 0)
			rc = compare(a, b, &da, out.f, da.plot ? plot.f : NULL);
	}
	if (rc == EXIT_OK) { /* the plot renamed only once stdout is out */
		cli_out *v[2] = { &out, &plot };
		rc = cli_out_commit_all(v, da.plot != NULL ? 2 : 1) == 0
		             ? EXIT_OK : EXIT_FAIL;
	} else {
		if (opened)
			cli_out_abort(&out);
		if (da.plot != NULL)
			cli_out_abort(&plot);
	}
	if (a != NULL)
		cli_free_camera(a);
	if (b != NULL)
		cli_free_camera(b);
	return rc;
}
