/*
 * test_api.c - the promises of the public header: every function that can
 * fail fills the caller's error record, the error record survives being
 * quoted in itself, the solver refuses a structure it cannot use, and the
 * one option policy (cc_calib_check).
 */
#include <check.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "suite_main.h"

/* An error record that has not been written to: msg empty. */
static cc_error fresh(void)
{
	cc_error e;

	memset(&e, 0, sizeof e);
	return e;
}

START_TEST(invalid_arguments_fill_the_record)
{
	cc_calib_opts o = cc_calib_default_opts();
	cc_dlt_result d;
	cc_points pts = { 0 };
	cc_calib *c = malloc(sizeof *c);
	cc_view_data v = { NULL, 0 };
	cc_affine a;
	cc_error e;

	ck_assert_ptr_nonnull(c);
	e = fresh();
	ck_assert_int_eq(cc_dlt(NULL, 8, 0, &d, &e), CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	e = fresh();
	ck_assert_int_eq(cc_points_read(NULL, "x", &pts, &e), CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	e = fresh();
	ck_assert_int_eq(cc_table_read(stdin, "x", 99, NULL, NULL, NULL, &e),
	                 CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	e = fresh();
	ck_assert_int_eq(cc_calibrate(NULL, 8, &o, c, &e), CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	e = fresh();
	ck_assert_int_eq(cc_calibrate_joint(&v, 0, &o, c, NULL, &e),
	                 CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	e = fresh();
	ck_assert_int_eq(cc_affine_fit(NULL, 8, &a, &e), CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	e = fresh();
	ck_assert_int_eq(cc_camera_read(NULL, "x", c, NULL, &e), CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	e = fresh();
	ck_assert_int_eq(cc_camera_write(stdout, c, (cc_format)7, NULL, &e),
	                 CC_ERR_INVAL);
	ck_assert_str_ne(e.msg, "");
	free(c);
}
END_TEST

/*
 * A camcal file whose affine_matrix has rank 1: the reader quotes the
 * decomposition's message inside its own, which lives in the same record.
 * The message must read once, whole: no garbled repetition.
 */
START_TEST(error_quoting_itself)
{
	static const char doc[] =
	        "camcal: 1\nmodel: affine\n"
	        "affine_matrix: [[1, 2, 3, 4], [2, 4, 6, 8]]\n";
	FILE *f = fmemopen((void *)doc, sizeof doc - 1, "r");
	cc_calib *c = malloc(sizeof *c);
	cc_error e = fresh();
	const char *inner = "the affine matrix A has rank below 2";
	const char *p;

	ck_assert_ptr_nonnull(f);
	ck_assert_int_eq(cc_camera_read(f, "rank1.yaml", c, NULL, &e),
	                 CC_ERR_FORMAT);
	fclose(f);
	free(c);
	ck_assert_msg(strncmp(e.msg, "'affine_matrix' is not an affine camera: ",
	                      41) == 0, "message: %s", e.msg);
	p = strstr(e.msg, inner);
	ck_assert_msg(p != NULL, "message: %s", e.msg);
	ck_assert_msg(strstr(p + 1, inner) == NULL, "repeated: %s", e.msg);
	ck_assert_msg(strstr(e.msg, "'affine_matrix' is not an affine camera: "
	                            "'affine_matrix'") == NULL,
	              "garbled: %s", e.msg);
	ck_assert_str_eq(e.where, "rank1.yaml");
}
END_TEST

/* A trivial normal-form problem for the structure checks. */
static int zero_normal(const double *p, double *sse, double *JtJ, double *Jtr,
                       void *ctx)
{
	(void)p, (void)JtJ, (void)Jtr, (void)ctx;
	*sse = 0;
	return 0;
}

START_TEST(lm_refuses_bad_arrows)
{
	double p[14] = { 0 };
	cc_lm_info info;
	cc_lm_problem pb = { 14, 100, NULL, zero_normal, NULL, 5, 6 };

	/* 14 - 5 = 9 is not a whole number of blocks of 6 */
	ck_assert_int_eq(cc_lm_worksize(&pb), 0);
	ck_assert_int_eq(cc_lm_solve(&pb, p, NULL, NULL, NULL, &info),
	                 CC_ERR_INVAL);
	pb.arrow_shared = -1, pb.arrow_block = 5;
	ck_assert_int_eq(cc_lm_solve(&pb, p, NULL, NULL, NULL, &info),
	                 CC_ERR_INVAL);
	pb.arrow_shared = 14, pb.arrow_block = 0;
	ck_assert_int_eq(cc_lm_solve(&pb, p, NULL, NULL, NULL, &info),
	                 CC_ERR_INVAL);
	/* 14 = 2 + 2 blocks of 6: fine (the problem is solved at once) */
	pb.arrow_shared = 2, pb.arrow_block = 6;
	ck_assert_int_gt(cc_lm_worksize(&pb), 0);
	ck_assert_int_eq(cc_lm_solve(&pb, p, NULL, NULL, NULL, &info), CC_OK);
	ck_assert_int_eq(info.reason, CC_LM_ZERO_RESIDUAL);
}
END_TEST

/* The option policy: each refusal with its reason, and the defaults pass. */
START_TEST(option_policy)
{
	cc_calib_opts o = cc_calib_default_opts();
	cc_error e = fresh();

	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_OK);
	ck_assert_int_eq(cc_calib_check(&o, 3, &e), CC_OK);
	o.tangential = 1;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	ck_assert_ptr_nonnull(strstr(e.msg, "brown"));
	o = cc_calib_default_opts();
	o.nrad = 4;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	/* the lens models' options: each term must belong to the model */
	cc_calib_opts_dist(&o, CC_DIST_FISHEYE);
	ck_assert_int_eq(o.nrad, 4);
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_OK);
	o.tangential = 1;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	o.tangential = 0, o.dist_flags = CC_DIST_TILT;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	o.dist_flags = 0, o.dist_fix = 1u << 4; /* fisheye has no slot 4 */
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	o.nrad = 2, o.dist_fix = 1u << 2; /* k3 is not refined: fixing it */
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	ck_assert_ptr_nonnull(strstr(e.msg, "k3 changes nothing"));
	o.nrad = 3;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_OK);
	o.nrad = 4, o.dist_fix = 0;
	o.dist_fix = 0, o.nonlinear = 0; /* a fisheye breaks the DLT */
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	ck_assert_ptr_nonnull(strstr(e.msg, "DLT"));
	o.nonlinear = 1;
	cc_calib_opts_dist(&o, CC_DIST_RATIONAL);
	ck_assert(o.nrad == 3 && o.tangential == 1);
	ck_assert_int_ge(o.lm.max_iter, 1000);
	o.dist_flags = CC_DIST_THIN_PRISM | CC_DIST_TILT;
	o.dist_fix = 1u << 13;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_OK);
	o.nrad = 4;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	o = cc_calib_default_opts();
	o.affine = 1, o.reject = 3;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_ERR_INVAL);
	o.reject = 0;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_OK);
	ck_assert_int_eq(cc_calib_check(&o, 2, &e), CC_ERR_INVAL);
	o = cc_calib_default_opts();
	o.ransac = 1;
	ck_assert_int_eq(cc_calib_check(&o, 0, &e), CC_OK);
	ck_assert_int_eq(cc_calib_check(&o, 2, &e), CC_ERR_INVAL);
	o = cc_calib_default_opts();
	o.nonlinear = 0;
	ck_assert_int_eq(cc_calib_check(&o, 2, &e), CC_ERR_INVAL);
	/* library messages describe the problem; options are the CLI's */
	ck_assert_ptr_null(strstr(e.msg, "--"));
}
END_TEST

/* A coplanar rig is classified, so that a front end can advise. */
START_TEST(coplanar_is_classified)
{
	cc_corr pts[16];
	cc_dlt_result d;
	cc_error e = fresh();

	for (int i = 0; i < 16; i++) {
		pts[i].X = i % 4, pts[i].Y = i / 4, pts[i].Z = 0;
		pts[i].x = 100 + 10 * (i % 4) + i / 4;
		pts[i].y = 200 + 10 * (i / 4);
	}
	ck_assert_int_eq(cc_dlt(pts, 16, 0, &d, &e), CC_ERR_DEGENERATE);
	ck_assert_int_eq(e.why, CC_WHY_COPLANAR);
	ck_assert_ptr_null(strstr(e.msg, "--"));
	e = fresh();
	pts[5].Z = 1;
	pts[9].Z = -0.5;
	(void)cc_dlt(pts, 16, 0, &d, &e);
	ck_assert_int_eq(e.why, CC_WHY_NONE);
}
END_TEST

static Suite *api_suite(void)
{
	Suite *s = suite_create("api");
	TCase *t = tcase_create("api");

	tcase_add_test(t, invalid_arguments_fill_the_record);
	tcase_add_test(t, error_quoting_itself);
	tcase_add_test(t, lm_refuses_bad_arrows);
	tcase_add_test(t, option_policy);
	tcase_add_test(t, coplanar_is_classified);
	suite_add_tcase(s, t);
	return s;
}

SUITE_MAIN(api_suite)
