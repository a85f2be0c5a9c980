/*
 * camfile.c - camera files: the format names and the dispatch to the
 * writer and reader of each format.
 */
#include <string.h>

#include "internal.h"

cc_status cc_format_parse(const char *s, cc_format *fmt)
{
	if (s == NULL)
		return CC_ERR_INVAL;
	if (strcmp(s, "camcal") == 0)
		*fmt = CC_FMT_CAMCAL;
	else if (strcmp(s, "opencv") == 0)
		*fmt = CC_FMT_OPENCV;
	else if (strcmp(s, "ros") == 0)
		*fmt = CC_FMT_ROS;
	else
		return CC_ERR_INVAL;
	return CC_OK;
}

const char *cc_format_name(cc_format fmt)
{
	switch (fmt) {
	case CC_FMT_CAMCAL: return "camcal";
	case CC_FMT_OPENCV: return "opencv";
	case CC_FMT_ROS: return "ros";
	}
	return "unknown";
}

cc_status cc_camera_write(FILE *f, const cc_calib *c, cc_format fmt,
                          const char *camera_name, cc_error *err)
{
	(void)camera_name;
	if (fmt == CC_FMT_CAMCAL)
		return cc_yaml_write_camcal(f, c, err);
	return cc_fail(err, CC_ERR_UNSUPPORTED, NULL, 0,
	               "the %s format is not available yet",
	               cc_format_name(fmt));
}
