/*
 * test_rigyaml.c - the rig files (src/format/rigfile.c, rig_yaml.c,
 * rig_stereo.c): round trips of a rig filled by hand in the camcal,
 * OpenCV and Kalibr layouts (the same doubles; a camcal file written
 * again gives the same bytes), what the OpenCV and ROS files hold (read
 * with libyaml itself), the writers' refusals, and hostile files, each
 * of which must give an error naming the file, the line and the key.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "camcal.h"
#include "testutil.h"
#include "suite_main.h"

/* ------------------------------------------------------------------ */
/* A rig by hand                                                       */

/* A covariance consistent with the sigma: the diagonal their squares,
   a few correlations of 0.3 between neighbours (positive definite). */
static void make_cov(cc_rig_camera *c, int pose)
{
	cc_covariance *cv = &c->cov;
	double s[CC_P_ALL];
	int n = 0;

	for (int i = 0; i < CC_P_COUNT; i++)
		if (c->sigma[i] >= 0)
			s[n] = c->sigma[i], cv->idx[n++] = i;
	for (int i = 0; pose && i < 6; i++)
		s[n] = c->sigma_pose[i], cv->idx[n++] = CC_P_RX + i;
	cv->n = n;
	memset(cv->C, 0, sizeof cv->C);
	for (int i = 0; i < n; i++) {
		cv->C[i * n + i] = s[i] * s[i];
		if (i % 2 == 1)
			cv->C[i * n + i - 1] = cv->C[(i - 1) * n + i] =
			        0.3 * s[i] * s[i - 1];
	}
}

/*
 * Camera k of a rig: brown k1 k2 p1 p2 (k3 0: Kalibr's radtan holds it),
 * zero skew, 640 x 480; camera k > 0 turned a little and moved along x.
 */
static void make_camera(tu_rng *g, int k, const char *name, cc_rig_camera *c)
{
	double w[3], O[3];

	memset(c, 0, sizeof *c);
	snprintf(c->name, sizeof c->name, "%s", name);
	c->cam.in.alpha = tu_uniform(g, 700, 900);
	c->cam.in.beta = c->cam.in.alpha * tu_uniform(g, 0.99, 1.01);
	c->cam.in.theta_deg = 90;
	c->cam.in.x0 = tu_uniform(g, 300, 340);
	c->cam.in.y0 = tu_uniform(g, 220, 260);
	c->cam.dist.model = CC_DIST_BROWN;
	c->cam.dist.nrad = 2;
	c->cam.dist.tangential = 1;
	for (int j = 0; j < 4; j++)
		c->cam.dist.k[j] = tu_uniform(g, -0.1, 0.1);
	c->cam.width = 640, c->cam.height = 480;
	for (int j = 0; j < 3; j++)
		w[j] = k == 0 ? 0 : tu_uniform(g, -0.05, 0.05);
	cc_rodrigues(w, c->cam.R);
	if (k == 0)
		memset(c->cam.R, 0, sizeof c->cam.R), c->cam.R[0][0] =
		        c->cam.R[1][1] = c->cam.R[2][2] = 1;
	c->cam.t[0] = -0.12 * k;
	c->cam.t[1] = k ? tu_uniform(g, -0.01, 0.01) : 0;
	c->cam.t[2] = k ? tu_uniform(g, -0.01, 0.01) : 0;
	cc_camera_center(&c->cam, O);
	c->baseline = sqrt(O[0] * O[0] + O[1] * O[1] + O[2] * O[2]);
	for (int i = 0; i < CC_P_COUNT; i++)
		c->sigma[i] = -1;
	c->sigma[CC_P_ALPHA] = tu_uniform(g, 0.1, 1);
	c->sigma[CC_P_BETA] = tu_uniform(g, 0.1, 1);
	c->sigma[CC_P_X0] = tu_uniform(g, 0.1, 1);
	c->sigma[CC_P_Y0] = tu_uniform(g, 0.1, 1);
	for (int j = 0; j < 4; j++)
		c->sigma[CC_P_D0 + j] = tu_uniform(g, 1e-4, 1e-3);
	c->sigma_fy = c->sigma[CC_P_BETA] * 1.0000001;
	for (int i = 0; i < 6; i++)
		c->sigma_pose[i] = k ? tu_uniform(g, 1e-4, 1e-3) : -1;
	c->sigma_baseline = k ? tu_uniform(g, 1e-4, 1e-3) : -1;
	make_cov(c, k > 0);
	c->fit.n = 200 + 10 * (size_t)k;
	c->fit.rms = tu_uniform(g, 0.1, 0.3);
	c->fit.max = tu_uniform(g, 0.5, 1);
	c->fit.nworst = 2;
	c->fit.worst[0].index = 17, c->fit.worst[0].err = c->fit.max;
	c->fit.worst[1].index = 3, c->fit.worst[1].err = c->fit.max * 0.9;
	c->nviews = 9 + k;
	c->planar = 1;
}

/* The pair's rectification, as the rig reader recomputes it. */
static void make_rect(cc_rig *r)
{
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_stereo_rectify(&r->cams[0].cam, &r->cams[1].cam,
	                                (const double (*)[3])r->cams[1].cam.R,
	                                r->cams[1].cam.t, 0, 0, 0, &r->rect,
	                                &err) == CC_OK, "%s", err.msg);
	r->rectified = 1;
}

/* The baseline's 1-sigma of the covariance, sqrt(t' C_t t) / |t|. */
static double baseline_sigma(const cc_rig_camera *c)
{
	const cc_covariance *cv = &c->cov;
	double v = 0, b = sqrt(c->cam.t[0] * c->cam.t[0] +
	                       c->cam.t[1] * c->cam.t[1] +
	                       c->cam.t[2] * c->cam.t[2]);
	int at[3] = { -1, -1, -1 };

	for (int i = 0; i < cv->n; i++)
		if (cv->idx[i] >= CC_P_TX && cv->idx[i] <= CC_P_TZ)
			at[cv->idx[i] - CC_P_TX] = i;
	ck_assert(at[0] >= 0 && at[1] >= 0 && at[2] >= 0 && b > 0);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			v += c->cam.t[i] * c->cam.t[j] * cv->C[at[i] * cv->n + at[j]];
	return sqrt(v) / b;
}

static void make_rig(uint64_t seed, int ncams, int rectified, cc_rig *r)
{
	static const char *const names[] = { "left", "right", "third",
	                                     "fourth" };
	tu_rng g;

	memset(r, 0, sizeof *r);
	tu_seed(&g, seed);
	r->ncams = ncams;
	for (int k = 0; k < ncams; k++)
		make_camera(&g, k, names[k], &r->cams[k]);
	r->ninstants = 12;
	r->lm.iterations = 17;
	r->lm.reason = CC_LM_SMALL_COST_CHANGE;
	r->lm.converged = 1;
	r->sigma_hat = tu_uniform(&g, 0.1, 0.3);
	r->final.n = 0;
	for (int k = 0; k < ncams; k++) {
		r->final.n += r->cams[k].fit.n;
		if (k > 0)
			r->cams[k].sigma_baseline = baseline_sigma(&r->cams[k]);
	}
	r->used = r->final.n;
	r->final.rms = tu_uniform(&g, 0.1, 0.3);
	r->final.max = tu_uniform(&g, 0.5, 1);
	r->nfree = 8 * ncams + 6 * (ncams - 1) + 6 * 12;
	if (rectified)
		make_rect(r);
}

/* ------------------------------------------------------------------ */
/* Files                                                               */

static FILE *write_rig(const cc_rig *r, cc_format fmt, int cam,
                       cc_status want, cc_error *err)
{
	FILE *f = tmpfile();

	ck_assert_ptr_nonnull(f);
	memset(err, 0, sizeof *err);
	ck_assert_msg(cc_rig_write(f, r, fmt, cam, err) == want, "%s: %s",
	              cc_format_name(fmt), err->msg);
	rewind(f);
	return f;
}

static char *slurp(FILE *f)
{
	long n;
	char *s;

	fseek(f, 0, SEEK_END);
	n = ftell(f);
	rewind(f);
	s = malloc((size_t)n + 1);
	ck_assert_ptr_nonnull(s);
	ck_assert_int_eq(fread(s, 1, (size_t)n, f), (size_t)n);
	s[n] = '\0';
	rewind(f);
	return s;
}

static void read_back(const cc_rig *in, cc_format fmt, cc_rig *out)
{
	cc_error err;
	cc_format got;
	FILE *f = write_rig(in, fmt, 0, CC_OK, &err);

	ck_assert_msg(cc_rig_read(f, "rt", out, &got, &err) == CC_OK, "%s: %s",
	              cc_format_name(fmt), err.msg);
	ck_assert_int_eq(got, fmt);
	fclose(f);
}

static cc_status read_text(const char *text, cc_rig *r, cc_error *err)
{
	FILE *f = tmpfile();
	cc_status s;

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(fwrite(text, 1, strlen(text), f), strlen(text));
	rewind(f);
	memset(err, 0, sizeof *err);
	s = cc_rig_read(f, "rig.yaml", r, NULL, err);
	fclose(f);
	return s;
}

/* Same doubles, bit for bit (files have no -0). */
static void same(const double *a, const double *b, int n, const char *what)
{
	for (int i = 0; i < n; i++)
		ck_assert_msg(a[i] == b[i], "%s[%d]: %.17g != %.17g", what, i,
		              a[i], b[i]);
}

/* What every layout holds of a camera: the lens and the image size. */
static void same_lens(const cc_camera *a, const cc_camera *b)
{
	same(&a->in.alpha, &b->in.alpha, 1, "alpha");
	same(&a->in.beta, &b->in.beta, 1, "beta");
	same(&a->in.theta_deg, &b->in.theta_deg, 1, "theta");
	same(&a->in.x0, &b->in.x0, 1, "x0");
	same(&a->in.y0, &b->in.y0, 1, "y0");
	ck_assert_int_eq(a->dist.model, b->dist.model);
	ck_assert_int_eq(cc_dist_count(&a->dist), cc_dist_count(&b->dist));
	same(a->dist.k, b->dist.k, cc_dist_count(&a->dist), "k");
	ck_assert_int_eq(a->width, b->width);
	ck_assert_int_eq(a->height, b->height);
}

static void same_rect(const cc_stereo_rect *a, const cc_stereo_rect *b)
{
	same(&a->R1[0][0], &b->R1[0][0], 9, "R1");
	same(&a->R2[0][0], &b->R2[0][0], 9, "R2");
	same(&a->P1[0][0], &b->P1[0][0], 12, "P1");
	same(&a->P2[0][0], &b->P2[0][0], 12, "P2");
	same(&a->Q[0][0], &b->Q[0][0], 16, "Q");
	same(&a->E[0][0], &b->E[0][0], 9, "E");
	same(&a->F[0][0], &b->F[0][0], 9, "F");
	ck_assert_int_eq(a->width, b->width);
	ck_assert_int_eq(a->height, b->height);
	ck_assert_int_eq(a->vertical, b->vertical);
}

/* ---- libyaml itself ---- */

typedef struct {
	yaml_document_t doc;
} ydoc;

static void ydoc_load(ydoc *d, FILE *f)
{
	char *s = slurp(f), *body = s;
	yaml_parser_t p;

	if (strncmp(s, "%YAML:1.0\n", 10) == 0)
		body += 10;
	ck_assert(yaml_parser_initialize(&p));
	yaml_parser_set_input_string(&p, (unsigned char *)body, strlen(body));
	ck_assert_msg(yaml_parser_load(&p, &d->doc), "libyaml: %s", p.problem);
	yaml_parser_delete(&p);
	free(s);
}

static yaml_node_t *ynode(ydoc *d, yaml_node_t *m, const char *key)
{
	yaml_node_pair_t *p;

	if (m == NULL)
		m = yaml_document_get_root_node(&d->doc);
	ck_assert_int_eq(m->type, YAML_MAPPING_NODE);
	for (p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top;
	     p++) {
		yaml_node_t *k = yaml_document_get_node(&d->doc, p->key);
		if (strcmp((char *)k->data.scalar.value, key) == 0)
			return yaml_document_get_node(&d->doc, p->value);
	}
	return NULL;
}

static double ynum(yaml_node_t *n)
{
	ck_assert_ptr_nonnull(n);
	ck_assert_int_eq(n->type, YAML_SCALAR_NODE);
	return strtod((char *)n->data.scalar.value, NULL);
}

/* The data of matrix key ({rows, cols, data}), rows x cols of them. */
static void ymat(ydoc *d, const char *key, int rows, int cols, double *v)
{
	yaml_node_t *m = ynode(d, NULL, key), *s;

	ck_assert_msg(m != NULL, "no %s", key);
	ck_assert_int_eq((int)ynum(ynode(d, m, "rows")), rows);
	ck_assert_int_eq((int)ynum(ynode(d, m, "cols")), cols);
	s = ynode(d, m, "data");
	ck_assert_int_eq(s->data.sequence.items.top - s->data.sequence.items.start,
	                 rows * cols);
	for (int i = 0; i < rows * cols; i++)
		v[i] = ynum(yaml_document_get_node(&d->doc,
		                                   s->data.sequence.items.start[i]));
}

/* ------------------------------------------------------------------ */
/* Round trips                                                         */

static void same_camera(const cc_rig_camera *a, const cc_rig_camera *b)
{
	ck_assert_str_eq(a->name, b->name);
	same_lens(&a->cam, &b->cam);
	same(&a->cam.R[0][0], &b->cam.R[0][0], 9, "R");
	same(a->cam.t, b->cam.t, 3, "t");
	ck_assert_int_eq(a->cam.mirrored, b->cam.mirrored);
	same(a->sigma, b->sigma, CC_P_COUNT, "sigma");
	same(&a->sigma_fy, &b->sigma_fy, 1, "sigma_fy");
	same(a->sigma_pose, b->sigma_pose, 6, "sigma_pose");
	same(&a->baseline, &b->baseline, 1, "baseline");
	same(&a->sigma_baseline, &b->sigma_baseline, 1, "sigma_baseline");
	ck_assert_int_eq(a->cov.n, b->cov.n);
	for (int i = 0; i < a->cov.n; i++)
		ck_assert_int_eq(a->cov.idx[i], b->cov.idx[i]);
	same(a->cov.C, b->cov.C, a->cov.n * a->cov.n, "cov");
	ck_assert_uint_eq(a->fit.n, b->fit.n);
	same(&a->fit.rms, &b->fit.rms, 1, "fit.rms");
	same(&a->fit.max, &b->fit.max, 1, "fit.max");
	ck_assert_int_eq(a->fit.nworst, b->fit.nworst);
	for (int i = 0; i < a->fit.nworst; i++) {
		ck_assert_uint_eq(a->fit.worst[i].index, b->fit.worst[i].index);
		same(&a->fit.worst[i].err, &b->fit.worst[i].err, 1, "worst");
	}
	ck_assert_int_eq(a->nviews, b->nviews);
	ck_assert_int_eq(a->planar, b->planar);
}

START_TEST(camcal_round_trip)
{
	cc_rig *a = malloc(sizeof *a), *b = malloc(sizeof *b);
	cc_error err;
	int ncams = 2 + _i % 3;

	ck_assert(a != NULL && b != NULL);
	make_rig(100 + (uint64_t)_i, ncams, _i < 3, a);
	read_back(a, CC_FMT_CAMCAL, b);
	ck_assert_int_eq(b->ncams, ncams);
	for (int k = 0; k < ncams; k++)
		same_camera(&a->cams[k], &b->cams[k]);
	ck_assert_int_eq(b->ninstants, a->ninstants);
	ck_assert_int_eq(b->lm.iterations, a->lm.iterations);
	ck_assert_int_eq(b->lm.reason, a->lm.reason);
	ck_assert_int_eq(b->lm.converged, 1);
	same(&a->sigma_hat, &b->sigma_hat, 1, "sigma_hat");
	ck_assert_uint_eq(b->final.n, a->final.n);
	ck_assert_uint_eq(b->used, a->used);
	same(&a->final.rms, &b->final.rms, 1, "final.rms");
	same(&a->final.max, &b->final.max, 1, "final.max");
	ck_assert_int_eq(b->nfree, a->nfree);
	ck_assert_int_eq(b->rectified, a->rectified);
	if (a->rectified) {
		same_rect(&a->rect, &b->rect);
		same(&a->rect.alpha, &b->rect.alpha, 1, "alpha");
	}
	/* written again: the same bytes */
	{
		FILE *f1 = write_rig(a, CC_FMT_CAMCAL, 0, CC_OK, &err);
		FILE *f2 = write_rig(b, CC_FMT_CAMCAL, 0, CC_OK, &err);
		char *s1 = slurp(f1), *s2 = slurp(f2);
		ck_assert_str_eq(s1, s2);
		ck_assert_ptr_nonnull(strstr(s1, "model: rig\nreference: left\n"));
		free(s1), free(s2);
		fclose(f1), fclose(f2);
	}
	free(a), free(b);
}
END_TEST

/* The epipolar constraint x2^T F x1 = 0 of F as written, on points seen
   by both cameras (no distortion: F is of the pinhole cameras). */
static void check_F(const cc_rig *r, const double F[9], const double E[9])
{
	tu_rng g;

	tu_seed(&g, 7);
	for (int n = 0; n < 20; n++) {
		double P[3] = { tu_uniform(&g, -1, 1), tu_uniform(&g, -1, 1),
		                tu_uniform(&g, 3, 6) }, P2[3], x1[3], x2[3], y1[3],
		       y2[3], e = 0, ee = 0, K1[3][3], K2[3][3];
		cc_camera_K(&r->cams[0].cam.in, K1);
		cc_camera_K(&r->cams[1].cam.in, K2);
		for (int i = 0; i < 3; i++)
			P2[i] = r->cams[1].cam.R[i][0] * P[0] +
			        r->cams[1].cam.R[i][1] * P[1] +
			        r->cams[1].cam.R[i][2] * P[2] + r->cams[1].cam.t[i];
		for (int i = 0; i < 3; i++) {
			y1[i] = P[i] / P[2], y2[i] = P2[i] / P2[2];
		}
		for (int i = 0; i < 3; i++) {
			x1[i] = K1[i][0] * y1[0] + K1[i][1] * y1[1] + K1[i][2];
			x2[i] = K2[i][0] * y2[0] + K2[i][1] * y2[1] + K2[i][2];
		}
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) {
				e += x2[i] * F[3 * i + j] * x1[j];
				ee += y2[i] * E[3 * i + j] * y1[j];
			}
		/* |x| ~ 1000 px, F ~ 1e-6 .. 1: rounding leaves 1e-9 */
		ck_assert_msg(fabs(e) < 1e-9, "x2' F x1 = %g", e);
		ck_assert_msg(fabs(ee) < 1e-12, "y2' E y1 = %g", ee);
	}
	ck_assert(F[8] == 1);
}

START_TEST(opencv_round_trip)
{
	cc_rig *a = malloc(sizeof *a), *b = malloc(sizeof *b);
	cc_error err;
	double v[16];
	FILE *f;
	ydoc d;

	ck_assert(a != NULL && b != NULL);
	make_rig(200 + (uint64_t)_i, 2, _i != 1, a);
	if (_i == 2) { /* one camera above the other */
		a->rect.P2[1][3] = a->rect.P2[0][3];
		a->rect.P2[0][3] = 0;
		a->rect.vertical = 1;
	}
	read_back(a, CC_FMT_OPENCV, b);
	ck_assert_int_eq(b->ncams, 2);
	ck_assert_str_eq(b->cams[0].name, "cam0");
	ck_assert_str_eq(b->cams[1].name, "cam1");
	for (int k = 0; k < 2; k++) {
		same_lens(&a->cams[k].cam, &b->cams[k].cam);
		same(&a->cams[k].cam.R[0][0], &b->cams[k].cam.R[0][0], 9, "R");
		same(a->cams[k].cam.t, b->cams[k].cam.t, 3, "t");
		ck_assert(b->cams[k].sigma[CC_P_ALPHA] == -1);
	}
	same(&a->final.rms, &b->final.rms, 1, "avg_reprojection_error");
	ck_assert_int_eq(b->rectified, a->rectified);
	if (a->rectified)
		same_rect(&a->rect, &b->rect);
	/* the file itself: OpenCV's shapes, and E, F of this pair */
	f = write_rig(a, CC_FMT_OPENCV, 0, CC_OK, &err);
	ydoc_load(&d, f);
	fclose(f);
	ymat(&d, "D1", 1, 5, v);
	same(v, a->cams[0].cam.dist.k, 5, "D1");
	ymat(&d, "T", 3, 1, v);
	same(v, a->cams[1].cam.t, 3, "T");
	ck_assert(ynum(ynode(&d, NULL, "image_width")) == 640);
	ck_assert_int_eq(ynode(&d, NULL, "R1") != NULL, a->rectified);
	if (!a->rectified) {
		double E[9], F[9];
		ymat(&d, "E", 3, 3, E);
		ymat(&d, "F", 3, 3, F);
		check_F(a, F, E);
	}
	yaml_document_delete(&d.doc);
	free(a), free(b);
}
END_TEST

START_TEST(opencv_fisheye)
{
	cc_rig *a = malloc(sizeof *a), *b = malloc(sizeof *b);
	cc_error err;
	double v[4];
	FILE *f;
	ydoc d;

	ck_assert(a != NULL && b != NULL);
	make_rig(300, 2, 1, a);
	for (int k = 0; k < 2; k++) {
		cc_distortion *dd = &a->cams[k].cam.dist;
		dd->model = CC_DIST_FISHEYE, dd->nrad = 4, dd->tangential = 0;
		dd->k[2] = 0.001 * (k + 1), dd->k[3] = -0.0005;
		a->cams[k].cov.n = 0;
	}
	f = write_rig(a, CC_FMT_OPENCV, 0, CC_OK, &err);
	ydoc_load(&d, f);
	ck_assert(ynum(ynode(&d, NULL, "fisheye_model")) == 1);
	ymat(&d, "D2", 4, 1, v);
	same(v, a->cams[1].cam.dist.k, 4, "D2");
	yaml_document_delete(&d.doc);
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_rig_read(f, "fe", b, NULL, &err) == CC_OK, "%s", err.msg);
	fclose(f);
	for (int k = 0; k < 2; k++)
		same_lens(&a->cams[k].cam, &b->cams[k].cam);
	/* one fisheye, one not: OpenCV's file has one fisheye_model */
	a->cams[1].cam.dist.model = CC_DIST_BROWN;
	a->cams[1].cam.dist.k[2] = a->cams[1].cam.dist.k[3] = 0;
	f = write_rig(a, CC_FMT_OPENCV, 0, CC_ERR_UNSUPPORTED, &err);
	ck_assert_ptr_nonnull(strstr(err.msg, "fisheye"));
	fclose(f);
	free(a), free(b);
}
END_TEST

START_TEST(kalibr_round_trip)
{
	cc_rig *a = malloc(sizeof *a), *b = malloc(sizeof *b);

	ck_assert(a != NULL && b != NULL);
	make_rig(400 + (uint64_t)_i, 2 + _i, 0, a);
	read_back(a, CC_FMT_KALIBR, b);
	ck_assert_int_eq(b->ncams, a->ncams);
	for (int k = 0; k < a->ncams; k++) {
		char name[16];
		snprintf(name, sizeof name, "cam%d", k);
		ck_assert_str_eq(b->cams[k].name, name);
		same_lens(&a->cams[k].cam, &b->cams[k].cam);
		if (k <= 1) { /* from the reference's frame: exactly */
			same(&a->cams[k].cam.R[0][0], &b->cams[k].cam.R[0][0], 9,
			     "R");
			same(a->cams[k].cam.t, b->cams[k].cam.t, 3, "t");
			continue;
		}
		/* composed and chained back: rounding only (|t| ~ 0.1-0.4) */
		ck_assert_msg(tu_reldiff(&b->cams[k].cam.R[0][0],
		                         &a->cams[k].cam.R[0][0], 9, 1) < 1e-14,
		              "R of cam%d", k);
		ck_assert_msg(tu_reldiff(b->cams[k].cam.t, a->cams[k].cam.t, 3,
		                         1) < 1e-14, "t of cam%d", k);
		ck_assert(fabs(b->cams[k].baseline - a->cams[k].baseline) < 1e-14);
	}
	free(a), free(b);
}
END_TEST

/* Rig a written in layout fmt: the file's bytes. */
static char *text_of(const cc_rig *a, cc_format fmt)
{
	cc_error err;
	FILE *f = write_rig(a, fmt, 0, CC_OK, &err);
	char *s = slurp(f);

	fclose(f);
	return s;
}

/* The rig of text (in layout fmt). */
static void rig_of(const char *text, cc_format fmt, cc_rig *r)
{
	cc_error err;
	cc_format got;
	FILE *f = tmpfile();

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(fwrite(text, 1, strlen(text), f), strlen(text));
	rewind(f);
	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_rig_read(f, "rig.yaml", r, &got, &err) == CC_OK,
	              "%s: %s", cc_format_name(fmt), err.msg);
	ck_assert_int_eq(got, fmt);
	fclose(f);
}

/*
 * Another layout's file converted to camcal and back gives its bytes
 * (a camchain of more than two cameras: those it gives itself, the
 * chain's rounding beyond cam1 aside); the camcal file of it written
 * again, its own.  OpenCV's: with its avg_reprojection_error, and P1,
 * P2, Q of single precision (as cv2 computes them), which the camcal
 * rig keeps as they are.
 */
START_TEST(convert_and_back)
{
	cc_rig *a = malloc(sizeof *a), *b = malloc(sizeof *b);
	cc_format fmt = _i < 2 ? CC_FMT_OPENCV : CC_FMT_KALIBR;
	char *orig, *self, *cam, *cam2, *back;

	ck_assert(a != NULL && b != NULL);
	make_rig(1200 + (uint64_t)_i, _i < 3 ? 2 : 3, _i == 0, a);
	for (int i = 0; a->rectified && i < 12 + 12 + 16; i++) {
		double *v = i < 12 ? &a->rect.P1[0][0] + i
		          : i < 24 ? &a->rect.P2[0][0] + i - 12
		          : &a->rect.Q[0][0] + i - 24;
		*v = (float)*v;
	}
	orig = text_of(a, fmt);
	rig_of(orig, fmt, b);
	self = text_of(b, fmt);
	if (a->ncams == 2)
		ck_assert_str_eq(self, orig);
	if (fmt == CC_FMT_OPENCV)
		ck_assert_ptr_nonnull(strstr(orig, "avg_reprojection_error"));
	cam = text_of(b, CC_FMT_CAMCAL);
	rig_of(cam, CC_FMT_CAMCAL, b);
	if (fmt == CC_FMT_OPENCV) {
		char want[64];
		snprintf(want, sizeof want, "\nfit:\n  rms_px: %.17g\n",
		         a->final.rms);
		ck_assert_msg(strstr(cam, want) != NULL, "no '%s' in\n%s", want,
		              cam);
		same(&a->final.rms, &b->final.rms, 1, "the rig's RMS");
	}
	cam2 = text_of(b, CC_FMT_CAMCAL);
	ck_assert_str_eq(cam2, cam);
	back = text_of(b, fmt);
	ck_assert_str_eq(back, self);
	free(orig), free(self), free(cam), free(cam2), free(back);
	free(a), free(b);
}
END_TEST

/* The ROS file of each camera of a horizontal pair, rectified or not. */
START_TEST(ros_per_camera)
{
	cc_rig *a = malloc(sizeof *a);
	cc_calib c;
	cc_error err;
	double v[12], K[3][3];
	FILE *f;
	ydoc d;

	ck_assert(a != NULL);
	make_rig(500, 2, 0, a);
	/* a pair side by side: R = I, the right camera B to the right */
	memset(a->cams[1].cam.R, 0, sizeof a->cams[1].cam.R);
	for (int i = 0; i < 3; i++)
		a->cams[1].cam.R[i][i] = 1;
	a->cams[1].cam.t[1] = a->cams[1].cam.t[2] = 0;
	a->cams[1].baseline = -a->cams[1].cam.t[0];
	make_rect(a);
	f = write_rig(a, CC_FMT_ROS, 1, CC_OK, &err);
	ydoc_load(&d, f);
	ymat(&d, "projection_matrix", 3, 4, v);
	same(v, &a->rect.P2[0][0], 12, "P2");
	ck_assert(fabs(v[3] + a->rect.P2[0][0] * a->cams[1].baseline) <=
	          1e-12 * fabs(v[3]));
	ck_assert(v[3] < 0);
	ymat(&d, "rectification_matrix", 3, 3, v);
	same(v, &a->rect.R2[0][0], 9, "R2");
	ck_assert_str_eq((char *)ynode(&d, NULL, "camera_name")->data.scalar.value,
	                 "right");
	yaml_document_delete(&d.doc);
	/* the camera reader reads it as the right camera */
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_camera_read(f, "ros", &c, NULL, &err), CC_OK);
	same_lens(&a->cams[1].cam, &c.cam);
	fclose(f);
	f = write_rig(a, CC_FMT_ROS, 0, CC_OK, &err);
	ydoc_load(&d, f);
	ymat(&d, "projection_matrix", 3, 4, v);
	same(v, &a->rect.P1[0][0], 12, "P1");
	yaml_document_delete(&d.doc);
	fclose(f);
	/* not rectified: I and [K | 0] */
	a->rectified = 0;
	f = write_rig(a, CC_FMT_ROS, 1, CC_OK, &err);
	ydoc_load(&d, f);
	ymat(&d, "projection_matrix", 3, 4, v);
	cc_camera_K(&a->cams[1].cam.in, K);
	for (int i = 0; i < 3; i++) {
		same(v + 4 * i, K[i], 3, "[K|0]");
		ck_assert(v[4 * i + 3] == 0);
	}
	ymat(&d, "rectification_matrix", 3, 3, v);
	for (int i = 0; i < 9; i++)
		ck_assert(v[i] == (i % 4 == 0));
	yaml_document_delete(&d.doc);
	fclose(f);
	/* no such camera */
	fclose(write_rig(a, CC_FMT_ROS, 2, CC_ERR_INVAL, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "cameras 0 to 1"));
	free(a);
}
END_TEST

START_TEST(camera_calib)
{
	cc_rig *a = malloc(sizeof *a);
	cc_calib c;
	double P[3] = { 0.1, -0.2, 4 }, p[2], S[3];

	ck_assert(a != NULL);
	make_rig(600, 3, 0, a);
	ck_assert_int_eq(cc_rig_find(a, "third"), 2);
	ck_assert_int_eq(cc_rig_find(a, "left"), 0);
	ck_assert_int_eq(cc_rig_find(a, "fifth"), -1);
	ck_assert_int_eq(cc_rig_find(a, NULL), -1);
	cc_rig_camera_calib(a, 2, &c);
	ck_assert_str_eq(c.camera_name, "third");
	ck_assert_int_eq(c.has_pose, 1);
	same(&c.cam.R[0][0], &a->cams[2].cam.R[0][0], 9, "R");
	same(c.cam.t, a->cams[2].cam.t, 3, "t");
	same(c.sigma, a->cams[2].sigma, CC_P_COUNT, "sigma");
	ck_assert_uint_eq(c.final.n, a->cams[2].fit.n);
	ck_assert_int_eq(c.cov.n, a->cams[2].cov.n);
	/* what the one-camera commands do with it: project with sigma */
	ck_assert_int_eq(cc_project_cov(&c, P, 0, p, S, NULL), CC_OK);
	ck_assert(S[0] > 0 && S[2] > 0);
	free(a);
}
END_TEST

/* ------------------------------------------------------------------ */
/* The writers' refusals                                               */

START_TEST(write_refusals)
{
	cc_rig *a = malloc(sizeof *a);
	cc_error err;

	ck_assert(a != NULL);
	make_rig(700, 3, 0, a);
	fclose(write_rig(a, CC_FMT_OPENCV, 0, CC_ERR_UNSUPPORTED, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "two cameras"));
	a->ncams = 2;
	a->cams[1].cam.in.theta_deg = 89.9;
	fclose(write_rig(a, CC_FMT_OPENCV, 0, CC_ERR_UNSUPPORTED, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "camera 1 ('right')"));
	ck_assert_ptr_nonnull(strstr(err.msg, "skew"));
	fclose(write_rig(a, CC_FMT_KALIBR, 0, CC_ERR_UNSUPPORTED, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "'right'"));
	a->cams[1].cam.in.theta_deg = 90;
	a->cams[1].cam.dist.k[4] = 0.01; /* k3 */
	fclose(write_rig(a, CC_FMT_KALIBR, 0, CC_ERR_UNSUPPORTED, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "k3"));
	a->cams[1].cam.dist.k[4] = 0;
	a->cams[0].cam.width = 0;
	fclose(write_rig(a, CC_FMT_KALIBR, 0, CC_ERR_INVAL, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "'left'"));
	fclose(write_rig(a, CC_FMT_ROS, 0, CC_ERR_INVAL, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "image size"));
	strcpy(a->cams[1].name, "left");
	fclose(write_rig(a, CC_FMT_CAMCAL, 0, CC_ERR_INVAL, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "both 'left'"));
	a->ncams = 1;
	fclose(write_rig(a, CC_FMT_CAMCAL, 0, CC_ERR_INVAL, &err));
	ck_assert_ptr_nonnull(strstr(err.msg, "2 to 16"));
	free(a);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Hostile files                                                       */

#define RH "camcal: 1\nmodel: rig\nreference: left\ncameras:\n"   /* 1-4 */
#define RI "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"
#define RCAM(name, R, t, b) RCAMI(name, R, t, b, "0")
#define RCAMI(name, R, t, b, inst) "- name: " name "\n" \
	"  K: [[800, 0, 320], [0, 810, 240], [0, 0, 1]]\n" \
	"  intrinsics: {alpha: 800, beta: 810, theta_deg: 90, x0: 320, " \
	"y0: 240}\n  R: " R "\n  t: " t "\n" \
	"  distortion: {model: brown, coefficients: [-0.1, 0.01, 0, 0, 0]}\n" \
	"  baseline: " b "\n  instants: " inst "\n  planar: true\n" /* 9 lines */
#define RL RCAM("left", RI, "[0, 0, 0]", "0")                 /* 5-13 */
#define RR RCAM("right", RI, "[-0.1, 0, 0]", "0.1")           /* 14-22 */
#define LONGNAME "a_camera_name_that_is_far_too_long_for_a_rig_" \
	"because_it_has_seventy_bytes"

#define CVM(k) k ": !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n" \
	"   data: [ 800., 0., 320., 0., 810., 240., 0., 0., 1. ]\n"
#define CVD(k) k ": !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n" \
	"   data: [ 0., 0., 0., 0., 0. ]\n"
#define CVR(k, d) k ": !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n" \
	"   data: [ " d " ]\n"
#define CVT(r, c, d) "T: !!opencv-matrix\n   rows: " r "\n   cols: " c \
	"\n   dt: d\n   data: [ " d " ]\n"
#define CVI "1., 0., 0., 0., 1., 0., 0., 0., 1."
/* lines 1-2, M1 3-7, D1 8-12, M2 13-17, D2 18-22, R 23-27, T 28-32 */
#define CVBASE "%YAML:1.0\n---\n" CVM("M1") CVD("D1") CVM("M2") CVD("D2") \
	CVR("R", CVI)
#define CVOK CVBASE CVT("3", "1", "-0.1, 0., 0.")

#define KCAM(n) "cam" n ":\n  camera_model: pinhole\n" \
	"  intrinsics: [800, 810, 320, 240]\n  distortion_model: radtan\n" \
	"  distortion_coeffs: [-0.1, 0.01, 0, 0]\n  resolution: [640, 480]\n"
#define KT(rows) "  T_cn_cnm1:\n" rows
#define KTI "  - [1, 0, 0, -0.1]\n  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n"

typedef struct {
	const char *name;
	const char *text;
	cc_status status;
	long line;          /* 0: not checked */
	const char *needle; /* in the message */
} bad_case;

static const bad_case bad[] = {
	{ "valid", RH RL RR, CC_OK, 0, NULL },
	{ "valid opencv", CVOK, CC_OK, 0, NULL },
	{ "valid kalibr", KCAM("0") KCAM("1") KT(KTI "  - [0, 0, 0, 1]\n"),
	  CC_OK, 0, NULL },
	{ "duplicate key", "camcal: 1\nmodel: rig\nreference: left\n"
	  "reference: left\ncameras:\n" RL RR, CC_ERR_FORMAT, 4,
	  "duplicate key 'reference'" },
	{ "duplicate camera key", RH RL RCAM("right", RI, "[-0.1, 0, 0]",
	  "0.1\n  baseline: 0.1"), CC_ERR_FORMAT, 21,
	  "duplicate key 'baseline'" },
	{ "R 3x2", RH RL RCAM("right", "[[1, 0], [0, 1], [0, 0]]",
	  "[-0.1, 0, 0]", "0.1"), CC_ERR_FORMAT, 17, "'R' must be 3 rows of 3" },
	{ "t nan", RH RL RCAM("right", RI, "[.nan, 0, 0]", "0.1"),
	  CC_ERR_FORMAT, 18, "'t' has an item that is not a finite number" },
	{ "baseline inf", RH RL RCAM("right", RI, "[-0.1, 0, 0]", ".inf"),
	  CC_ERR_FORMAT, 20, "'cameras.baseline' is not a finite number" },
	{ "R not a rotation", RH RL RCAM("right", "[[1, 0, 0], [0, 1, 0], "
	  "[0, 0, 1.001]]", "[-0.1, 0, 0]", "0.1"), CC_ERR_FORMAT, 17,
	  "camera 1 ('right'): 'R' is not a proper rotation" },
	{ "name too long", RH RL RCAM(LONGNAME, RI, "[-0.1, 0, 0]", "0.1"),
	  CC_ERR_FORMAT, 14, "too long" },
	{ "name empty", RH RL RCAM("\"\"", RI, "[-0.1, 0, 0]", "0.1"),
	  CC_ERR_FORMAT, 14, "empty" },
	{ "name repeated", RH RL RCAM("left", RI, "[-0.1, 0, 0]", "0.1"),
	  CC_ERR_FORMAT, 14, "camera 1: camera name 'left' repeated" },
	{ "one camera", RH RL, CC_ERR_FORMAT, 4, "2 to 16 cameras" },
	{ "reference elsewhere", "camcal: 1\nmodel: rig\nreference: right\n"
	  "cameras:\n" RL RR, CC_ERR_FORMAT, 3, "'reference' is 'right'" },
	{ "reference moved", RH RCAM("left", RI, "[0.1, 0, 0]", "0.1") RR,
	  CC_ERR_FORMAT, 9, "its 'R' must be I and its 't' 0" },
	{ "baseline edited", RH RL RCAM("right", RI, "[-0.1, 0, 0]", "0.2"),
	  CC_ERR_FORMAT, 20, "'baseline' is 0.2" },
	{ "no baseline", RH RL "- name: right\n  K: [[800, 0, 320], [0, 810, "
	  "240], [0, 0, 1]]\n  intrinsics: {alpha: 800, beta: 810, theta_deg: "
	  "90, x0: 320, y0: 240}\n  R: " RI "\n  t: [0, 0, 0]\n  distortion: "
	  "{model: none, coefficients: []}\n", CC_ERR_FORMAT, 14,
	  "'cameras.baseline'" },
	{ "no pose", RH RL "- name: right\n  K: [[800, 0, 320], [0, 810, "
	  "240], [0, 0, 1]]\n  intrinsics: {alpha: 800, beta: 810, theta_deg: "
	  "90, x0: 320, y0: 240}\n  distortion: {model: none, coefficients: "
	  "[]}\n", CC_ERR_FORMAT, 14, "'R' and 't'" },
	{ "cameras a mapping", RH "  a: 1\n", CC_ERR_FORMAT, 4,
	  "'cameras' must be a list" },
	{ "camera a list", RH "- [1, 2]\n- [3, 4]\n", CC_ERR_FORMAT, 5,
	  "each of 'cameras' must be a mapping" },
	{ "version 2", "camcal: 2\nmodel: rig\nreference: left\ncameras:\n"
	  RL RR, CC_ERR_UNSUPPORTED, 1, "version 2" },
	{ "rect alpha", RH RL RR "rectification:\n  alpha: 2\n  vertical: "
	  "false\n  R1: " RI "\n  R2: " RI "\n  P1: [[1, 0, 0, 0], [0, 1, 0, "
	  "0], [0, 0, 1, 0]]\n  P2: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, "
	  "0]]\n  Q: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
	  "  E: " RI "\n  F: " RI "\n", CC_ERR_FORMAT, 24,
	  "'rectification.alpha'" },
	{ "rect R1", RH RL RR "rectification:\n  alpha: 0\n  vertical: "
	  "false\n  R1: [[2, 0, 0], [0, 1, 0], [0, 0, 1]]\n", CC_ERR_FORMAT, 26,
	  "'rectification.R1' is not a proper rotation" },
	{ "fit termination", RH RL RR "fit: {points: 10, rms_px: 0.1, max_px: "
	  "0.2, sigma_px: 0.1, iterations: 3, termination: bored, instants: 2, "
	  "free_parameters: 30}\n", CC_ERR_FORMAT, 23, "'fit.termination'" },
	{ "fit of no point", RH RL RR "fit: {points: 0, rms_px: 0.1, max_px: "
	  "0.2, sigma_px: 0.1, iterations: 3, termination: small_step, "
	  "instants: 2, free_parameters: 30}\n", CC_ERR_FORMAT, 23,
	  "'fit.points'" },
	{ "fit rms only", RH RL RR "fit: {rms_px: 0.25}\n", CC_OK, 0, NULL },
	{ "instants, fit rms only", RH RL RCAMI("right", RI, "[-0.1, 0, 0]",
	  "0.1", "3") "fit: {rms_px: 0.25}\n", CC_ERR_FORMAT, 21,
	  "camera 1 ('right'): 'instants' is 3, more than the rig's "
	  "'fit.instants' (0)" },
	{ "instants, no fit", RH RL RCAMI("right", RI, "[-0.1, 0, 0]", "0.1",
	  "1"), CC_ERR_FORMAT, 21, "'instants' is 1, more than" },
	{ "camera fit negative", RH RL RCAM("right", RI, "[-0.1, 0, 0]", "0.1")
	  "  fit: {points: 10, rms_px: -1, max_px: 0.2}\n", CC_ERR_FORMAT, 23,
	  "'fit.rms_px' must not be negative" },
	{ "pose sigma negative", RH RL RCAM("right", RI, "[-0.1, 0, 0]", "0.1")
	  "  uncertainty: {rx: -0.1}\n", CC_ERR_FORMAT, 23,
	  "'uncertainty.rx' must not be negative" },
	{ "K disagrees", RH RL "- name: right\n  K: [[801, 0, 320], [0, 810, "
	  "240], [0, 0, 1]]\n  intrinsics: {alpha: 800, beta: 810, theta_deg: "
	  "90, x0: 320, y0: 240}\n", CC_ERR_FORMAT, 15, "K[0][0] = 801" },
	{ "one camcal camera", "camcal: 1\nmodel: perspective\nK: " RI "\n",
	  CC_ERR_FORMAT, 2, "a camcal file of one camera" },
	{ "one opencv camera", "%YAML:1.0\n---\n" CVM("camera_matrix")
	  CVD("distortion_coefficients"), CC_ERR_FORMAT, 0,
	  "an OpenCV file of one camera" },
	{ "ros", "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: "
	  "3\n  cols: 3\n  data: [800, 0, 320, 0, 810, 240, 0, 0, 1]\n",
	  CC_ERR_FORMAT, 0, "ROS files are per camera" },
	{ "one kalibr camera", KCAM("0"), CC_ERR_FORMAT, 1,
	  "a Kalibr camchain of one camera" },
	{ "not a rig", "foo: 1\nbar: 2\n", CC_ERR_FORMAT, 1, "not a rig file" },
	{ "root list", "- 1\n- 2\n", CC_ERR_FORMAT, 1, "mapping" },
	{ "empty", "", CC_ERR_FORMAT, 0, "empty" },
	{ "alias", RH RL "- &c {name: right}\n- *c\n", CC_ERR_FORMAT, 0,
	  "aliases" },
	{ "cv untagged M1", "%YAML:1.0\n---\nM1:\n   rows: 3\n   cols: 3\n"
	  "   dt: d\n   data: [ 800., 0., 320., 0., 810., 240., 0., 0., 1. ]\n",
	  CC_ERR_FORMAT, 3, "'M1' must be tagged !!opencv-matrix" },
	{ "cv T 2x1", CVBASE CVT("2", "1", "-0.1, 0."), CC_ERR_FORMAT, 28,
	  "'T' is 2x1, not 3x1" },
	{ "cv T nan", CVBASE CVT("3", "1", "-0.1, .nan, 0."), CC_ERR_FORMAT,
	  32, "'T.data' has an item that is not a finite number" },
	{ "cv R reflection", "%YAML:1.0\n---\n" CVM("M1") CVD("D1") CVM("M2")
	  CVD("D2") CVR("R", "1., 0., 0., 0., 1., 0., 0., 0., -1.")
	  CVT("3", "1", "-0.1, 0., 0."), CC_ERR_FORMAT, 23,
	  "'R' is not a proper rotation" },
	{ "cv no D2", "%YAML:1.0\n---\n" CVM("M1") CVD("D1") CVM("M2")
	  CVR("R", CVI) CVT("3", "1", "-0.1, 0., 0."), CC_ERR_FORMAT, 0,
	  "missing key 'D2'" },
	{ "cv R1 without Q", CVOK CVR("R1", CVI) CVR("R2", CVI)
	  "P1: !!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [ "
	  "1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0. ]\n" "P2: "
	  "!!opencv-matrix\n   rows: 3\n   cols: 4\n   dt: d\n   data: [ "
	  "1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0. ]\n",
	  CC_ERR_FORMAT, 0, "missing key 'Q'" },
	{ "cv duplicate", CVOK CVD("D1"), CC_ERR_FORMAT, 33,
	  "duplicate key 'D1'" },
	{ "kalibr gap", KCAM("0") KCAM("2") KT(KTI "  - [0, 0, 0, 1]\n"),
	  CC_ERR_FORMAT, 1, "has cam2 but not cam1" },
	{ "kalibr 17", KCAM("0") KCAM("16"), CC_ERR_FORMAT, 7,
	  "at most 16 cameras" },
	{ "kalibr twice", KCAM("0") KCAM("1") KT(KTI "  - [0, 0, 0, 1]\n")
	  KCAM("01"), CC_ERR_FORMAT, 18, "camera 1 given twice" },
	{ "kalibr no T", KCAM("0") KCAM("1"), CC_ERR_FORMAT, 8,
	  "'cam1.T_cn_cnm1'" },
	{ "kalibr T row", KCAM("0") KCAM("1") KT(KTI "  - [0, 0, 1, 1]\n"),
	  CC_ERR_FORMAT, 13, "[0, 0, 0, 1]" },
	{ "kalibr T 3 rows", KCAM("0") KCAM("1") KT(KTI), CC_ERR_FORMAT, 13,
	  "'cam1.T_cn_cnm1' must be 4 rows of 4" },
	{ "kalibr T shear", KCAM("0") KCAM("1") KT("  - [1, 0.1, 0, -0.1]\n"
	  "  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n"),
	  CC_ERR_FORMAT, 13, "'cam1.T_cn_cnm1' is not a proper rotation" },
	{ "kalibr cam1 intrinsics", KCAM("0") "cam1:\n  camera_model: "
	  "pinhole\n  intrinsics: [800, 810]\n", CC_ERR_FORMAT, 9,
	  "'cam1.intrinsics' must be a list of 4" },
};

START_TEST(hostile)
{
	const bad_case *b = &bad[_i];
	cc_rig *r = malloc(sizeof *r);
	cc_error err;
	cc_status s;

	ck_assert(r != NULL);
	r->ncams = -7; /* untouched on error */
	s = read_text(b->text, r, &err);
	ck_assert_msg(s == b->status, "%s: %s, not %s (%s)", b->name,
	              cc_strerror(s), cc_strerror(b->status), err.msg);
	if (s == CC_OK) {
		ck_assert_int_ge(r->ncams, 2);
		free(r);
		return;
	}
	ck_assert_int_eq(r->ncams, -7);
	ck_assert_str_eq(err.where, "rig.yaml");
	if (b->line > 0)
		ck_assert_msg(err.line == b->line, "%s: line %ld, not %ld (%s)",
		              b->name, err.line, b->line, err.msg);
	ck_assert_msg(strstr(err.msg, b->needle) != NULL, "%s: '%s' not in '%s'",
	              b->name, b->needle, err.msg);
	free(r);
}
END_TEST

/* Files built to size: more than 16 cameras; more than 1 MiB. */
START_TEST(hostile_sizes)
{
	size_t cap = 3u << 20, n = 0;
	char *t = malloc(cap);
	cc_rig *r = malloc(sizeof *r);
	cc_error err;

	ck_assert(t != NULL && r != NULL);
	n += (size_t)snprintf(t + n, cap - n, "%s", RH RL);
	for (int k = 1; k < 17; k++)
		n += (size_t)snprintf(t + n, cap - n, RCAM("c%d", RI, "[-0.1, 0, 0]",
		                      "0.1"), k);
	ck_assert_int_eq(read_text(t, r, &err), CC_ERR_FORMAT);
	ck_assert_int_eq(err.line, 4);
	ck_assert_ptr_nonnull(strstr(err.msg, "'cameras' lists 17"));
	/* a rig of 16 is read */
	t[n - strlen(RCAM("c16", RI, "[-0.1, 0, 0]", "0.1"))] = '\0';
	ck_assert_msg(read_text(t, r, &err) == CC_OK, "%s", err.msg);
	ck_assert_int_eq(r->ncams, 16);
	/* more than a MiB of comments */
	n = (size_t)snprintf(t, cap, "%s", RH RL RR);
	while (n < (1u << 20) + 10)
		n += (size_t)snprintf(t + n, cap - n, "# padding padding padding\n");
	ck_assert_int_eq(read_text(t, r, &err), CC_ERR_LIMIT);
	ck_assert_ptr_nonnull(strstr(err.msg, "larger than"));
	ck_assert_str_eq(err.where, "rig.yaml");
	free(t);
	free(r);
}
END_TEST

/* A 1-sigma of the transform that is not the covariance's diagonal. */
START_TEST(pose_sigma_disagrees)
{
	cc_rig *a = malloc(sizeof *a), *b = malloc(sizeof *b);
	cc_error err;
	FILE *f;

	ck_assert(a != NULL && b != NULL);
	make_rig(800, 2, 0, a);
	a->cams[1].sigma_pose[4] *= 1.01;
	f = write_rig(a, CC_FMT_CAMCAL, 0, CC_OK, &err);
	b->ncams = -7;
	ck_assert_int_eq(cc_rig_read(f, "rig.yaml", b, NULL, &err),
	                 CC_ERR_FORMAT);
	ck_assert_int_eq(b->ncams, -7);
	ck_assert_ptr_nonnull(strstr(err.msg, "'uncertainty.ty'"));
	ck_assert_int_gt(err.line, 0);
	fclose(f);
	free(a), free(b);
}
END_TEST

/* The line of the text at which key ("\n  P2:": a line's start) is,
   the first after from (NULL: the text's start). */
static long line_of(const char *text, const char *from, const char *key)
{
	const char *at = strstr(from ? strstr(text, from) : text, key);
	long n = 1;

	ck_assert_msg(at != NULL, "no '%s'", key);
	for (const char *c = text; c < at; c++)
		n += *c == '\n';
	return n + (key[0] == '\n');
}

/* Rig a written in the camcal layout and read: refused at the line of
   key (the first after from) in the file, the message naming what. */
static void refused(const cc_rig *a, const char *from, const char *key,
                    const char *what)
{
	cc_rig *b = malloc(sizeof *b);
	cc_error err;
	FILE *f = write_rig(a, CC_FMT_CAMCAL, 0, CC_OK, &err);
	char *text = slurp(f);

	ck_assert(b != NULL);
	b->ncams = -7;
	ck_assert_msg(cc_rig_read(f, "rig.yaml", b, NULL, &err) ==
	              CC_ERR_FORMAT, "%s: read (%s)", what, err.msg);
	ck_assert_int_eq(b->ncams, -7);
	ck_assert_str_eq(err.where, "rig.yaml");
	ck_assert_msg(strstr(err.msg, what) != NULL, "'%s' not in '%s'", what,
	              err.msg);
	ck_assert_msg(err.line == line_of(text, from, key), "%s: line %ld, "
	              "not %ld", what, err.line, line_of(text, from, key));
	free(text);
	fclose(f);
	free(b);
}

/* Turn R by the small rotation w: exp([w]x) R. */
static void turn(double R[3][3], double w0, double w1, double w2)
{
	double W[3][3], T[3][3];

	cc_rodrigues((double[3]){ w0, w1, w2 }, W);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			T[i][j] = W[i][0] * R[0][j] + W[i][1] * R[1][j] +
			          W[i][2] * R[2][j];
	memcpy(R, T, sizeof T);
}

/* A camcal rig's rectification is its cameras': an edit is refused. */
START_TEST(rect_edited)
{
	cc_rig *a = malloc(sizeof *a), *b = malloc(sizeof *b);
	cc_error err;
	FILE *f;

	ck_assert(a != NULL && b != NULL);
	make_rig(1000 + (uint64_t)_i, 2 + _i % 2, 1, a);
	switch (_i) {
	case 0: a->rect.P2[0][3] *= 1 + 1e-6; break; /* the baseline */
	case 1: a->rect.P1[0][0] += 1e-3; break;     /* f */
	case 2: a->rect.P2[1][2] -= 0.01; break;     /* cy */
	case 3: a->rect.Q[3][2] *= 1 + 1e-7; break;  /* 1 / B */
	case 4: a->rect.Q[2][3] += 0.5; break;       /* f */
	case 5: turn(a->rect.R1, 1e-6, 0, 0); break;
	case 6: turn(a->rect.R2, 0, 0, -1e-5); break;
	case 7: a->rect.E[1][2] *= 1.001; break;
	case 8: a->rect.F[0][1] *= 1.001; break;
	case 9: /* F scaled: F22 is 1 */
		for (int i = 0; i < 9; i++)
			(&a->rect.F[0][0])[i] *= 2;
		break;
	case 10: a->rect.vertical = 1; break;
	case 11: a->rect.width = 1280, a->rect.height = 960; break;
	case 12: a->rect.alpha = 1; break;
	}
	if (_i <= 12) {
		static const char *const key[] = { "P2", "P1", "P2", "Q", "Q",
		                                   "R1", "R2", "E", "F", "F",
		                                   "vertical", "P1", "P1" };
		char k[32], what[64];
		snprintf(k, sizeof k, "\n  %s:", key[_i]);
		snprintf(what, sizeof what, "'rectification.%s' is not %s",
		         key[_i], _i == 10 ? "" : "the rectification");
		if (_i == 10)
			snprintf(what, sizeof what, "'rectification.vertical'");
		refused(a, NULL, k, what);
	} else {
		/* another platform's last digits: read, kept as written */
		a->rect.P2[0][3] *= 1 + 1e-12;
		a->rect.Q[3][2] *= 1 - 1e-12;
		a->rect.F[0][0] *= 1 + 1e-12;
		a->rect.R1[0][1] += 1e-15;
		f = write_rig(a, CC_FMT_CAMCAL, 0, CC_OK, &err);
		ck_assert_msg(cc_rig_read(f, "rig.yaml", b, NULL, &err) == CC_OK,
		              "%s", err.msg);
		same_rect(&a->rect, &b->rect);
		fclose(f);
	}
	free(a), free(b);
}
END_TEST

/* The rig's figures derived from its cameras' and the covariance. */
START_TEST(fit_edited)
{
	cc_rig *a = malloc(sizeof *a);

	ck_assert(a != NULL);
	make_rig(1100 + (uint64_t)_i, 3, 0, a);
	switch (_i) {
	case 0:
		a->cams[1].sigma_baseline *= 1.01;
		refused(a, NULL, "\n    baseline:", "camera 1 ('right'): "
		        "'uncertainty.baseline' is");
		break;
	case 1:
		a->cams[2].sigma_baseline *= 0.9;
		refused(a, "name: third", "\n    baseline:", "camera 2 ('third'): "
		        "'uncertainty.baseline'");
		break;
	case 2:
		a->cams[1].nviews = a->ninstants + 1;
		refused(a, NULL, "\n  instants: 13", "camera 1 ('right'): 'instants' "
		        "is 13, more than the rig's 'fit.instants' (12)");
		break;
	case 3:
		a->final.n += 1;
		refused(a, NULL, "\n  points: 631", "'fit.points' is 631, but the "
		        "cameras' fits have 630");
		break;
	case 4:
		a->cams[0].fit.n -= 1;
		refused(a, NULL, "\n  points: 630", "'fit.points' is 630, but the "
		        "cameras' fits have 629");
		break;
	case 5:
		a->ninstants = 0;
		refused(a, NULL, "\n  instants: 0", "'fit.instants' is 0");
		break;
	}
	free(a);
}
END_TEST

/* The camera reader, given a rig file, says so. */
START_TEST(camera_reader_refuses_rig)
{
	cc_rig *a = malloc(sizeof *a);
	cc_calib c;
	cc_error err;
	FILE *f;

	ck_assert(a != NULL);
	make_rig(900, 2, 0, a);
	f = write_rig(a, CC_FMT_CAMCAL, 0, CC_OK, &err);
	ck_assert_int_eq(cc_camera_read(f, "rig.yaml", &c, NULL, &err),
	                 CC_ERR_FORMAT);
	ck_assert_int_eq(err.line, 2);
	ck_assert_ptr_nonnull(strstr(err.msg, "a rig file (model: rig)"));
	fclose(f);
	free(a);
}
END_TEST

START_TEST(load_paths)
{
	cc_rig *r = malloc(sizeof *r);
	cc_error err;

	ck_assert(r != NULL);
	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_rig_load("no/such/rig.yaml", r, NULL, &err),
	                 CC_ERR_IO);
	ck_assert_str_eq(err.where, "no/such/rig.yaml");
	ck_assert_int_eq(cc_rig_read(NULL, "x", r, NULL, &err), CC_ERR_INVAL);
	ck_assert_int_eq(cc_rig_write(stdout, NULL, CC_FMT_CAMCAL, 0, &err),
	                 CC_ERR_INVAL);
	free(r);
}
END_TEST

/* ------------------------------------------------------------------ */

static Suite *rigyaml_suite(void)
{
	Suite *s = suite_create("rigyaml");
	TCase *rt = tcase_create("round_trip"), *no = tcase_create("refuse");
	TCase *bd = tcase_create("hostile");

	tcase_add_loop_test(rt, camcal_round_trip, 0, 6);
	tcase_add_loop_test(rt, opencv_round_trip, 0, 3);
	tcase_add_test(rt, opencv_fisheye);
	tcase_add_loop_test(rt, kalibr_round_trip, 0, 3);
	tcase_add_loop_test(rt, convert_and_back, 0, 4);
	tcase_add_test(rt, ros_per_camera);
	tcase_add_test(rt, camera_calib);
	tcase_add_test(no, write_refusals);
	tcase_add_loop_test(bd, hostile, 0, (int)(sizeof bad / sizeof bad[0]));
	tcase_add_test(bd, hostile_sizes);
	tcase_add_test(bd, pose_sigma_disagrees);
	tcase_add_loop_test(bd, rect_edited, 0, 14);
	tcase_add_loop_test(bd, fit_edited, 0, 6);
	tcase_add_test(bd, camera_reader_refuses_rig);
	tcase_add_test(bd, load_paths);
	suite_add_tcase(s, rt);
	suite_add_tcase(s, no);
	suite_add_tcase(s, bd);
	return s;
}

SUITE_MAIN(rigyaml_suite)
