/*
 * svg.c - residual plot (in progress).
 */
#include "internal.h"

cc_status cc_svg_write(FILE *f, const cc_camera *cam, const cc_corr *pts,
                       size_t n, cc_error *err)
{
	(void)f, (void)cam, (void)pts, (void)n;
	return cc_fail(err, CC_ERR_UNSUPPORTED, NULL, 0, "no SVG plot yet");
}
