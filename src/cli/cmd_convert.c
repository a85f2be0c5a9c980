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

enum { O_FORMAT = 256 };

static const struct option convert_opts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "output", required_argument, NULL, 'o' },
	{ "format", required_argument, NULL, O_FORMAT },
	{ NULL, 0, NULL, 0 }
};

static int convert(const char *path, cc_format fmt, const char *output)
{
	cc_calib *c = cli_load_camera(path, NULL);
	cli_out out;
	cc_error err;
	cc_status s;
	int rc = EXIT_FAIL;

	if (c == NULL)
		return EXIT_FAIL;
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
	const char *output = NULL;
	cc_format fmt = CC_FMT_CAMCAL;
	int c, have_fmt = 0;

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
	return convert(argv[optind], fmt, output);
}

