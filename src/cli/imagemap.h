/*
 * imagemap.h - figures over an image grid for `info --sigma-map` and
 * `diff` (imagemap.c, cmd_diff.c).
 */
#ifndef CLI_IMAGEMAP_H
#define CLI_IMAGEMAP_H

#include <stdio.h>

#include "camcal.h"

typedef struct {
	int grid;      /* n x n nodes, n >= 2 */
	double depth;  /* of the camera-frame points, > 0 */
} map_opts;

/* The default grid: 16 x 16 nodes, corners and edges included. */
enum { MAP_GRID = 16, MAP_GRID_MAX = 200 };

/*
 * The camera-frame point X at depth z (a fisheye ray at or past 90
 * degrees: at distance z) whose pixel through cam is (u, v); 0, or -1
 * where the lens model has no ray.
 */
int map_ray(const cc_camera *cam, double u, double v, double z, double X[3]);
/*
 * The depth a map uses when none is given: the world origin's (t3) of a
 * camera with a pose, the mean over a joint calibration's views; 1 for a
 * camera without a pose, whose map does not depend on it.
 */
double map_default_depth(const cc_calib *c);

/* The correlation of a 1-sigma ellipse S (xx, xy, yy) with sx, sy the
   roots of its diagonal: in [-1, 1], 0 when either is 0. */
double map_rho(const double S[3], double sx, double sy);
/*
 * The 1-sigma map: a table on `table` (two comment lines, then u v sigma
 * sx sy rho per node, row after row) and the major semi-axes in val
 * (grid^2 entries, NAN where a node has none).  0, or -1 on a write
 * error.  c must have a covariance.
 */
int map_sigma(const cc_calib *c, const map_opts *mo, FILE *table,
              double *val);

#endif
