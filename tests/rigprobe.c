/*
 * rigprobe.c - the rig files for tests/interop_opencv.sh (public API
 * only).
 *
 *   rigprobe write FILE   write a rectified stereo pair to FILE in the
 *                         OpenCV layout, and print what it holds
 *   rigprobe read FILE    read the rig in FILE, and print what it holds
 *
 * What it holds is printed as "KEY v1 v2 ..." lines (row-major, %.17g):
 * M1 D1 M2 D2 R T, and R1 R2 P1 P2 Q E F when rectified.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camcal.h"

static void put(const char *key, const double *v, int n)
{
	printf("%s", key);
	for (int i = 0; i < n; i++)
		printf(" %.17g", v[i]);
	printf("\n");
}

static void print_rig(const cc_rig *r)
{
	for (int k = 0; k < 2; k++) {
		const cc_camera *c = &r->cams[k].cam;
		double K[3][3], d[CC_DIST_MAXK] = { 0 };
		int n = cc_dist_count(&c->dist);
		cc_camera_K(&c->in, K);
		memcpy(d, c->dist.k, sizeof d);
		put(k ? "M2" : "M1", &K[0][0], 9);
		put(k ? "D2" : "D1", d, n < 5 ? 5 : n);
	}
	put("R", &r->cams[1].cam.R[0][0], 9);
	put("T", r->cams[1].cam.t, 3);
	if (!r->rectified)
		return;
	put("R1", &r->rect.R1[0][0], 9);
	put("R2", &r->rect.R2[0][0], 9);
	put("P1", &r->rect.P1[0][0], 12);
	put("P2", &r->rect.P2[0][0], 12);
	put("Q", &r->rect.Q[0][0], 16);
	put("E", &r->rect.E[0][0], 9);
	put("F", &r->rect.F[0][0], 9);
}

/* A pair of brown cameras 0.12 apart, a little turned, "rectified" by
   numbers of the right shapes (OpenCV only reads them). */
static void make(cc_rig *r)
{
	static const double w[3] = { 0.0123, -0.0311, 0.0071 };
	static const double k[2][5] = { { -0.281, 0.0912, 0.00113, -0.00042,
	                                  0.0171 },
	                                { -0.2733, 0.0874, -0.0007, 0.00031,
	                                  0 } };

	memset(r, 0, sizeof *r);
	r->ncams = 2;
	for (int c = 0; c < 2; c++) {
		cc_rig_camera *rc = &r->cams[c];
		snprintf(rc->name, sizeof rc->name, c ? "right" : "left");
		rc->cam.in.alpha = 812.3456789012345 + 3.1 * c;
		rc->cam.in.beta = 809.8765432109876 - 1.7 * c;
		rc->cam.in.theta_deg = 90;
		rc->cam.in.x0 = 319.12345678901 + c;
		rc->cam.in.y0 = 241.98765432109 - c;
		rc->cam.dist.model = CC_DIST_BROWN;
		rc->cam.dist.nrad = 3;
		rc->cam.dist.tangential = 1;
		memcpy(rc->cam.dist.k, k[c], sizeof k[c]);
		rc->cam.width = 640, rc->cam.height = 480;
		for (int i = 0; i < CC_P_COUNT; i++)
			rc->sigma[i] = -1;
	}
	for (int i = 0; i < 3; i++)
		r->cams[0].cam.R[i][i] = 1;
	cc_rodrigues(w, r->cams[1].cam.R);
	r->cams[1].cam.t[0] = -0.1203456789;
	r->cams[1].cam.t[1] = 0.00123456789;
	r->cams[1].cam.t[2] = -0.000987654321;
	r->cams[1].baseline = 0.1203524;
	r->rectified = 1;
	cc_rodrigues((double[3]){ 0.001, 0.0151, -0.0033 }, r->rect.R1);
	cc_rodrigues((double[3]){ -0.011, 0.0162, 0.0041 }, r->rect.R2);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 4; j++) {
			r->rect.P1[i][j] = i == j ? 760.123456789 : 0;
			r->rect.P2[i][j] = r->rect.P1[i][j];
		}
	r->rect.P1[2][2] = r->rect.P2[2][2] = 1;
	r->rect.P1[0][2] = r->rect.P2[0][2] = 301.3141592653;
	r->rect.P1[1][2] = r->rect.P2[1][2] = 243.2718281828;
	r->rect.P2[0][3] = -760.123456789 * 0.1203524;
	for (int i = 0; i < 16; i++)
		(&r->rect.Q[0][0])[i] = (i * 7 % 5 - 2) * 0.1234567890123;
	for (int i = 0; i < 9; i++) {
		(&r->rect.E[0][0])[i] = (i * 5 % 7 - 3) * 0.0314159265358;
		(&r->rect.F[0][0])[i] = (i * 3 % 4 - 1.5) * 1.2345678e-6;
	}
	r->rect.F[2][2] = 1;
	r->rect.width = 640, r->rect.height = 480;
	r->final.rms = 0.1987654321;
}

int main(int argc, char **argv)
{
	static cc_rig r;
	cc_error err;
	cc_status s;
	FILE *f;

	memset(&err, 0, sizeof err);
	if (argc != 3 || (strcmp(argv[1], "write") && strcmp(argv[1], "read"))) {
		fprintf(stderr, "usage: rigprobe write|read FILE\n");
		return 2;
	}
	if (strcmp(argv[1], "read") == 0) {
		if ((s = cc_rig_load(argv[2], &r, NULL, &err)) != CC_OK) {
			fprintf(stderr, "rigprobe: %s:%ld: %s\n", err.where, err.line,
			        err.msg);
			return 1;
		}
		print_rig(&r);
		return 0;
	}
	make(&r);
	if ((f = fopen(argv[2], "w")) == NULL) {
		perror(argv[2]);
		return 1;
	}
	s = cc_rig_write(f, &r, CC_FMT_OPENCV, 0, &err);
	if (fclose(f) != 0 || s != CC_OK) {
		fprintf(stderr, "rigprobe: %s\n", err.msg);
		return 1;
	}
	print_rig(&r);
	return 0;
}
