/*
 * riggen.c - synthetic views of a rig for tests/rig.sh (public API only):
 *   riggen DIR NCAMS NINST NOISE SEED [MISS]
 * writes DIR/NAME-II.txt (X Y Z x y, %.17g), the views of a 9 x 6 board
 * of 25 mm squares seen at NINST instants by NCAMS (2 or 3) brown cameras
 * (left, right 120 mm to the right, top), with Gaussian pixel noise of
 * NOISE px; with MISS, camera k > 0 misses the instants i with
 * i % NCAMS == k - 1 (no file).  DIR/truth.txt lists each camera: name
 * fx fy cx cy k1 k2 tx ty tz (its frame from the left camera's).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camcal.h"

static uint64_t state;

static double uniform(void)
{
	state = state * 6364136223846793005ull + 1442695040888963407ull;
	return ((double)(state >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(void)
{
	return sqrt(-2 * log(uniform())) * cos(2 * 3.14159265358979323846 *
	                                       uniform());
}

static void camera(cc_camera *c, double f, double cx, double k1, double k2,
                   double rx, double ry, double rz, double tx, double ty,
                   double tz)
{
	double w[3] = { rx, ry, rz };

	c->in.alpha = f, c->in.beta = f * 1.001, c->in.theta_deg = 90;
	c->in.x0 = cx, c->in.y0 = 242;
	c->dist.model = CC_DIST_BROWN;
	c->dist.nrad = 2;
	c->dist.k[0] = k1, c->dist.k[1] = k2;
	cc_rodrigues(w, c->R);
	c->t[0] = tx, c->t[1] = ty, c->t[2] = tz;
	c->width = 640, c->height = 480;
}

int main(int argc, char **argv)
{
	static const char *const names[3] = { "left", "right", "top" };
	cc_camera cam[3];
	int ncams, ninst, miss;
	double noise;
	char path[4096];
	FILE *f;

	if (argc < 6 || (ncams = atoi(argv[2])) < 2 || ncams > 3 ||
	    (ninst = atoi(argv[3])) < 1 || ninst > 99) {
		fprintf(stderr, "usage: riggen DIR NCAMS NINST NOISE SEED [MISS]\n");
		return 2;
	}
	noise = atof(argv[4]);
	state = strtoull(argv[5], NULL, 10);
	miss = argc > 6;
	memset(cam, 0, sizeof cam);
	camera(&cam[0], 600, 321, -0.21, 0.06, 0, 0, 0, 0, 0, 0);
	camera(&cam[1], 640, 317, -0.18, 0.04, 0.01, -0.05, 0.004, -120, 1.5,
	       2);
	camera(&cam[2], 580, 324, -0.25, 0.08, 0.07, 0.02, -0.01, -60, -90, 4);
	snprintf(path, sizeof path, "%s/truth.txt", argv[1]);
	if ((f = fopen(path, "w")) == NULL)
		return 1;
	for (int c = 0; c < ncams; c++)
		fprintf(f, "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g "
		        "%.17g\n", names[c], cam[c].in.alpha, cam[c].in.beta,
		        cam[c].in.x0, cam[c].in.y0, cam[c].dist.k[0],
		        cam[c].dist.k[1], cam[c].t[0], cam[c].t[1], cam[c].t[2]);
	fclose(f);
	for (int i = 0; i < ninst; i++) {
		double w[3] = { 0.9 * uniform() - 0.45, 0.9 * uniform() - 0.45,
		                0.5 * uniform() - 0.25 }, R[3][3], t[3];
		double ctr[3] = { 100, 62.5, 0 };
		cc_rodrigues(w, R);
		t[0] = 30 + 60 * uniform(), t[1] = -30 + 80 * uniform();
		t[2] = 420 + 180 * uniform();
		for (int k = 0; k < 3; k++)
			t[k] -= R[k][0] * ctr[0] + R[k][1] * ctr[1];
		for (int c = 0; c < ncams; c++) {
			cc_camera v = cam[c];
			if (miss && c > 0 && i % ncams == c - 1)
				continue;
			for (int a = 0; a < 3; a++) {
				for (int b = 0; b < 3; b++)
					v.R[a][b] = cam[c].R[a][0] * R[0][b] +
					            cam[c].R[a][1] * R[1][b] +
					            cam[c].R[a][2] * R[2][b];
				v.t[a] = cam[c].R[a][0] * t[0] + cam[c].R[a][1] * t[1] +
				         cam[c].R[a][2] * t[2] + cam[c].t[a];
			}
			snprintf(path, sizeof path, "%s/%s-%02d.txt", argv[1],
			         names[c], i + 1);
			if ((f = fopen(path, "w")) == NULL)
				return 1;
			for (int k = 0; k < 54; k++) {
				double P[3] = { 25.0 * (k % 9), 25.0 * (k / 9), 0 }, p[2];
				if (cc_project(&v, P, p) != CC_OK)
					return 1;
				fprintf(f, "%.17g %.17g 0 %.17g %.17g\n", P[0], P[1],
				        p[0] + noise * gauss(), p[1] + noise * gauss());
			}
			if (fclose(f) != 0)
				return 1;
		}
	}
	return 0;
}
