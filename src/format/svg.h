/*
 * svg.h - what the SVG pictures share (svg.c, svg_map.c): the page
 * layout of an image-pixel region and its axes.  Internal.
 */
#ifndef CCI_SVG_H
#define CCI_SVG_H

#include <stdio.h>

#include "camcal.h"

#define SVG_W       900.0 /* picture width, user units (= CSS px) */
#define SVG_LEFT    72.0  /* room for the y tick labels */
#define SVG_RIGHT   20.0
#define SVG_TOP     62.0  /* two title lines */
#define SVG_BOTTOM  78.0  /* x tick labels, axis name, legend */
#define SVG_MAXPH   900.0 /* tallest plot area, for tall, narrow point sets */
#define SVG_MAXDRAW 20000 /* points drawn at most: bounds the file size */
#define SVG_FAR     1e6   /* magnified vectors are cut to this length */
#define SVG_TARGET  0.025 /* mean magnified residual / frame diagonal */

typedef struct { double x0, y0, x1, y1; } svg_box;

typedef struct {
	svg_box ext;   /* image-pixel region shown in the plot area */
	svg_box frame; /* the image, or the points' box when its size is unknown */
	int known;     /* the image size is known */
	int flip;      /* pixel y points up (mirrored camera) */
	double s;      /* output units per image pixel, both axes */
	double pw, ph; /* plot area size, output units */
	double H;      /* picture height */
	int panel;     /* -1: a picture of its own; else its index in a stack */
	double yoff;   /* a panel's place in the stack */
} svg_map;

/* Output coordinates of image pixel coordinates. */
double cci_svg_x(const svg_map *m, double x);
double cci_svg_y(const svg_map *m, double y);
/* The region, scale and picture size for cam's image and the points;
   CC_ERR_INVAL when coordinates overflow. */
cc_status cci_svg_layout(const cc_camera *cam, const cc_corr *pts,
                         size_t n, svg_map *m, cc_error *err);
/* Grey surroundings, the image white. */
void cci_svg_frame(FILE *f, const svg_map *m);
/* The axis box, its ticks and the axis names. */
void cci_svg_axes(FILE *f, const svg_map *m);

#endif
