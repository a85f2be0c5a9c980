/*
 * test_yaml.c - the camera files (src/camfile.c, yaml_camcal.c,
 * yaml_opencv.c, yaml_ros.c, kalibr_yaml.c): what the writers write, read back with
 * libyaml to the last bit; the round trips between the formats; the
 * refusals; and malformed files, each of which must give a clean error
 * naming the line, never a crash.
 *
 * Exactness is tested as equality of doubles, not with a tolerance: the
 * writers print %.17g, which strtod reads back to the same double.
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
/* Helpers                                                             */

typedef enum { CAL_BROWN, CAL_FP_SKEW, CAL_LINEAR, CAL_MIRROR } cal_kind;

/* A calibration result from synthetic data, as `calibrate` makes it. */
static void make_calib(cal_kind kind, uint64_t seed, cc_calib *c)
{
	enum { N = 150 };
	static cc_corr pts[N];
	cc_calib_opts o = cc_calib_default_opts();
	cc_camera cam;
	tu_rng r;
	cc_error err;

	memset(&err, 0, sizeof err);
	tu_seed(&r, seed);
	tu_camera(&r, kind == CAL_FP_SKEW ? TU_SKEW
	              : kind == CAL_MIRROR ? TU_MIRROR : 0, 100, &cam);
	ck_assert_int_eq(tu_points(&r, &cam, 100, N, 0.2, pts), 0);
	if (kind == CAL_BROWN || kind == CAL_MIRROR) {
		o.dist = CC_DIST_BROWN;
		o.nrad = 2;
		o.tangential = 1;
		o.fix |= CC_FIX_SKEW;
	}
	if (kind == CAL_LINEAR)
		o.nonlinear = 0;
	ck_assert_int_eq(cc_calibrate(pts, N, &o, c, &err), CC_OK);
	c->cam.width = 640;
	c->cam.height = 480;
}

/* Write c in fmt to a new temporary file, rewound. */
static FILE *write_tmp(const cc_calib *c, cc_format fmt, const char *name,
                       cc_status want, cc_error *err)
{
	FILE *f = tmpfile();

	ck_assert_ptr_nonnull(f);
	memset(err, 0, sizeof *err);
	ck_assert_int_eq(cc_camera_write(f, c, fmt, name, err), want);
	rewind(f);
	return f;
}

/* The whole of f as a string (caller frees). */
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

static FILE *str_tmp(const char *text, size_t len)
{
	FILE *f = tmpfile();

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(fwrite(text, 1, len, f), len);
	rewind(f);
	return f;
}

/* Read a camera from text; the status. */
static cc_status read_text(const char *text, size_t len, cc_calib *c,
                           cc_format *fmt, cc_error *err)
{
	FILE *f = str_tmp(text, len);
	cc_status s;

	memset(err, 0, sizeof *err);
	s = cc_camera_read(f, "test.yaml", c, fmt, err);
	fclose(f);
	return s;
}

/* Write in fmt, read back; the format read must be fmt. */
static void round_trip(const cc_calib *in, cc_format fmt, cc_calib *out)
{
	cc_error err;
	cc_format got;
	FILE *f = write_tmp(in, fmt, NULL, CC_OK, &err);

	ck_assert_msg(cc_camera_read(f, "rt", out, &got, &err) == CC_OK,
	              "%s: %s", cc_format_name(fmt), err.msg);
	ck_assert_int_eq(got, fmt);
	fclose(f);
}

/* ---- a libyaml document, independent of camcal's reader ---- */

typedef struct {
	yaml_document_t doc;
} ydoc;

/* Load f with libyaml itself, skipping OpenCV's "%YAML:1.0" line. */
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

/* Entries of a flat sequence, which must have n of them. */
static void yvec(ydoc *d, yaml_node_t *s, double *v, int n)
{
	ck_assert_ptr_nonnull(s);
	ck_assert_int_eq(s->type, YAML_SEQUENCE_NODE);
	ck_assert_int_eq(s->data.sequence.items.top - s->data.sequence.items.start,
	                 n);
	for (int i = 0; i < n; i++)
		v[i] = ynum(yaml_document_get_node(&d->doc,
		                                   s->data.sequence.items.start[i]));
}

/* Same doubles, bit for bit (0 and -0 count as equal: files have no -0). */
static void same(const double *a, const double *b, int n, const char *what)
{
	for (int i = 0; i < n; i++)
		ck_assert_msg(a[i] == b[i], "%s[%d]: %.17g != %.17g", what, i,
		              a[i], b[i]);
}

static void K_of(const cc_calib *c, double K[9])
{
	double M[3][3];

	cc_camera_K(&c->cam.in, M);
	memcpy(K, M, sizeof M);
}

/* ------------------------------------------------------------------ */
/* Writers, read back with libyaml                                     */

START_TEST(opencv_written_exactly)
{
	cc_calib c;
	cc_error err;
	ydoc d;
	double K[9], got[9], dist[5];
	FILE *f;
	char *text;
	yaml_node_t *m;

	make_calib(CAL_BROWN, 1, &c);
	f = write_tmp(&c, CC_FMT_OPENCV, NULL, CC_OK, &err);
	text = slurp(f);
	ck_assert_msg(strncmp(text, "%YAML:1.0\n---\n", 14) == 0, "%s", text);
	ck_assert_ptr_nonnull(strstr(text, "camera_matrix: !!opencv-matrix\n"));
	free(text);
	ydoc_load(&d, f);
	ck_assert_double_eq(ynum(ynode(&d, NULL, "image_width")), 640);
	ck_assert_double_eq(ynum(ynode(&d, NULL, "image_height")), 480);
	m = ynode(&d, NULL, "camera_matrix");
	ck_assert_str_eq((char *)m->tag, "tag:yaml.org,2002:opencv-matrix");
	ck_assert_double_eq(ynum(ynode(&d, m, "rows")), 3);
	ck_assert_double_eq(ynum(ynode(&d, m, "cols")), 3);
	ck_assert_str_eq((char *)ynode(&d, m, "dt")->data.scalar.value, "d");
	yvec(&d, ynode(&d, m, "data"), got, 9);
	K_of(&c, K);
	same(got, K, 9, "K");
	m = ynode(&d, NULL, "distortion_coefficients");
	ck_assert_double_eq(ynum(ynode(&d, m, "cols")), 5);
	yvec(&d, ynode(&d, m, "data"), dist, 5);
	same(dist, c.cam.dist.k, 5, "D");
	ck_assert(ynum(ynode(&d, NULL, "avg_reprojection_error")) == c.final.rms);
	yaml_document_delete(&d.doc);
	fclose(f);
}
END_TEST

START_TEST(ros_written_exactly)
{
	cc_calib c;
	cc_error err;
	ydoc d;
	double K[9], got[12], P[12] = { 0 }, I[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
	FILE *f;
	yaml_node_t *m;

	make_calib(CAL_BROWN, 2, &c);
	f = write_tmp(&c, CC_FMT_ROS, "left", CC_OK, &err);
	ydoc_load(&d, f);
	ck_assert_str_eq((char *)ynode(&d, NULL, "camera_name")->data.scalar.value,
	                 "left");
	ck_assert_str_eq((char *)ynode(&d, NULL, "distortion_model")
	                         ->data.scalar.value, "plumb_bob");
	ck_assert_double_eq(ynum(ynode(&d, NULL, "image_width")), 640);
	K_of(&c, K);
	yvec(&d, ynode(&d, ynode(&d, NULL, "camera_matrix"), "data"), got, 9);
	same(got, K, 9, "K");
	yvec(&d, ynode(&d, ynode(&d, NULL, "distortion_coefficients"), "data"),
	     got, 5);
	same(got, c.cam.dist.k, 5, "D");
	yvec(&d, ynode(&d, ynode(&d, NULL, "rectification_matrix"), "data"),
	     got, 9);
	same(got, I, 9, "R");
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			P[4 * i + j] = K[3 * i + j];
	m = ynode(&d, NULL, "projection_matrix");
	ck_assert_double_eq(ynum(ynode(&d, m, "cols")), 4);
	yvec(&d, ynode(&d, m, "data"), got, 12);
	same(got, P, 12, "P");
	yaml_document_delete(&d.doc);
	fclose(f);
}
END_TEST

START_TEST(ros_camera_name_default)
{
	cc_calib c;
	cc_error err;
	FILE *f;
	char *text;

	make_calib(CAL_BROWN, 3, &c);
	f = write_tmp(&c, CC_FMT_ROS, NULL, CC_OK, &err);
	text = slurp(f);
	ck_assert_ptr_nonnull(strstr(text, "\ncamera_name: camera\n"));
	free(text);
	fclose(f);
	strcpy(c.camera_name, "wrist");
	f = write_tmp(&c, CC_FMT_ROS, NULL, CC_OK, &err);
	text = slurp(f);
	ck_assert_ptr_nonnull(strstr(text, "\ncamera_name: wrist\n"));
	free(text);
	fclose(f);
}
END_TEST

START_TEST(camcal_written_exactly)
{
	cc_calib c;
	cc_error err;
	ydoc d;
	double K[9], got[9], in[5];
	FILE *f;
	yaml_node_t *m, *row;

	make_calib(CAL_FP_SKEW, 4, &c);
	f = write_tmp(&c, CC_FMT_CAMCAL, NULL, CC_OK, &err);
	ydoc_load(&d, f);
	K_of(&c, K);
	m = ynode(&d, NULL, "K");
	for (int i = 0; i < 3; i++) {
		row = yaml_document_get_node(&d.doc, m->data.sequence.items.start[i]);
		yvec(&d, row, got + 3 * i, 3);
	}
	same(got, K, 9, "K");
	m = ynode(&d, NULL, "intrinsics");
	in[0] = ynum(ynode(&d, m, "alpha")), in[1] = ynum(ynode(&d, m, "beta"));
	in[2] = ynum(ynode(&d, m, "theta_deg"));
	in[3] = ynum(ynode(&d, m, "x0")), in[4] = ynum(ynode(&d, m, "y0"));
	same(in, (double[]){ c.cam.in.alpha, c.cam.in.beta, c.cam.in.theta_deg,
	                     c.cam.in.x0, c.cam.in.y0 }, 5, "intrinsics");
	yaml_document_delete(&d.doc);
	fclose(f);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Round trips                                                         */

/* What OpenCV and ROS hold comes back to the last bit. */
static void check_held(const cc_calib *a, const cc_calib *b, int rms)
{
	double Ka[9], Kb[9];

	K_of(a, Ka);
	K_of(b, Kb);
	same(Kb, Ka, 9, "K");
	same(b->cam.dist.k, a->cam.dist.k, 5, "D");
	ck_assert_int_eq(b->cam.dist.model, CC_DIST_BROWN);
	ck_assert_int_eq(b->cam.dist.nrad, a->cam.dist.nrad);
	ck_assert_int_eq(b->cam.dist.tangential, a->cam.dist.tangential);
	ck_assert_int_eq(b->cam.width, a->cam.width);
	ck_assert_int_eq(b->cam.height, a->cam.height);
	ck_assert(b->cam.in.theta_deg == 90);
	ck_assert_int_eq(b->cam.mirrored, a->cam.mirrored);
	ck_assert_int_eq(b->has_pose, 0);
	if (rms)
		ck_assert(b->final.rms == a->final.rms);
}

START_TEST(camcal_opencv_camcal)
{
	cc_calib c, a, b;

	make_calib(CAL_BROWN, 5, &c);
	round_trip(&c, CC_FMT_CAMCAL, &a); /* camcal file -> cc_calib */
	round_trip(&a, CC_FMT_OPENCV, &b);
	check_held(&a, &b, 1);
	ck_assert(b.cam.R[0][0] == 1 && b.cam.R[0][1] == 0 && b.cam.t[2] == 0);
	round_trip(&b, CC_FMT_CAMCAL, &c);
	check_held(&a, &c, 1);
}
END_TEST

START_TEST(camcal_ros_camcal)
{
	cc_calib c, a, b;

	make_calib(CAL_BROWN, 6, &c);
	round_trip(&c, CC_FMT_CAMCAL, &a);
	strcpy(a.camera_name, "head_camera");
	round_trip(&a, CC_FMT_ROS, &b);
	check_held(&a, &b, 0);
	ck_assert_str_eq(b.camera_name, "head_camera");
	round_trip(&b, CC_FMT_CAMCAL, &c);
	check_held(&a, &c, 0);
	ck_assert_str_eq(c.camera_name, "head_camera");
}
END_TEST

/* Reading a file and writing it again gives the same bytes. */
static void same_bytes(const cc_calib *c, cc_format fmt)
{
	cc_calib r;
	cc_error err;
	FILE *f1 = write_tmp(c, fmt, NULL, CC_OK, &err), *f2;
	char *t1 = slurp(f1), *t2;

	ck_assert_msg(cc_camera_read(f1, "f1", &r, NULL, &err) == CC_OK, "%s",
	              err.msg);
	f2 = write_tmp(&r, fmt, NULL, CC_OK, &err);
	t2 = slurp(f2);
	ck_assert_str_eq(t2, t1);
	free(t1);
	free(t2);
	fclose(f1);
	fclose(f2);
}

START_TEST(camcal_rewrite_same_bytes)
{
	static const cal_kind kinds[] = { CAL_BROWN, CAL_FP_SKEW, CAL_LINEAR,
	                                  CAL_MIRROR };
	cc_calib c;

	for (int k = 0; k < 4; k++)
		for (uint64_t seed = 10; seed < 14; seed++) {
			make_calib(kinds[k], seed, &c);
			same_bytes(&c, CC_FMT_CAMCAL);
		}
}
END_TEST

START_TEST(opencv_ros_rewrite_same_bytes)
{
	cc_calib c;

	make_calib(CAL_BROWN, 20, &c);
	same_bytes(&c, CC_FMT_OPENCV);
	same_bytes(&c, CC_FMT_ROS);
	c.cam.width = c.cam.height = 0;
	same_bytes(&c, CC_FMT_OPENCV);
}
END_TEST

START_TEST(mirrored_is_written)
{
	cc_calib c, b;
	double K[9];

	make_calib(CAL_MIRROR, 21, &c);
	ck_assert(c.cam.in.beta < 0);
	round_trip(&c, CC_FMT_OPENCV, &b);
	K_of(&b, K);
	ck_assert(K[4] < 0);
	ck_assert_int_eq(b.cam.mirrored, 1);
	check_held(&c, &b, 1);
	round_trip(&c, CC_FMT_ROS, &b);
	check_held(&c, &b, 0);
}
END_TEST

START_TEST(none_is_five_zeros)
{
	cc_calib c, b;
	cc_error err;
	FILE *f;
	char *text;

	make_calib(CAL_LINEAR, 22, &c);
	ck_assert_int_eq(c.cam.dist.model, CC_DIST_NONE);
	c.cam.in.theta_deg = 90; /* a linear fit has skew: not writable */
	f = write_tmp(&c, CC_FMT_OPENCV, NULL, CC_OK, &err);
	text = slurp(f);
	ck_assert_ptr_nonnull(strstr(text, "data: [0, 0, 0, 0, 0]\n"));
	free(text);
	ck_assert_int_eq(cc_camera_read(f, "none", &b, NULL, &err), CC_OK);
	ck_assert_int_eq(b.cam.dist.model, CC_DIST_BROWN);
	ck_assert_int_eq(b.cam.dist.nrad, 0);
	ck_assert_int_eq(b.cam.dist.tangential, 0);
	fclose(f);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Refusals                                                            */

static void refused(const cc_calib *c, cc_format fmt, cc_status want,
                    const char *needle)
{
	cc_error err;
	FILE *f = write_tmp(c, fmt, NULL, want, &err);

	ck_assert_msg(strstr(err.msg, needle) != NULL, "'%s' not in '%s'",
	              needle, err.msg);
	fseek(f, 0, SEEK_END);
	ck_assert_int_eq(ftell(f), 0); /* nothing half-written */
	fclose(f);
}

START_TEST(refuse_skew)
{
	cc_calib c;

	make_calib(CAL_BROWN, 30, &c);
	c.cam.in.theta_deg = 89.5;
	refused(&c, CC_FMT_OPENCV, CC_ERR_UNSUPPORTED, "skew");
	refused(&c, CC_FMT_ROS, CC_ERR_UNSUPPORTED, "skew");
	refused(&c, CC_FMT_OPENCV, CC_ERR_UNSUPPORTED,
	        "brown model with zero skew");
}
END_TEST

START_TEST(refuse_fp)
{
	cc_calib c;

	make_calib(CAL_FP_SKEW, 31, &c);
	c.cam.in.theta_deg = 90;
	refused(&c, CC_FMT_OPENCV, CC_ERR_UNSUPPORTED, "fp distortion");
	refused(&c, CC_FMT_ROS, CC_ERR_UNSUPPORTED, "fp distortion");
	refused(&c, CC_FMT_ROS, CC_ERR_UNSUPPORTED,
	        "brown model with zero skew");
	c.cam.in.theta_deg = 91;
	refused(&c, CC_FMT_OPENCV, CC_ERR_UNSUPPORTED, "skew (theta = 91 deg) "
	        "and fp");
}
END_TEST

START_TEST(ros_needs_image_size)
{
	cc_calib c;

	make_calib(CAL_BROWN, 32, &c);
	c.cam.width = c.cam.height = 0;
	refused(&c, CC_FMT_ROS, CC_ERR_INVAL, "needs the image size");
}
END_TEST

START_TEST(affine_camera)
{
	enum { N = 60 };
	static cc_corr pts[N];
	cc_calib_opts o = cc_calib_default_opts();
	cc_calib c, r;
	cc_camera cam;
	cc_error err;
	tu_rng rng;
	FILE *f;
	char *text;

	memset(&err, 0, sizeof err);
	tu_seed(&rng, 50);
	tu_camera(&rng, 0, 100, &cam);
	ck_assert_int_eq(tu_points(&rng, &cam, 100, N, 0.2, pts), 0);
	o.affine = 1;
	ck_assert_int_eq(cc_calibrate(pts, N, &o, &c, &err), CC_OK);
	f = write_tmp(&c, CC_FMT_CAMCAL, NULL, CC_OK, &err);
	text = slurp(f);
	ck_assert_ptr_nonnull(strstr(text, "\nmodel: affine\n"));
	ck_assert_ptr_nonnull(strstr(text, "\naffine_matrix:\n"));
	ck_assert_ptr_null(strstr(text, "nan"));
	ck_assert_ptr_null(strstr(text, "\nK:"));
	free(text);
	/* read back: the matrix to the last bit, its forms derived again */
	ck_assert_int_eq(cc_camera_read(f, "aff", &r, NULL, &err), CC_OK);
	ck_assert(r.affine && !r.has_pose);
	ck_assert(memcmp(r.aff.M, c.aff.M, sizeof r.aff.M) == 0);
	ck_assert(r.aff.wp.k == c.aff.wp.k && r.aff.wp.scale == c.aff.wp.scale);
	ck_assert(r.final.rms == c.final.rms && r.final.n == c.final.n);
	fclose(f);
	c.cam.width = 640, c.cam.height = 480;
	refused(&c, CC_FMT_OPENCV, CC_ERR_UNSUPPORTED, "affine");
	refused(&c, CC_FMT_ROS, CC_ERR_UNSUPPORTED, "affine");
}
END_TEST

/* ------------------------------------------------------------------ */
/* Reading files written by others                                     */

/* As OpenCV 4.6's cv::FileStorage writes it (3-space indent, "0."). */
static const char opencv_native[] =
	"%YAML:1.0\n"
	"---\n"
	"image_width: 768\n"
	"image_height: 576\n"
	"camera_matrix: !!opencv-matrix\n"
	"   rows: 3\n"
	"   cols: 3\n"
	"   dt: d\n"
	"   data: [ 1.0064755493134669e+03, 0., 3.8831199132822002e+02, 0.,\n"
	"       1.0013731302733842e+03, 2.7952680726659435e+02, 0., 0., 1. ]\n"
	"distortion_coefficients: !!opencv-matrix\n"
	"   rows: 5\n"
	"   cols: 1\n"
	"   dt: d\n"
	"   data: [ -1.3668378500707204e-01, -3.2126335677894413e-02, 0., 0.,\n"
	"       1.0000000000000000e-03 ]\n"
	"avg_reprojection_error: 2.8806834931889769e-01\n";

START_TEST(read_opencv_native)
{
	cc_calib c;
	cc_error err;
	cc_format fmt;

	ck_assert_msg(read_text(opencv_native, sizeof opencv_native - 1, &c,
	                        &fmt, &err) == CC_OK, "%s", err.msg);
	ck_assert_int_eq(fmt, CC_FMT_OPENCV);
	ck_assert(c.cam.in.alpha == 1006.4755493134669);
	ck_assert(c.cam.in.beta == 1001.3731302733842);
	ck_assert(c.cam.in.theta_deg == 90);
	ck_assert(c.cam.in.x0 == 388.31199132822002);
	ck_assert(c.cam.in.y0 == 279.52680726659435);
	ck_assert(c.cam.dist.k[4] == 1e-3);
	ck_assert_int_eq(c.cam.dist.nrad, 3);
	ck_assert_int_eq(c.cam.dist.tangential, 0);
	ck_assert(c.final.rms == 0.28806834931889769);
	ck_assert_int_eq(c.cam.width, 768);
	ck_assert_int_eq(c.has_pose, 0);
}
END_TEST

static const char ros_native[] =
	"image_width: 640\n"
	"image_height: 480\n"
	"camera_name: narrow_stereo\n"
	"camera_matrix:\n"
	"  rows: 3\n"
	"  cols: 3\n"
	"  data: [800, 0, 320, 0, 810, 240, 0, 0, 1]\n"
	"distortion_model: plumb_bob\n"
	"distortion_coefficients:\n"
	"  rows: 1\n"
	"  cols: 5\n"
	"  data: [-0.1, 0.01, 0.001, -0.002, 0]\n"
	"rectification_matrix:\n"
	"  rows: 3\n"
	"  cols: 3\n"
	"  data: [0.99, 0.1, 0, -0.1, 0.99, 0, 0, 0, 1]\n"
	"projection_matrix:\n"
	"  rows: 3\n"
	"  cols: 4\n"
	"  data: [790, 0, 322, -40, 0, 790, 241, 0, 0, 0, 1, 0]\n";

START_TEST(read_ros_native)
{
	cc_calib c;
	cc_error err;
	cc_format fmt;

	ck_assert_msg(read_text(ros_native, sizeof ros_native - 1, &c, &fmt,
	                        &err) == CC_OK, "%s", err.msg);
	ck_assert_int_eq(fmt, CC_FMT_ROS);
	ck_assert_str_eq(c.camera_name, "narrow_stereo");
	ck_assert(c.cam.in.alpha == 800 && c.cam.in.beta == 810);
	ck_assert_int_eq(c.cam.dist.nrad, 2);
	ck_assert_int_eq(c.cam.dist.tangential, 1);
	ck_assert(c.cam.dist.k[3] == -0.002);
	ck_assert_int_eq(c.cam.height, 480);
}
END_TEST

START_TEST(read_opencv_skewed_K)
{
	static const char text[] =
		"%YAML:1.0\n---\n"
		"camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
		"   data: [ 800., -8., 320., 0., 810., 240., 0., 0., 1. ]\n"
		"distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 4\n"
		"   dt: d\n   data: [ 0., 0., 0., 0. ]\n";
	cc_calib c;
	cc_error err;
	double K[9];

	ck_assert_int_eq(read_text(text, sizeof text - 1, &c, NULL, &err), CC_OK);
	ck_assert(c.cam.in.theta_deg != 90);
	K_of(&c, K);
	ck_assert(fabs(K[1] + 8) < 1e-12 && fabs(K[4] - 810) < 1e-12);
	ck_assert_int_eq(c.cam.width, 0);
	refused(&c, CC_FMT_OPENCV, CC_ERR_UNSUPPORTED, "skew");
}
END_TEST

START_TEST(read_sample_truth)
{
	cc_calib c;
	cc_error err;
	cc_format fmt;

	memset(&err, 0, sizeof err);
	ck_assert_msg(cc_camera_load("data/sample_truth.yaml", &c, &fmt, &err)
	              == CC_OK, "%s:%ld: %s", err.where, err.line, err.msg);
	ck_assert_int_eq(fmt, CC_FMT_CAMCAL);
	ck_assert(c.cam.in.alpha == 1005 && c.cam.in.theta_deg == 90);
	ck_assert_int_eq(c.cam.dist.model, CC_DIST_FP);
	ck_assert_int_eq(c.cam.dist.nrad, 2);
	ck_assert(c.cam.dist.k[0] == 0.15);
	ck_assert_int_eq(c.has_pose, 1);
	ck_assert_int_eq((int)c.final.n, 507);
	ck_assert_int_eq(c.cam.width, 768);
}
END_TEST

START_TEST(load_missing_file)
{
	cc_calib c;
	cc_error err;

	memset(&err, 0, sizeof err);
	ck_assert_int_eq(cc_camera_load("/nonexistent/cam.yaml", &c, NULL, &err),
	                 CC_ERR_IO);
	ck_assert_str_eq(err.where, "/nonexistent/cam.yaml");
}
END_TEST

START_TEST(long_camera_name_warns)
{
	const char *at = strstr(ros_native, "narrow_stereo");
	char text[2048], name[301];
	cc_calib c;
	cc_error err;
	int n;

	memset(name, 'x', 300);
	name[300] = '\0';
	n = snprintf(text, sizeof text, "%.*s%s%s", (int)(at - ros_native),
	             ros_native, name, at + strlen("narrow_stereo"));
	ck_assert_int_eq(read_text(text, (size_t)n, &c, NULL, &err), CC_OK);
	ck_assert_int_eq((int)strlen(c.camera_name), 255);
	ck_assert_ptr_nonnull(strstr(err.warn, "cut"));
	/* 254 ASCII bytes and a 2-byte character: cut before the character */
	memset(name, 'x', 254);
	strcpy(name + 254, "\xc3\xa9");
	n = snprintf(text, sizeof text, "%.*s%s%s", (int)(at - ros_native),
	             ros_native, name, at + strlen("narrow_stereo"));
	ck_assert_int_eq(read_text(text, (size_t)n, &c, NULL, &err), CC_OK);
	ck_assert_int_eq((int)strlen(c.camera_name), 254);
}
END_TEST

/* "-0" reads as 0: the writers never write -0, so rereading agrees. */
START_TEST(negative_zero)
{
	static const char text[] =
		"%YAML:1.0\n---\n"
		"camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
		"   data: [ 800., -0., -0., 0., 810., -0., 0., 0., 1. ]\n"
		"distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n"
		"   dt: d\n   data: [ -0., 0., 0., 0., 0. ]\n";
	cc_calib c;
	cc_error err;

	ck_assert_int_eq(read_text(text, sizeof text - 1, &c, NULL, &err), CC_OK);
	ck_assert(c.cam.in.theta_deg == 90);
	ck_assert(!signbit(c.cam.in.x0) && !signbit(c.cam.in.y0));
	ck_assert(!signbit(c.cam.dist.k[0]));
}
END_TEST

START_TEST(partial_results_untouched)
{
	static const char bad[] = "camcal: 1\nmodel: perspective\nK: 5\n";
	cc_calib c;
	cc_error err;

	memset(&c, 0x5a, sizeof c);
	ck_assert_int_eq(read_text(bad, sizeof bad - 1, &c, NULL, &err),
	                 CC_ERR_FORMAT);
	ck_assert_int_eq(((unsigned char *)&c)[0], 0x5a);
	ck_assert_str_eq(err.where, "test.yaml");
}
END_TEST

/* Every cut of a good file: a clean status, never a crash (valgrind). */
START_TEST(truncated_files)
{
	cc_calib c, r;
	cc_error err;
	FILE *f;
	char *text;
	size_t len;

	make_calib(CAL_BROWN, 40, &c);
	f = write_tmp(&c, CC_FMT_CAMCAL, NULL, CC_OK, &err);
	text = slurp(f);
	fclose(f);
	len = strlen(text);
	for (size_t cut = 0; cut < len; cut += 7) {
		cc_status s = read_text(text, cut, &r, NULL, &err);
		ck_assert_msg(s == CC_OK || s == CC_ERR_FORMAT, "cut %zu: %s", cut,
		              cc_strerror(s));
		if (s != CC_OK)
			ck_assert(err.msg[0] != '\0');
	}
	/* cut inside K: intrinsics never come */
	ck_assert_int_eq(read_text(text, (size_t)(strstr(text, "K:") - text) + 20,
	                           &r, NULL, &err), CC_ERR_FORMAT);
	free(text);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Malformed files, one loop iteration each                            */

#define CC1 "camcal: 1\n"
#define CC2 "model: perspective\n"
#define CC3 "image_size: [640, 480]\n"
#define CCK "K:\n- [800, 0, 320]\n- [0, 810, 240]\n- [0, 0, 1]\n" /* 4-7 */
#define CCI "intrinsics: {alpha: 800, beta: 810, theta_deg: 90, x0: 320, " \
	"y0: 240}\n"                                               /* 8 */
#define CCD "distortion: {model: brown, coefficients: [-0.1, 0.01, 0, 0, " \
	"0]}\n"                                                     /* 9 */
#define CCBASE CC1 CC2 CC3 CCK CCI CCD
#define CCT "t: [0, 0, 5]\n"

#define CVH "%YAML:1.0\n---\n"
#define CVK(data) "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n" \
	"   dt: d\n   data: [ " data " ]\n"                            /* 3-7 */
#define CVK0 CVK("800., 0., 320., 0., 810., 240., 0., 0., 1.")
#define CVD(n, data) "distortion_coefficients: !!opencv-matrix\n" \
	"   rows: 1\n   cols: " n "\n   dt: d\n   data: [ " data " ]\n" /* 8-12 */
#define CVD0 CVD("5", "-0.1, 0.01, 0., 0., 0.")

#define RS1 "image_width: 640\nimage_height: 480\n"
#define RSK "camera_matrix:\n  rows: 3\n  cols: 3\n" \
	"  data: [800, 0, 320, 0, 810, 240, 0, 0, 1]\n"            /* 3-6 */
#define RSM "distortion_model: plumb_bob\n"                     /* 7 */
#define RSD "distortion_coefficients:\n  rows: 1\n  cols: 5\n" \
	"  data: [-0.1, 0.01, 0, 0, 0]\n"                         /* 8-11 */

#define KB0 "cam0:\n"                                             /* 1 */
#define KBM "  camera_model: pinhole\n"                           /* 2 */
#define KBI "  intrinsics: [800, 810, 320, 240]\n"                 /* 3 */
#define KBDM "  distortion_model: radtan\n"                        /* 4 */
#define KBD "  distortion_coeffs: [-0.1, 0.01, 0.001, -0.002]\n"    /* 5 */
#define KBR "  resolution: [640, 480]\n"                           /* 6 */

typedef struct {
	const char *name;
	const char *text;
	cc_status status;
	long line;          /* 0: not checked */
	const char *needle; /* in the message */
} bad_case;

static const bad_case bad[] = {
	{ "valid base", CCBASE, CC_OK, 0, NULL },
	{ "empty", "", CC_ERR_FORMAT, 0, "empty" },
	{ "root list", "- 1\n- 2\n", CC_ERR_FORMAT, 1, "mapping" },
	{ "not a camera", "foo: 1\nbar: 2\n", CC_ERR_FORMAT, 1,
	  "not a camera file" },
	{ "syntax", CC1 "K: [1, 2\nmodel: x\n", CC_ERR_FORMAT, 0, "YAML" },
	{ "K scalar", CC1 CC2 CC3 "K: 5\n" CCI CCD, CC_ERR_FORMAT, 4,
	  "'K' must be a list" },
	{ "intrinsics list", CC1 CC2 CC3 CCK "intrinsics: [1, 2]\n" CCD,
	  CC_ERR_FORMAT, 8, "'intrinsics' must be a mapping" },
	{ "no alpha", CC1 CC2 CC3 CCK "intrinsics: {beta: 810, theta_deg: 90, "
	  "x0: 320, y0: 240}\n" CCD, CC_ERR_FORMAT, 8, "'intrinsics.alpha'" },
	{ "no distortion", CC1 CC2 CC3 CCK CCI, CC_ERR_FORMAT, 1,
	  "missing key 'distortion'" },
	{ "K 3x4", CC1 CC2 CC3 "K:\n- [800, 0, 320, 1]\n- [0, 810, 240, 1]\n"
	  "- [0, 0, 1, 1]\n" CCI CCD, CC_ERR_FORMAT, 4, "3 rows of 3" },
	{ "K ragged", CC1 CC2 CC3 "K:\n- [800, 0, 320]\n- [0, 810]\n"
	  "- [0, 0, 1, 240]\n" CCI CCD, CC_ERR_FORMAT, 4, "3 rows of 3" },
	{ "K flat", CC1 CC2 CC3 "K: [800, 0, 320, 0, 810, 240, 0, 0, 1]\n"
	  "\n\n\n" CCI CCD, CC_ERR_FORMAT, 4, "3 rows of 3" },
	{ "nan", CC1 CC2 CC3 CCK "intrinsics: {alpha: .nan, beta: 810, "
	  "theta_deg: 90, x0: 320, y0: 240}\n" CCD, CC_ERR_FORMAT, 8,
	  "'intrinsics.alpha' is not a finite number" },
	{ "inf", CC1 CC2 CC3 CCK "intrinsics: {alpha: 800, beta: inf, "
	  "theta_deg: 90, x0: 320, y0: 240}\n" CCD, CC_ERR_FORMAT, 8,
	  "'intrinsics.beta' is not a finite number" },
	{ "overflow", CC1 CC2 CC3 CCK CCI "distortion: {model: brown, "
	  "coefficients: [1e999, 0, 0, 0, 0]}\n", CC_ERR_FORMAT, 9,
	  "distortion.coefficients" },
	{ "string number", CC1 CC2 "image_size: [640, wide]\n" CCK CCI CCD,
	  CC_ERR_FORMAT, 3, "image_size" },
	{ "image size 1", CC1 CC2 "image_size: [640]\n" CCK CCI CCD,
	  CC_ERR_FORMAT, 3, "image_size" },
	{ "image size 0", CC1 CC2 "image_size: [0, 480]\n" CCK CCI CCD,
	  CC_ERR_FORMAT, 3, "image_size" },
	{ "affine without its matrix", CC1 "model: affine\n" CC3 CCK CCI CCD,
	  CC_ERR_FORMAT, 1, "affine_matrix" },
	{ "version 2", "camcal: 2\n" CC2 CC3 CCK CCI CCD, CC_ERR_UNSUPPORTED,
	  1, "version 2" },
	{ "K disagrees", CC1 CC2 CC3 CCK "intrinsics: {alpha: 800.001, beta: "
	  "810, theta_deg: 90, x0: 320, y0: 240}\n" CCD, CC_ERR_FORMAT, 4,
	  "disagrees" },
	{ "R not orthonormal", CCBASE "R: [[1, 0, 0], [0, 1, 0], [0, 0, "
	  "1.001]]\n" CCT, CC_ERR_FORMAT, 10, "proper rotation" },
	{ "R reflection", CCBASE "R: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]\n" CCT,
	  CC_ERR_FORMAT, 10, "proper rotation" },
	{ "R without t", CCBASE "R: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
	  CC_ERR_FORMAT, 1, "missing key 't'" },
	{ "distortion model", CC1 CC2 CC3 CCK CCI "distortion: {model: fisheye, "
	  "coefficients: []}\n", CC_ERR_FORMAT, 9, "fisheye" },
	{ "brown 4", CC1 CC2 CC3 CCK CCI "distortion: {model: brown, "
	  "coefficients: [0, 0, 0, 0]}\n", CC_ERR_FORMAT, 9, "brown with 5" },
	{ "mirrored maybe", CCBASE "mirrored: maybe\n", CC_ERR_FORMAT, 10,
	  "'mirrored' must be true or false" },
	{ "termination", CCBASE "fit: {points: 10, rms_px: 0.1, max_px: 0.2, "
	  "method: nonlinear, iterations: 3, termination: bored, "
	  "linear_rms_px: 0.2, sigma_px: 0.1}\n", CC_ERR_FORMAT, 10,
	  "fit.termination" },
	{ "fit rms", CCBASE "fit: {rms_px: -0.1}\n", CC_ERR_FORMAT, 10,
	  "'fit.rms_px' must not be negative" },
	{ "fit points", CCBASE "fit: {points: -3, rms_px: 0.1, max_px: 0.2}\n",
	  CC_ERR_FORMAT, 10, "fit.points" },
	{ "duplicate key", CCBASE CCI, CC_ERR_FORMAT, 10,
	  "duplicate key 'intrinsics'" },
	{ "billion laughs",
	  "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
	  "b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
	  "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\n"
	  "d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
	  "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]\n"
	  "f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
	  "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]\n"
	  "h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g]\n"
	  "i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]\n"
	  CC1 CC2 "K: *i\n" CCI CCD, CC_ERR_FORMAT, 12, "aliases" },
	{ "alias cycle", CC1 CC2 "K: &k [*k, *k, *k]\n" CCI CCD, CC_ERR_FORMAT,
	  3, "aliases" },
	{ "alias value", CC1 CC2 CC3 CCK "intrinsics: &in {alpha: 800, beta: "
	  "810, theta_deg: 90, x0: 320, y0: 240}\n" CCD "extra: *in\n",
	  CC_ERR_FORMAT, 10, "aliases" },
	{ "cv huge", CVH "camera_matrix: !!opencv-matrix\n   rows: 100000\n"
	  "   cols: 100000\n   dt: d\n   data: [ 1. ]\n" CVD0, CC_ERR_FORMAT, 4,
	  "camera_matrix.rows" },
	{ "cv dt", CVH "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
	  "   dt: u\n   data: [ 800., 0., 320., 0., 810., 240., 0., 0., 1. ]\n"
	  CVD0, CC_ERR_FORMAT, 6, "dt" },
	{ "cv count", CVH CVK("800., 0., 320., 0., 810., 240., 0., 0.") CVD0,
	  CC_ERR_FORMAT, 7, "8 numbers" },
	{ "cv 3x4", CVH "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 4\n"
	  "   dt: d\n   data: [ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 ]\n" CVD0,
	  CC_ERR_FORMAT, 3, "not 3x3" },
	{ "cv lower", CVH CVK("800., 0., 320., 5., 810., 240., 0., 0., 1.") CVD0,
	  CC_ERR_FORMAT, 3, "upper triangular" },
	{ "cv fx", CVH CVK("-800., 0., 320., 0., 810., 240., 0., 0., 1.") CVD0,
	  CC_ERR_FORMAT, 3, "fx > 0" },
	{ "cv word", CVH CVK("800., 0., 320., 0., abc, 240., 0., 0., 1.") CVD0,
	  CC_ERR_FORMAT, 7, "camera_matrix.data" },
	{ "cv word line", CVH "camera_matrix: !!opencv-matrix\n   rows: 3\n"
	  "   cols: 3\n   dt: d\n   data: [ 800., 0., 320., 0.,\n"
	  "       810., 240., 0., 0., 1.x ]\n" CVD0, CC_ERR_FORMAT, 8,
	  "not a finite number: '1.x'" },
	{ "K nested", CC1 CC2 CC3 "K:\n- [800, 0, 320]\n- [0, [810], 240]\n"
	  "- [0, 0, 1]\n" CCI CCD, CC_ERR_FORMAT, 4, "3 rows of 3" },
	{ "K word", CC1 CC2 CC3 "K:\n- [800, 0, 320]\n- [0, 810, 240]\n"
	  "- [0, 0, one]\n" CCI CCD, CC_ERR_FORMAT, 7, "'one'" },
	{ "cv 13 coefficients", CVH CVK0 CVD("13", "0., 0., 0., 0., 0., 0., 0., "
	  "0., 0., 0., 0., 0., 0."), CC_ERR_FORMAT, 8,
	  "13 distortion coefficients" },
	{ "cv fisheye 5", "%YAML:1.0\n---\nfisheye_model: 1\n" CVK0 CVD0,
	  CC_ERR_FORMAT, 9, "fisheye with 4" },
	{ "cv fisheye_model 2", "%YAML:1.0\n---\nfisheye_model: 2\n" CVK0 CVD0,
	  CC_ERR_FORMAT, 3, "fisheye_model" },
	{ "brown with k4", CC1 CC2 CC3 CCK CCI "distortion: {model: brown, "
	  "coefficients: [0, 0, 0, 0, 0, 0.1, 0, 0, 0, 0, 0, 0]}\n", CC_ERR_FORMAT,
	  9, "rational" },
	{ "rational 5", CC1 CC2 CC3 CCK CCI "distortion: {model: rational, "
	  "coefficients: [0, 0, 0, 0, 0]}\n", CC_ERR_FORMAT, 9,
	  "rational with 8, 12 or 14" },
	{ "fisheye 15", CC1 CC2 CC3 CCK CCI "distortion: {model: fisheye, "
	  "coefficients: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}\n",
	  CC_ERR_FORMAT, 9, "distortion.coefficients" },
	{ "unknown model", CC1 CC2 CC3 CCK CCI "distortion: {model: kb8, "
	  "coefficients: []}\n", CC_ERR_FORMAT, 9, "kb8" },
	{ "cv 7 coefficients", CVH CVK0 CVD("7", "0., 0., 0., 0., 0., 0., 0."),
	  CC_ERR_FORMAT, 8, "7 distortion coefficients" },
	{ "cv no distortion", CVH CVK0, CC_ERR_FORMAT, 3,
	  "no distortion coefficients: looked for 'distortion_coefficients'" },
	{ "cv distortion matrix", CVH CVK0 "distortion_coefficients: "
	  "!!opencv-matrix\n   rows: 2\n   cols: 3\n   dt: d\n"
	  "   data: [ 0., 0., 0., 0., 0., 0. ]\n", CC_ERR_FORMAT, 8,
	  "not a vector" },
	{ "cv untagged distortion", CVH CVK0 "distortion_coefficients:\n"
	  "   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n",
	  CC_ERR_FORMAT, 8, "!!opencv-matrix" },
	{ "ros valid", RS1 RSK RSM RSD, CC_OK, 0, NULL },
	{ "ros equidistant 5", RS1 RSK "distortion_model: equidistant\n" RSD,
	  CC_ERR_FORMAT, 8, "fisheye with 4" },
	{ "ros unknown model", RS1 RSK "distortion_model: fov\n" RSD,
	  CC_ERR_UNSUPPORTED, 7, "'fov'" },
	{ "ros width", "image_width: -5\nimage_height: 480\n" RSK RSM RSD,
	  CC_ERR_FORMAT, 1, "image_width" },
	{ "ros height", "image_width: 640\nimage_height: 480.5\n" RSK RSM RSD,
	  CC_ERR_FORMAT, 2, "image_height" },
	{ "ros no K", RS1 RSM RSD, CC_ERR_FORMAT, 1,
	  "missing key 'camera_matrix'" },
	{ "ros P 3x3", RS1 RSK RSM RSD "projection_matrix:\n  rows: 3\n"
	  "  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n", CC_ERR_FORMAT, 12,
	  "not 3x4" },
	{ "ros data map", RS1 "camera_matrix:\n  rows: 3\n  cols: 3\n"
	  "  data: {a: 1}\n" RSM RSD, CC_ERR_FORMAT, 6,
	  "'camera_matrix.data' must be a list" },
	{ "warp valid", CCBASE "board_warp: {kx: 0.5, ky: -0.25, extent: [270, "
	  "180], sigma_kx: 0.01}\n", CC_OK, 0, NULL },
	{ "warp no ky", CCBASE "board_warp: {kx: 0.5, extent: [270, 180]}\n",
	  CC_ERR_FORMAT, 10, "'board_warp.ky'" },
	{ "warp extent 0", CCBASE "board_warp: {kx: 0.5, ky: 0, extent: [0, "
	  "180]}\n", CC_ERR_FORMAT, 10, "'board_warp.extent' must be positive" },
	{ "warp negative sigma", CCBASE "board_warp: {kx: 0.5, ky: 0, extent: "
	  "[270, 180], sigma_ky: -1}\n", CC_ERR_FORMAT, 10,
	  "'board_warp.sigma_ky' must not be negative" },
	{ "warp a list", CCBASE "board_warp: [0.5, 0]\n", CC_ERR_FORMAT, 10,
	  "'board_warp' must be a mapping" },
	{ "kalibr valid", KB0 KBM KBI KBDM KBD KBR, CC_OK, 0, NULL },
	{ "kalibr with Kalibr's other keys", KB0 "  cam_overlaps: []\n" KBM KBI
	  KBDM KBD KBR "  rostopic: /cam0/image_raw\n", CC_OK, 0, NULL },
	{ "kalibr no intrinsics", KB0 KBM KBDM KBD KBR, CC_ERR_FORMAT, 0,
	  "'cam0.intrinsics'" },
	{ "kalibr 3 intrinsics", KB0 KBM "  intrinsics: [800, 810, 320]\n" KBDM
	  KBD KBR, CC_ERR_FORMAT, 3, "'cam0.intrinsics' must be a list of 4" },
	{ "kalibr 5 radtan", KB0 KBM KBI KBDM
	  "  distortion_coeffs: [-0.1, 0.01, 0, 0, 0.001]\n" KBR, CC_ERR_FORMAT, 5,
	  "has 5 numbers: radtan has 4 (k1 k2 r1 r2)" },
	{ "kalibr 3 equidistant", KB0 KBM KBI "  distortion_model: equidistant\n"
	  "  distortion_coeffs: [0.1, 0.01, 0.001]\n" KBR, CC_ERR_FORMAT, 5,
	  "equidistant has 4 (k1 k2 k3 k4)" },
	{ "kalibr fov", KB0 KBM KBI "  distortion_model: fov\n"
	  "  distortion_coeffs: [0.9]\n" KBR, CC_ERR_UNSUPPORTED, 4, "'fov'" },
	{ "kalibr omni", KB0 "  camera_model: omni\n" KBI KBDM KBD KBR,
	  CC_ERR_UNSUPPORTED, 2, "'omni'" },
	{ "kalibr no distortion_model", KB0 KBM KBI KBD KBR, CC_ERR_FORMAT, 0,
	  "distortion_model" },
	{ "kalibr resolution 1.5", KB0 KBM KBI KBDM KBD
	  "  resolution: [640.5, 480]\n", CC_ERR_FORMAT, 6, "whole numbers" },
	{ "kalibr resolution 3", KB0 KBM KBI KBDM KBD
	  "  resolution: [640, 480, 1]\n", CC_ERR_FORMAT, 6, "list of 2" },
	{ "kalibr cam1 only", "cam1:\n" KBM KBI KBDM KBD KBR, CC_ERR_FORMAT, 1,
	  "without 'cam0' (it has 'cam1')" },
	{ "kalibr fu 0", KB0 KBM "  intrinsics: [0, 810, 320, 240]\n" KBDM KBD
	  KBR, CC_ERR_FORMAT, 3, "fx > 0" },
};

START_TEST(malformed)
{
	const bad_case *b = &bad[_i];
	cc_calib c;
	cc_error err;
	cc_status s = read_text(b->text, strlen(b->text), &c, NULL, &err);

	ck_assert_msg(s == b->status, "%s: %s, not %s (%s)", b->name,
	              cc_strerror(s), cc_strerror(b->status), err.msg);
	if (s == CC_OK)
		return;
	ck_assert_str_eq(err.where, "test.yaml");
	if (b->line > 0)
		ck_assert_msg(err.line == b->line, "%s: line %ld, not %ld (%s)",
		              b->name, err.line, b->line, err.msg);
	if (b->needle != NULL)
		ck_assert_msg(strstr(err.msg, b->needle) != NULL,
		              "%s: '%s' not in '%s'", b->name, b->needle, err.msg);
}
END_TEST

/* ------------------------------------------------------------------ */
/* The lens models in every layout                                     */

/* A lens: its model, extra terms, and the file layouts that hold it. */
typedef struct {
	cc_dist_model dm;
	unsigned flags;
	int count;      /* coefficients in the files */
	int ros;        /* ROS camera_info holds it */
	const char *ros_model;
} lens_case;

static const lens_case lenses[] = {
	{ CC_DIST_BROWN, 0, 5, 1, "plumb_bob" },
	{ CC_DIST_BROWN, CC_DIST_THIN_PRISM, 12, 0, NULL },
	{ CC_DIST_BROWN, CC_DIST_TILT, 14, 0, NULL },
	{ CC_DIST_RATIONAL, 0, 8, 1, "rational_polynomial" },
	{ CC_DIST_RATIONAL, CC_DIST_THIN_PRISM, 12, 0, NULL },
	{ CC_DIST_RATIONAL, CC_DIST_THIN_PRISM | CC_DIST_TILT, 14, 0, NULL },
	{ CC_DIST_FISHEYE, 0, 4, 1, "equidistant" },
};

/*
 * A calibration of lens L: a brown calibration's camera with L's
 * coefficients (distinct, none zero where L has the term) and a sigma for
 * each, as cc_calibrate would leave it.
 */
static void lens_calib(const lens_case *L, uint64_t seed, cc_calib *c)
{
	tu_rng r;

	make_calib(CAL_BROWN, seed, c);
	tu_seed(&r, seed);
	memset(c->cam.dist.k, 0, sizeof c->cam.dist.k);
	c->cam.dist.model = L->dm;
	c->cam.dist.flags = L->flags;
	for (int j = 0; j < L->count; j++) {
		if (L->dm == CC_DIST_BROWN && j >= 5 && j < 8)
			continue; /* brown's k4..k6 slots stay 0 */
		if (L->flags == CC_DIST_TILT && j >= 8 && j < 12)
			continue; /* tilt without thin prism */
		c->cam.dist.k[j] = tu_uniform(&r, -0.1, 0.1);
		c->sigma[CC_P_D0 + j] = tu_uniform(&r, 1e-4, 1e-3);
	}
	for (int j = L->count; j < CC_DIST_MAXK; j++)
		c->sigma[CC_P_D0 + j] = -1;
	c->cam.dist.nrad = 3, c->cam.dist.tangential = L->dm != CC_DIST_FISHEYE;
	c->cov.n = 0; /* the sigmas above are made up: not its diagonal */
}

/* The model and every coefficient come back to the last bit. */
static void lens_held(const lens_case *L, const cc_calib *a,
                      const cc_calib *b)
{
	double Ka[9], Kb[9];

	K_of(a, Ka);
	K_of(b, Kb);
	same(Kb, Ka, 9, "K");
	ck_assert_msg(b->cam.dist.model == L->dm, "model %s read as %s",
	              cc_dist_name(L->dm), cc_dist_name(b->cam.dist.model));
	ck_assert_int_eq(cc_dist_count(&b->cam.dist), L->count);
	same(b->cam.dist.k, a->cam.dist.k, CC_DIST_MAXK, "D");
}

START_TEST(lens_round_trips)
{
	const lens_case *L = &lenses[_i];
	cc_calib c, a, b;
	cc_error err;
	FILE *f;

	lens_calib(L, 40 + (uint64_t)_i, &c);
	/* camcal: everything, the model by name, the sigmas by name */
	round_trip(&c, CC_FMT_CAMCAL, &a);
	lens_held(L, &c, &a);
	for (int j = 0; j < CC_DIST_MAXK; j++)
		ck_assert_msg(a.sigma[CC_P_D0 + j] == c.sigma[CC_P_D0 + j],
		              "sigma of %s", cc_dist_coef_name(L->dm, j));
	same_bytes(&c, CC_FMT_CAMCAL);
	/* OpenCV */
	round_trip(&a, CC_FMT_OPENCV, &b);
	lens_held(L, &a, &b);
	same_bytes(&a, CC_FMT_OPENCV);
	round_trip(&b, CC_FMT_CAMCAL, &c);
	lens_held(L, &a, &c);
	/* ROS, or its refusal */
	if (!L->ros) {
		refused(&a, CC_FMT_ROS, CC_ERR_UNSUPPORTED, "thin-prism or tilt");
		return;
	}
	f = write_tmp(&a, CC_FMT_ROS, NULL, CC_OK, &err);
	{
		char *text = slurp(f), want[64];
		snprintf(want, sizeof want, "distortion_model: %s\n", L->ros_model);
		ck_assert_ptr_nonnull(strstr(text, want));
		free(text);
	}
	fclose(f);
	round_trip(&a, CC_FMT_ROS, &b);
	lens_held(L, &a, &b);
	same_bytes(&a, CC_FMT_ROS);
}
END_TEST

/* ------------------------------------------------------------------ */
/* Kalibr's camchain                                                    */

/* cam0's keys as the writer puts them, read back by libyaml. */
START_TEST(kalibr_written_exactly)
{
	cc_calib c;
	cc_error err;
	ydoc d;
	double K[9], in[4], D[4], res[2];
	FILE *f;
	yaml_node_t *m;

	make_calib(CAL_BROWN, 3, &c);
	f = write_tmp(&c, CC_FMT_KALIBR, NULL, CC_OK, &err);
	ydoc_load(&d, f);
	m = ynode(&d, NULL, "cam0");
	ck_assert_ptr_nonnull(m);
	ck_assert_str_eq((char *)ynode(&d, m, "camera_model")->data.scalar.value,
	                 "pinhole");
	ck_assert_str_eq((char *)ynode(&d, m, "distortion_model")
	                         ->data.scalar.value, "radtan");
	yvec(&d, ynode(&d, m, "intrinsics"), in, 4);
	K_of(&c, K);
	same(in, (double[]){ K[0], K[4], K[2], K[5] }, 4, "intrinsics");
	yvec(&d, ynode(&d, m, "distortion_coeffs"), D, 4);
	same(D, c.cam.dist.k, 4, "distortion_coeffs"); /* k1 k2 p1 p2 */
	yvec(&d, ynode(&d, m, "resolution"), res, 2);
	same(res, (double[]){ 640, 480 }, 2, "resolution");
	yaml_document_delete(&d.doc);
	fclose(f);
}
END_TEST

/* radtan, equidistant, none and a mirrored frame: back to the last bit,
   and the same bytes when written again. */
START_TEST(kalibr_round_trips)
{
	static const lens_case fe = { CC_DIST_FISHEYE, 0, 4, 1, NULL };
	cc_calib c, a, b;

	make_calib(CAL_BROWN, 7, &c);
	round_trip(&c, CC_FMT_CAMCAL, &a);
	round_trip(&a, CC_FMT_KALIBR, &b);
	check_held(&a, &b, 0);
	same_bytes(&a, CC_FMT_KALIBR);
	round_trip(&b, CC_FMT_CAMCAL, &c);
	check_held(&a, &c, 0);
	make_calib(CAL_MIRROR, 8, &c);
	round_trip(&c, CC_FMT_KALIBR, &b);
	check_held(&c, &b, 0);
	lens_calib(&fe, 9, &c);
	round_trip(&c, CC_FMT_KALIBR, &b);
	lens_held(&fe, &c, &b);
	same_bytes(&c, CC_FMT_KALIBR);
	c.cam.dist.model = CC_DIST_NONE;
	memset(c.cam.dist.k, 0, sizeof c.cam.dist.k);
	c.cam.dist.nrad = c.cam.dist.tangential = 0;
	round_trip(&c, CC_FMT_KALIBR, &b);
	ck_assert_int_eq(b.cam.dist.model, CC_DIST_NONE);
	same_bytes(&c, CC_FMT_KALIBR);
}
END_TEST

/* What a camchain cannot hold is refused, nothing written. */
/* c written in Kalibr's layout, as radtan. */
static void written_radtan(const cc_calib *c)
{
	cc_error err;
	FILE *f = write_tmp(c, CC_FMT_KALIBR, NULL, CC_OK, &err);
	char *s = slurp(f);

	ck_assert_ptr_nonnull(strstr(s, "distortion_model: radtan"));
	free(s);
	fclose(f);
}

START_TEST(kalibr_refusals)
{
	cc_calib c;

	make_calib(CAL_BROWN, 33, &c);
	c.cam.dist.k[4] = 0.01;
	refused(&c, CC_FMT_KALIBR, CC_ERR_UNSUPPORTED, "has k3");
	c.cam.dist.k[4] = 0;
	c.cam.in.theta_deg = 89.5;
	refused(&c, CC_FMT_KALIBR, CC_ERR_UNSUPPORTED, "skew (theta = 89.5");
	c.cam.in.theta_deg = 90;
	c.cam.dist.flags = CC_DIST_TILT;
	c.cam.dist.k[13] = 0.01; /* tau_y */
	refused(&c, CC_FMT_KALIBR, CC_ERR_UNSUPPORTED, "thin-prism or tilt");
	c.cam.dist.k[13] = 0; /* terms exactly 0 are not dropped terms */
	written_radtan(&c);
	c.cam.dist.flags = 0;
	c.cam.dist.model = CC_DIST_RATIONAL;
	c.cam.dist.k[6] = 0.1; /* k5 */
	refused(&c, CC_FMT_KALIBR, CC_ERR_UNSUPPORTED, "rational model");
	c.cam.dist.k[6] = 0;
	written_radtan(&c);
	c.cam.dist.model = CC_DIST_BROWN;
	c.cam.width = c.cam.height = 0;
	refused(&c, CC_FMT_KALIBR, CC_ERR_INVAL, "needs the image size");
	make_calib(CAL_FP_SKEW, 34, &c);
	c.cam.in.theta_deg = 90;
	refused(&c, CC_FMT_KALIBR, CC_ERR_UNSUPPORTED, "fp distortion");
}
END_TEST

/* Before calibrating: the options' camera, as cc_camera_write would. */
START_TEST(kalibr_options)
{
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;

	o.dist = CC_DIST_BROWN, o.nrad = 2, o.tangential = 1;
	o.fix |= CC_FIX_SKEW;
	ck_assert_int_eq(cc_format_check_opts(CC_FMT_KALIBR, &o, 640, 480, &err),
	                 CC_OK);
	ck_assert_int_eq(cc_format_check_opts(CC_FMT_KALIBR, &o, 0, 0, &err),
	                 CC_ERR_INVAL);
	o.nrad = 3;
	ck_assert_int_eq(cc_format_check_opts(CC_FMT_KALIBR, &o, 640, 480, &err),
	                 CC_ERR_UNSUPPORTED);
	ck_assert_ptr_nonnull(strstr(err.msg, "k3"));
	o.dist_fix = 1u << 4; /* --fix k3 */
	ck_assert_int_eq(cc_format_check_opts(CC_FMT_KALIBR, &o, 640, 480, &err),
	                 CC_OK);
	o.fix = 0;
	ck_assert_int_eq(cc_format_check_opts(CC_FMT_KALIBR, &o, 640, 480, &err),
	                 CC_ERR_UNSUPPORTED);
	ck_assert_ptr_nonnull(strstr(err.msg, "skew"));
}
END_TEST

/* The OpenCV layout of each lens, read back by libyaml. */
START_TEST(lens_opencv_layout)
{
	const lens_case *L = &lenses[_i];
	int fe = L->dm == CC_DIST_FISHEYE;
	cc_calib c;
	cc_error err;
	ydoc d;
	double got[CC_DIST_MAXK];
	yaml_node_t *m, *fm;
	FILE *f;

	lens_calib(L, 60 + (uint64_t)_i, &c);
	f = write_tmp(&c, CC_FMT_OPENCV, NULL, CC_OK, &err);
	ydoc_load(&d, f);
	fm = ynode(&d, NULL, "fisheye_model");
	if (fe)
		ck_assert_double_eq(ynum(fm), 1);
	else
		ck_assert_ptr_null(fm); /* as the brown files always were */
	m = ynode(&d, NULL, "distortion_coefficients");
	/* OpenCV's sample writes the fisheye vector 4 x 1, the others 1 x n */
	ck_assert_double_eq(ynum(ynode(&d, m, "rows")), fe ? 4 : 1);
	ck_assert_double_eq(ynum(ynode(&d, m, "cols")), fe ? 1 : L->count);
	yvec(&d, ynode(&d, m, "data"), got, L->count);
	same(got, c.cam.dist.k, L->count, "D");
	yaml_document_delete(&d.doc);
	fclose(f);
}
END_TEST

/*
 * Issue 12 item 10: an OpenCV fisheye file, as OpenCV's calibration
 * sample writes it (fisheye_model: 1, a 4 x 1 distortion_coefficients),
 * is the fisheye k1..k4, not plumb_bob k1 k2 p1 p2.
 */
static const char opencv_fisheye[] =
	"%YAML:1.0\n"
	"---\n"
	"calibration_time: \"Mon 01 Jan 2024 12:00:00 CET\"\n"
	"nr_of_frames: 25\n"
	"image_width: 1280\n"
	"image_height: 1024\n"
	"board_width: 9\n"
	"board_height: 6\n"
	"square_size: 25.\n"
	"flags: 14\n"
	"fisheye_model: 1\n"
	"camera_matrix: !!opencv-matrix\n"
	"   rows: 3\n"
	"   cols: 3\n"
	"   dt: d\n"
	"   data: [ 4.0251234567890123e+02, 0., 6.4012345678901234e+02, 0.,\n"
	"       4.0198765432109877e+02, 5.1187654321098765e+02, 0., 0., 1. ]\n"
	"distortion_coefficients: !!opencv-matrix\n"
	"   rows: 4\n"
	"   cols: 1\n"
	"   dt: d\n"
	"   data: [ -2.1234567890123456e-02, 3.1234567890123457e-03,\n"
	"       -4.1234567890123455e-04, 2.1234567890123457e-05 ]\n"
	"avg_reprojection_error: 2.5e-01\n";

START_TEST(read_opencv_fisheye)
{
	cc_calib c;
	cc_error err;
	cc_format fmt;
	double xd[2], p[2];

	ck_assert_msg(read_text(opencv_fisheye, sizeof opencv_fisheye - 1, &c,
	                        &fmt, &err) == CC_OK, "%s", err.msg);
	ck_assert_int_eq(fmt, CC_FMT_OPENCV);
	ck_assert_int_eq(c.cam.dist.model, CC_DIST_FISHEYE);
	ck_assert_int_eq(cc_dist_count(&c.cam.dist), 4);
	ck_assert(c.cam.dist.k[0] == -2.1234567890123456e-02);
	ck_assert(c.cam.dist.k[3] == 2.1234567890123457e-05);
	ck_assert_int_eq(c.cam.dist.nrad, 4);
	ck_assert_int_eq(c.cam.dist.tangential, 0);
	ck_assert(c.cam.in.theta_deg == 90);
	ck_assert_int_eq(c.cam.width, 1280);
	/* and it distorts as a fisheye: theta_d of a ray 1 rad off the axis */
	p[0] = tan(1.0), p[1] = 0;
	ck_assert_int_eq(cc_distort(&c.cam.dist, p, xd), CC_OK);
	ck_assert_double_eq_tol(xd[0], 1 + c.cam.dist.k[0] + c.cam.dist.k[1] +
	                        c.cam.dist.k[2] + c.cam.dist.k[3], 1e-15);
	/* fisheye_model: 0 is the pinhole reading of the same numbers */
	{
		char text[sizeof opencv_fisheye];
		strcpy(text, opencv_fisheye);
		memcpy(strstr(text, "fisheye_model: 1") + 15, "0", 1);
		ck_assert_int_eq(read_text(text, strlen(text), &c, NULL, &err),
		                 CC_OK);
		ck_assert_int_eq(c.cam.dist.model, CC_DIST_BROWN);
	}
}
END_TEST

/* cv::fisheye's K carries its skew alpha as K01 = fx alpha: held. */
START_TEST(opencv_fisheye_skew)
{
	cc_calib c, b;
	double Ka[9], Kb[9];

	lens_calib(&lenses[6], 70, &c);
	c.cam.in.theta_deg = 90.25;
	round_trip(&c, CC_FMT_OPENCV, &b);
	K_of(&c, Ka);
	K_of(&b, Kb);
	ck_assert(Ka[1] != 0);
	for (int i = 0; i < 9; i++)
		ck_assert_double_eq_tol(Kb[i], Ka[i], 1e-12 * fmax(fabs(Ka[i]), 1));
	refused(&c, CC_FMT_ROS, CC_ERR_UNSUPPORTED, "skew");
	c.cam.dist.model = CC_DIST_RATIONAL; /* OpenCV's pinhole has no skew */
	refused(&c, CC_FMT_OPENCV, CC_ERR_UNSUPPORTED, "zero-skew");
}
END_TEST

/* OpenCV's count rule: 8 rational, 12 and 14 brown when k4..k6 are 0. */
START_TEST(opencv_counts)
{
	static const char *const v[] = {
		CVH CVK0 CVD("8", "-0.1, 0.01, 0., 0., 0., 0., 0., 0."),
		CVH CVK0 CVD("12", "-0.1, 0.01, 0., 0., 0., 0., 0., 0., 1e-3, 0., "
		             "0., 0."),
		CVH CVK0 CVD("14", "-0.1, 0.01, 0., 0., 0., 0.2, 0., 0., 0., 0., "
		             "0., 0., 0.01, 0."),
	};
	static const cc_dist_model want[] = { CC_DIST_RATIONAL, CC_DIST_BROWN,
	                                      CC_DIST_RATIONAL };
	static const unsigned flags[] = { 0, CC_DIST_THIN_PRISM,
	                                  CC_DIST_THIN_PRISM | CC_DIST_TILT };
	cc_calib c;
	cc_error err;

	for (int i = 0; i < 3; i++) {
		ck_assert_msg(read_text(v[i], strlen(v[i]), &c, NULL, &err) ==
		              CC_OK, "%s", err.msg);
		ck_assert_int_eq(c.cam.dist.model, want[i]);
		ck_assert_uint_eq(c.cam.dist.flags, flags[i]);
	}
}
END_TEST

/* Generated inputs: too big, too deep, too wide, binary. */
START_TEST(hostile_inputs)
{
	size_t big = (1u << 20) + 1, deep = 200000;
	char *t = malloc(big + 1);
	cc_calib c;
	cc_error err;
	int n = 0;

	ck_assert_ptr_nonnull(t);
	memset(t, '#', big); /* one long comment */
	ck_assert_int_eq(read_text(t, big, &c, NULL, &err), CC_ERR_LIMIT);
	for (size_t i = 0; i < deep; i++)
		t[i] = '[', t[2 * deep - 1 - i] = ']';
	ck_assert_int_eq(read_text(t, 2 * deep, &c, NULL, &err), CC_ERR_LIMIT);
	ck_assert_int_eq(read_text(t, 33, &c, NULL, &err), CC_ERR_LIMIT);
	ck_assert_int_eq(read_text(t, 32, &c, NULL, &err), CC_ERR_FORMAT);
	for (int i = 0; i < 300; i++)
		n += sprintf(t + n, "k%d: %d\n", i, i);
	ck_assert_int_eq(read_text(t, (size_t)n, &c, NULL, &err), CC_ERR_LIMIT);
	memcpy(t, CCBASE, sizeof CCBASE);
	t[5] = '\0';
	ck_assert_int_eq(read_text(t, sizeof CCBASE - 1, &c, NULL, &err),
	                 CC_ERR_FORMAT);
	ck_assert_ptr_nonnull(strstr(err.msg, "NUL"));
	free(t);
}
END_TEST

/* ------------------------------------------------------------------ */

static Suite *yaml_suite(void)
{
	Suite *s = suite_create("yaml");
	TCase *w = tcase_create("write"), *rt = tcase_create("round_trip");
	TCase *no = tcase_create("refuse"), *rd = tcase_create("read");
	TCase *bd = tcase_create("malformed");

	tcase_add_test(w, opencv_written_exactly);
	tcase_add_test(w, ros_written_exactly);
	tcase_add_test(w, ros_camera_name_default);
	tcase_add_test(w, camcal_written_exactly);
	tcase_add_test(rt, camcal_opencv_camcal);
	tcase_add_test(rt, camcal_ros_camcal);
	tcase_add_test(rt, camcal_rewrite_same_bytes);
	tcase_add_test(rt, opencv_ros_rewrite_same_bytes);
	tcase_add_test(rt, mirrored_is_written);
	tcase_add_test(rt, none_is_five_zeros);
	tcase_add_test(no, refuse_skew);
	tcase_add_test(no, refuse_fp);
	tcase_add_test(no, ros_needs_image_size);
	tcase_add_test(no, affine_camera);
	tcase_add_test(rd, read_opencv_native);
	tcase_add_test(rd, read_ros_native);
	tcase_add_test(rd, read_opencv_skewed_K);
	tcase_add_test(rd, read_sample_truth);
	tcase_add_test(rd, read_opencv_fisheye);
	tcase_add_test(rd, opencv_counts);
	tcase_add_loop_test(rt, lens_round_trips, 0,
	                    (int)(sizeof lenses / sizeof lenses[0]));
	tcase_add_loop_test(w, lens_opencv_layout, 0,
	                    (int)(sizeof lenses / sizeof lenses[0]));
	tcase_add_test(rt, opencv_fisheye_skew);
	tcase_add_test(w, kalibr_written_exactly);
	tcase_add_test(rt, kalibr_round_trips);
	tcase_add_test(no, kalibr_refusals);
	tcase_add_test(no, kalibr_options);
	tcase_add_test(rd, load_missing_file);
	tcase_add_test(rd, long_camera_name_warns);
	tcase_add_test(rd, negative_zero);
	tcase_add_test(rd, partial_results_untouched);
	tcase_add_test(bd, truncated_files);
	tcase_add_loop_test(bd, malformed, 0, (int)(sizeof bad / sizeof bad[0]));
	tcase_add_test(bd, hostile_inputs);
	tcase_set_timeout(rt, 60);
	tcase_set_timeout(bd, 60);
	suite_add_tcase(s, w);
	suite_add_tcase(s, rt);
	suite_add_tcase(s, no);
	suite_add_tcase(s, rd);
	suite_add_tcase(s, bd);
	return s;
}

SUITE_MAIN(yaml_suite)
