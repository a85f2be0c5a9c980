/*
 * calibrate_run.c - the runs of `camcal calibrate`: one input to one
 * camera, several views of one camera (--joint), and a batch of inputs to
 * a directory (-O) with a table on stdout.  The outputs of a run are
 * opened before it calibrates and committed only when all are written.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "calibrate.h"
#include "cli.h"
#include "views.h"

/* The kept-point mask reject and RANSAC fill, n bytes (NULL otherwise). */

static unsigned char *kept_mask(const options *o, size_t n, int *fail)
{
	unsigned char *m;

	*fail = 0;
	if (!(o->co.reject > 0) && !o->co.ransac)
		return NULL;
	if ((m = malloc(n ? n : 1)) == NULL) {
		cli_msg("out of memory");
		*fail = 1;
	}
	return m;
}

/*
 * Pixels that --image-size contradicts: a tenth of the image or more
 * outside it, which W and H swapped would explain or not.  A warning only:
 * the pixel frame is the user's (design §1).
 */
void check_size(const options *o, const cc_corr *p, size_t n,
                const char *name)
{
	double w = o->width, h = o->height, x0, x1, y0, y1;

	if (o->width <= 0 || n == 0)
		return;
	x0 = x1 = p[0].x, y0 = y1 = p[0].y;
	for (size_t i = 1; i < n; i++) {
		x0 = fmin(x0, p[i].x), x1 = fmax(x1, p[i].x);
		y0 = fmin(y0, p[i].y), y1 = fmax(y1, p[i].y);
	}
	if (x1 <= 1.1 * w && y1 <= 1.1 * h && x0 >= -0.1 * w && y0 >= -0.1 * h)
		return;
	cli_msg("warning: %s: pixels from (%.6g, %.6g) to (%.6g, %.6g), beyond "
	        "the %dx%d image of --image-size%s", name, x0, y0, x1, y1,
	        o->width, o->height, x1 <= 1.1 * h && y1 <= 1.1 * w &&
	        x0 >= 0 && y0 >= 0 ? " (width and height swapped?)" : "");
}

/*
 * RANSAC's progress on a terminal: one line, "NAME: RANSAC: samples i/N"
 * (after "[i/n] " in a batch), rewritten in place at most 10 times a
 * second (not at all for a run shorter than 0.1 s), then cleared, or
 * given back to the batch's own "[i/n] NAME" line.
 */
typedef struct {
	const char *name; /* the input, as given */
	int i, nfiles;    /* the batch's counter; nfiles 0 for one input */
	int shown;        /* the progress line is on the terminal */
	double last;      /* when it was last written, seconds */
} progress;

static double monotonic(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress_label(const progress *p)
{
	if (p->nfiles > 0)
		fprintf(stderr, "[%d/%d] ", p->i, p->nfiles);
	cli_put_escaped(stderr, p->nfiles > 0 ? p->name
	                                      : cli_display_name(p->name));
}

static void progress_end(progress *p)
{
	if (p == NULL || !p->shown)
		return;
	fputc('\r', stderr);
	if (p->nfiles > 0)
		progress_label(p);
	fputs("\033[K", stderr);
	p->shown = 0;
	cli_line_pending = p->nfiles > 0; /* the batch's label is back */
}

static void ransac_progress(void *ctx, long done, long total)
{
	progress *p = ctx;
	double t;

	if (done >= total) {
		progress_end(p);
		return;
	}
	if ((t = monotonic()) - p->last < 0.1)
		return;
	p->last = t;
	p->shown = 1;
	fputc('\r', stderr);
	progress_label(p);
	fprintf(stderr, ": RANSAC: samples %ld/%ld\033[K", done, total);
	cli_line_pending = 1;
}

/*
 * Read and calibrate one input; prints its own errors.  *mask: see above.
 * pr: RANSAC's progress line (stderr is a terminal), or NULL.
 */
static int run_one(const options *o, const char *path, progress *pr,
                   cc_points *pts, cc_calib *c, unsigned char **mask)
{
	const char *name = cli_display_name(path);
	cc_calib_opts co = o->co;
	cc_error err;
	cc_status s;
	int fail, nwarn0 = cli_nwarn;

	memset(&err, 0, sizeof err);
	pts->n = 0;
	free(*mask);
	*mask = NULL;
	if ((s = cc_points_load(path, pts, &err)) != CC_OK) {
		cli_error(&err, s, name);
		return -1;
	}
	check_size(o, pts->p, pts->n, name);
	co.inliers = *mask = kept_mask(o, pts->n, &fail);
	if (fail)
		return -1;
	if (pr != NULL && co.ransac) {
		co.progress = ransac_progress;
		co.progress_ctx = pr;
		pr->last = monotonic();
	}
	s = cc_calibrate(pts->p, pts->n, &co, c, &err);
	progress_end(pr);
	if (s != CC_OK) {
		cli_error(&err, s, name);
		return -1;
	}
	cli_warnings(&err);
	c->cam.width = o->width;
	c->cam.height = o->height;
	if (o->verbose)
		calibrate_summary(name, c, NULL, cli_nwarn - nwarn0);
	return 0;
}

int calibrate_single(const options *o, const char *path)
{
	cc_points pts = { 0 };
	cc_calib *c = malloc(sizeof *c);
	unsigned char *mask = NULL;
	progress pr = { path, 0, 0, 0, 0 };
	outset out;
	int rc = EXIT_FAIL;

	if (c == NULL) {
		cli_msg("out of memory");
		return EXIT_FAIL;
	}
	if (outset_open(&out, o, o->output) != 0)
		goto done;
	if (run_one(o, path, isatty(STDERR_FILENO) ? &pr : NULL, &pts, c,
	            &mask) != 0 ||
	    outset_write(&out, o, c, &pts, NULL) != 0) {
		outset_abort(&out);
		goto done;
	}
	rc = outset_commit(&out) == 0 ? EXIT_OK : EXIT_FAIL;
done:
	cc_points_free(&pts);
	free(mask);
	free(c);
	return rc;
}

typedef struct {
	viewset v;
	cc_view_data *d;
	cc_view_result *vr;
	cc_calib *c;
	unsigned char *mask;
} joint_mem;

static void joint_free(joint_mem *m)
{
	views_free(&m->v);
	free(m->d), free(m->vr), free(m->c), free(m->mask);
}

/* Every file's views, and what the calibration needs beside them. */
static int joint_load(const options *o, int nfiles, char **files,
                      joint_mem *m, size_t *total)
{
	*total = 0;
	for (int k = 0; k < nfiles; k++)
		if (views_load(&m->v, files[k], o->board.cols ? &o->board : NULL))
			return -1;
	if (m->v.skipped > 0)
		cli_msg("warning: %d image%s without a board skipped",
		        m->v.skipped, m->v.skipped == 1 ? "" : "s");
	if (m->v.n == 0) {
		cli_msg("no views: no image had the board");
		return -1;
	}
	m->d = calloc((size_t)m->v.n, sizeof *m->d);
	m->vr = calloc((size_t)m->v.n, sizeof *m->vr);
	m->c = malloc(sizeof *m->c);
	if (m->d == NULL || m->vr == NULL || m->c == NULL) {
		cli_msg("out of memory");
		return -1;
	}
	for (int k = 0; k < m->v.n; k++) {
		m->d[k].pts = m->v.pts[k].p;
		m->d[k].n = m->v.pts[k].n;
		*total += m->d[k].n;
		check_size(o, m->d[k].pts, m->d[k].n, m->v.names[k]);
	}
	return 0;
}

/*
 * A board seen from its back in some views and its front in others: the
 * corners of those views are listed in the mirror order (a square board's
 * rows and columns swapped).  A board turned by 180 degrees cannot be
 * told from its pose, and does not matter for one camera (design §7.6).
 */
static void check_sides(const joint_mem *m)
{
	int front = 0, nv = m->c->nviews;

	for (int k = 0; k < nv; k++)
		front += m->vr[k].cam.R[2][2] < 0; /* board normal toward us */
	for (int k = 0; k < nv && front > 0 && front < nv; k++)
		if ((m->vr[k].cam.R[2][2] < 0) != (2 * front >= nv))
			cli_msg("warning: view %d (%s): the board is seen from the "
			        "other side than in most views: its corners are "
			        "listed in the mirror order (rows and columns "
			        "swapped?)", k + 1, m->v.names[k]);
}

/*
 * Views that share a name (a file given twice, an image met twice in a
 * corners.vnl): the camera file keeps the names as given, and project
 * refuses such a name for --view (its number tells them apart).
 */
static void check_names(const viewset *v)
{
	int count = 0, first = 0, of = 0;

	for (int k = 1; k < v->n; k++)
		for (int j = 0; j < k; j++)
			if (strcmp(v->names[j], v->names[k]) == 0) {
				if (count++ == 0)
					first = k, of = j;
				break;
			}
	if (count == 0)
		return;
	cli_nwarn++;
	fprintf(stderr, "%s: warning: %d of %d views %s the name of an "
	        "earlier one (the first: view %d = view %d, ", cli_prog, count,
	        v->n, count == 1 ? "has" : "have", first + 1, of + 1);
	cli_put_escaped(stderr, v->names[first]);
	fprintf(stderr, "); project --view takes their numbers, not the "
	        "name\n");
}

/* Load and calibrate the views; 0, or -1 after a message. */
static int joint_calibrate(const options *o, int nfiles, char **files,
                           joint_mem *m)
{
	cc_calib_opts co = o->co;
	cc_error err;
	size_t total;
	cc_status s;
	int fail, nwarn0 = cli_nwarn;

	memset(&err, 0, sizeof err);
	if (joint_load(o, nfiles, files, m, &total) != 0)
		return -1;
	co.inliers = m->mask = kept_mask(o, total, &fail);
	if (fail)
		return -1;
	s = cc_calibrate_joint(m->d, m->v.n, &co, m->c, m->vr, &err);
	if (s != CC_OK) {
		cli_error(&err, s, NULL);
		return -1;
	}
	cli_warnings(&err);
	check_names(&m->v);
	m->c->view_names = (const char *const *)m->v.names;
	m->c->cam.width = o->width;
	m->c->cam.height = o->height;
	for (int k = 0; k < m->v.n; k++)
		m->vr[k].cam.width = o->width, m->vr[k].cam.height = o->height;
	if (o->board.cols)
		check_sides(m);
	/* the residuals and the plot are of the board as refined */
	for (int k = 0; m->c->warp && k < m->v.n; k++)
		cc_board_warp(m->c->warp_extent, m->c->warp_k, m->v.pts[k].p,
		              m->v.pts[k].n);
	if (o->verbose)
		calibrate_summary("joint", m->c, m->v.names,
		                  cli_nwarn - nwarn0);
	return 0;
}

int calibrate_joint(const options *o, int nfiles, char **files)
{
	joint_mem m;
	outset out;
	int rc = EXIT_FAIL;

	memset(&m, 0, sizeof m);
	if (outset_open(&out, o, o->output) == 0) {
		if (joint_calibrate(o, nfiles, files, &m) != 0 ||
		    outset_write(&out, o, m.c, NULL, m.d) != 0)
			outset_abort(&out);
		else if (outset_commit(&out) == 0)
			rc = EXIT_OK;
	}
	joint_free(&m);
	return rc;
}

char *dir_yaml(const char *dir, const char *name, size_t len)
{
	size_t dl = strlen(dir);
	char *out;

	while (dl > 1 && dir[dl - 1] == '/')
		dl--; /* "cams/" and "cams" name one directory */
	out = malloc(dl + len + 8);
	if (out != NULL)
		sprintf(out, "%.*s%s%.*s.yaml", (int)dl, dir,
		        dir[dl - 1] == '/' ? "" : "/", (int)len, name);
	return out;
}

char *batch_path(const char *dir, const char *path)
{
	const char *base = strrchr(path, '/'), *dot;

	base = base ? base + 1 : path;
	dot = strrchr(base, '.');
	return dir_yaml(dir, base, dot && dot != base ? (size_t)(dot - base)
	                                              : strlen(base));
}

/* One line of the batch table; file names escaped (tabs, newlines). */
static void batch_row(const char *file, const cc_points *pts,
                      const cc_calib *c, int ok)
{
	double K[3][3];

	cli_put_escaped(stdout, file);
	if (!ok) {
		printf("\t%zu\t\t\t\t\t\t\tfailed\n", pts->n);
		return;
	}
	if (c->affine) {
		printf("\t%zu\t%.6f\t%.6f\t-\t-\t-\t-\tok\n", c->final.n,
		       c->final.rms, c->final.max);
		return;
	}
	cc_camera_K(&c->cam.in, K);
	printf("\t%zu\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\tok\n", c->final.n,
	       c->final.rms, c->final.max, K[0][0], K[1][1], K[0][2], K[1][2]);
}

/*
 * Calibrate one input of a batch into its file; 1 when it worked.  pr:
 * the progress line on a terminal, or NULL.
 */
static int batch_one(const options *o, const char *file, progress *pr,
                     cc_points *pts, cc_calib *c, unsigned char **mask)
{
	char *dst = batch_path(o->outdir, file);
	outset out;
	int ok = 0;

	if (dst == NULL) {
		cli_msg("out of memory");
		return 0;
	}
	if (outset_open(&out, o, dst) == 0) {
		if (run_one(o, file, pr, pts, c, mask) != 0 ||
		    outset_write(&out, o, c, pts, NULL) != 0)
			outset_abort(&out);
		else
			ok = outset_commit(&out) == 0;
	}
	free(dst);
	return ok;
}

int calibrate_batch(const options *o, int nfiles, char **files)
{
	cc_points pts = { 0 };
	cc_calib *c = malloc(sizeof *c);
	unsigned char *mask = NULL;
	int failed = 0, tty = isatty(STDERR_FILENO);

	if (c == NULL) {
		cli_msg("out of memory");
		return EXIT_FAIL;
	}
	printf("file\tpoints\trms_px\tmax_px\tfx\tfy\tcx\tcy\tstatus\n");
	for (int i = 0; i < nfiles; i++) {
		progress pr = { files[i], i + 1, nfiles, 0, 0 };
		int ok;
		if (tty) {
			fputc('\r', stderr);
			progress_label(&pr);
			fprintf(stderr, "\033[K");
			cli_line_pending = 1;
		}
		ok = batch_one(o, files[i], tty ? &pr : NULL, &pts, c, &mask);
		failed += !ok;
		if (tty)
			fprintf(stderr, "\r\033[K"); /* the row gets a line of its own */
		cli_line_pending = 0;
		batch_row(files[i], &pts, c, ok);
	}
	if (tty)
		fprintf(stderr, "\r\033[K");
	cc_points_free(&pts);
	free(mask);
	free(c);
	if (fflush(stdout) != 0 || ferror(stdout)) {
		cli_msg("standard output: write error");
		return EXIT_FAIL;
	}
	if (failed)
		cli_msg("%d of %d inputs failed", failed, nfiles);
	return failed ? EXIT_FAIL : EXIT_OK;
}
