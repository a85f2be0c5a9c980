/*
 * cmd_camera.c - `camcal convert` and `camcal info` (in progress).
 */
#include "cli.h"
#include "cmd.h"

int cmd_convert(int argc, char **argv)
{
	(void)argc;
	cli_msg("%s: not implemented yet", argv[0]);
	return EXIT_FAIL;
}

int cmd_info(int argc, char **argv)
{
	(void)argc;
	cli_msg("%s: not implemented yet", argv[0]);
	return EXIT_FAIL;
}
