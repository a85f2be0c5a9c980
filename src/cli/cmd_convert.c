/*
 * cmd_convert.c - `camcal convert`: a camera file from one layout to
 * another.
 */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd.h"
#include "output.h"

enum { O_FORMAT = 256, O_SIZE, O_CAMERA };

static const struct option convert_opts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "output", required_argument, NULL, 'o' },
	{ "format", required_argument, NULL, O_FORMAT },
	{ "image-size", required_argument, NULL, O_SIZE },
	{ "camera", required_argument, NULL, O_CAMERA },
	{ NULL, 0, NULL, 0 }
};

/*
 * The image size a file lacks (ROS and Kalibr need it); one that differs
 * from the file's is refused: the intrinsics belong to the file's size.
 */
static int set_size(cc_calib *c, const char *path, const int size[2])
{
	cc_camera *cam = &c->cam;

	if (size[0] == 0)
		return 0;
	if (cam->width > 0 &&
	    (cam->width != size[0] || cam->height != size[1])) {
		cli_msg("%s: the camera is for %dx%d images, not --image-size "
		        "%dx%d", cli_display_name(path), cam->width, cam->height,
		        size[0], size[1]);
		return -1;
	}
	cam->width = size[0], cam->height = size[1];
	return 0;
}

/*
 * Rig r in layout fmt (camera k for ROS) to output: the exit status.  A
 * refusal is about the rig (name the input), a write error about the
 * output.
 */
static int write_rig(const cc_rig *r, cc_format fmt, int k, const char *path,
                     const char *output)
{
	cli_out out;
	cc_error err;
	cc_status s;

	if (cli_out_open(&out, output) != 0)
		return EXIT_FAIL;
	memset(&err, 0, sizeof err);
	cli_rig_units(fmt, r);
	if ((s = cc_rig_write(out.f, r, fmt, k, &err)) != CC_OK) {
		cli_out_abort(&out);
		cli_error(&err, s, s == CC_ERR_IO ? (output ? output : "<stdout>")
		                                  : cli_display_name(path));
		return EXIT_FAIL;
	}
	return cli_out_commit(&out) == 0 ? EXIT_OK : EXIT_FAIL;
}

/* A rig's file, whole, into another rig layout. */
static int convert_rig(const cc_rig *r, const char *path, cc_format fmt,
                       const char *output, const int size[2])
{
	if (size[0] != 0) {
		cli_msg("--image-size does not apply to a rig: its cameras carry "
		        "their sizes");
		return EXIT_USAGE;
	}
	if (fmt == CC_FMT_ROS) {
		cli_msg("%s: ROS files are per camera: convert --camera NAME",
		        cli_display_name(path));
		return EXIT_FAIL;
	}
	return write_rig(r, fmt, 0, path, output);
}

/*
 * A rig's camera as its ROS camera_info, with the rig's rectification and
 * projection when it has them (the second camera's P with Tx = -fx B), as
 * calibrate --rig --format ros writes it.
 */
static int rig_camera_ros(const char *path, const char *camera,
                          const char *output)
{
	cc_rig *r = malloc(sizeof *r);
	cc_error err;
	cc_status s;
	int k, rc = EXIT_FAIL;

	if (r == NULL)
		return cli_msg("out of memory"), EXIT_FAIL;
	memset(&err, 0, sizeof err);
	if ((s = cc_rig_load(path, r, NULL, &err)) != CC_OK)
		cli_error(&err, s, cli_display_name(path));
	else if ((k = cc_rig_find(r, camera)) < 0)
		cli_msg("%s: no camera '%s' in the rig", cli_display_name(path),
		        camera);
	else
		rc = write_rig(r, CC_FMT_ROS, k, path, output);
	free(r);
	return rc;
}

static int convert(const char *path, const char *camera, cc_format fmt,
                   const char *output, const int size[2])
{
	cc_calib *c;
	cli_out out;
	cc_error err;
	cc_status s;
	int rc = EXIT_FAIL;

	if (camera != NULL && fmt == CC_FMT_ROS && size[0] == 0)
		return rig_camera_ros(path, camera, output);
	if (camera == NULL) {
		cc_rig *r;
		int any = cli_load_any(path, &r, &c, NULL);
		if (any == 1) {
			rc = convert_rig(r, path, fmt, output, size);
			free(r);
			return rc;
		}
		if (any < 0)
			return EXIT_FAIL;
	} else if ((c = cli_load_camera_named(path, camera, NULL)) == NULL) {
		return EXIT_FAIL;
	}
	if (set_size(c, path, size) != 0)
		goto done;
	memset(&err, 0, sizeof err);
	if (cli_out_open(&out, output) != 0)
		goto done;
	s = cc_camera_write(out.f, c, fmt, NULL, &err);
	if (err.why == CC_WHY_LAYOUT && !c->affine) {
		cli_hint(&err, "convert keeps the model: recalibrate with "
		         "--distortion brown --zero-skew");
		err.why = CC_WHY_NONE;
	}
	if (s != CC_OK) {
		cli_out_abort(&out);
		/* a refusal is about the camera (name the input), a write
		   error about the output */
		cli_error(&err, s, s == CC_ERR_IO ? (output ? output : "<stdout>")
		                                  : cli_display_name(path));
		goto done;
	}
	if (cli_out_commit(&out) == 0)
		rc = EXIT_OK;
done:
	cli_free_camera(c);
	return rc;
}

int cmd_convert(int argc, char **argv)
{
	const char *output = NULL, *camera = NULL;
	cc_format fmt = CC_FMT_CAMCAL;
	int c, have_fmt = 0, size[2] = { 0, 0 };
	double w, h;

	optind = 1;
	while ((c = getopt_long(argc, argv, "ho:", convert_opts, NULL)) != -1) {
		switch (c) {
		case 'h':
			return cmd_help(CMD_CONVERT_USAGE, NULL);
		case 'o':
			output = optarg;
			break;
		case O_FORMAT:
			if (cc_format_parse(optarg, &fmt) != CC_OK) {
				cli_msg("invalid argument for --format: '%s'", optarg);
				return cmd_usage_error(CMD_CONVERT_USAGE);
			}
			have_fmt = 1;
			break;
		case O_SIZE:
			if (cli_size(optarg, &w, &h, 1) != 0) {
				cli_msg("invalid argument for --image-size: '%s' "
				        "(WxH, whole pixels)", optarg);
				return cmd_usage_error(CMD_CONVERT_USAGE);
			}
			size[0] = (int)w, size[1] = (int)h;
			break;
		case O_CAMERA:
			if (optarg[0] == '\0') {
				cli_msg("--camera: an empty camera name");
				return cmd_usage_error(CMD_CONVERT_USAGE);
			}
			camera = optarg;
			break;
		default:
			return cmd_usage_error(CMD_CONVERT_USAGE);
		}
	}
	if (!have_fmt) {
		cli_msg("convert: --format is required");
		return cmd_usage_error(CMD_CONVERT_USAGE);
	}
	if (argc - optind != 1) {
		cli_msg("convert: one CAMERA file, please");
		return cmd_usage_error(CMD_CONVERT_USAGE);
	}
	{
		const char *const names[1] = { "-o" }, *outs[1] = { output };
		const char *const ins[1] = { argv[optind] };
		if (outs[0] == NULL)
			outs[0] = "-";
		if ((c = cli_out_paths(outs, names, 1, ins, 1)) != 0)
			return c;
	}
	return convert(argv[optind], camera, fmt, output, size);
}

