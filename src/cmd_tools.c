/*
 * cmd_tools.c - placeholder for the camera-file commands (in progress).
 */
#include "cli.h"
#include "cmd.h"

static int todo(const char *name)
{
	cli_msg("%s: not implemented yet", name);
	return EXIT_FAIL;
}

int cmd_project(int argc, char **argv) { (void)argc; return todo(argv[0]); }
int cmd_decompose(int argc, char **argv) { (void)argc; return todo(argv[0]); }

void cmd_usage(const char *usage, FILE *f)
{
	fprintf(f, "usage:\n%s", usage);
}
