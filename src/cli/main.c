/*
 * main.c - the camcal command: dispatch to the subcommands.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "output.h"
#include "cmd.h"

static const cmd_def commands[] = {
	{ "calibrate", cmd_calibrate, CMD_CALIBRATE_USAGE,
	  CMD_CALIBRATE_OPTIONS },
	{ "project", cmd_project, CMD_PROJECT_USAGE, CMD_PROJECT_OPTIONS },
	{ "unproject", cmd_unproject, CMD_UNPROJECT_USAGE,
	  CMD_UNPROJECT_OPTIONS },
	{ "decompose", cmd_decompose, CMD_DECOMPOSE_USAGE, NULL },
	{ "convert", cmd_convert, CMD_CONVERT_USAGE, NULL },
	{ "info", cmd_info, CMD_INFO_USAGE, CMD_INFO_OPTIONS },
	{ "diff", cmd_diff, CMD_DIFF_USAGE, CMD_DIFF_OPTIONS },
	{ "board", cmd_board, CMD_BOARD_USAGE, NULL },
};
enum { NCMD = sizeof commands / sizeof commands[0] };

static const cmd_def *find(const char *name)
{
	for (int i = 0; i < NCMD; i++)
		if (strcmp(commands[i].name, name) == 0)
			return &commands[i];
	return NULL;
}

static void usage_all(FILE *f)
{
	fprintf(f, "usage:\n");
	for (int i = 0; i < NCMD; i++)
		fprintf(f, "%s", commands[i].usage);
	fprintf(f, "       camcal help [COMMAND]\n"
	           "       camcal --version\n");
}

static int help(int argc, char **argv)
{
	const cmd_def *c;

	if (argc < 2) {
		usage_all(stdout);
		return cmd_flush();
	}
	if (strcmp(argv[1], "help") == 0)
		return cmd_help("       camcal help [COMMAND]\n",
		                "Print the usage of every command, or of COMMAND "
		                "with its options.\n");
	c = find(argv[1]);
	if (c == NULL) {
		cli_msg("no such command: %s", argv[1]);
		usage_all(stderr);
		return EXIT_USAGE;
	}
	return cmd_help(c->usage, c->options);
}

int main(int argc, char **argv)
{
	const cmd_def *c;

	cli_std_guard();
	cli_out_signals(); /* SIGXFSZ too: a filter's write then fails */
	if (argc < 2) {
		usage_all(stderr);
		return EXIT_USAGE;
	}
	if (strcmp(argv[1], "help") == 0 || strcmp(argv[1], "--help") == 0 ||
	    strcmp(argv[1], "-h") == 0)
		return help(argc - 1, argv + 1);
	if (strcmp(argv[1], "--version") == 0) {
		printf("camcal %s\n", CAMCAL_VERSION);
		return cmd_flush();
	}
	c = find(argv[1]);
	if (c == NULL) {
		cli_msg("no such command: %s", argv[1]);
		usage_all(stderr);
		return EXIT_USAGE;
	}
	{
		/* getopt names the program by argv[0]: "camcal calibrate" */
		char prog[64];
		snprintf(prog, sizeof prog, "camcal %s", c->name);
		argv[1] = prog;
		return c->fn(argc - 1, argv + 1);
	}
}
