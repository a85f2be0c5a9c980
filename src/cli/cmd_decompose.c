/*
 * cmd_decompose.c - `camcal decompose`: a 3x4 matrix to K, R, t.
 */
#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd.h"
#include "output.h"

typedef struct {
	double v[12];
	int n;
	const char *name;
} matrix_ctx;

static cc_status matrix_row(const double *v, int k, long line, void *ctx,
                            cc_error *err)
{
	matrix_ctx *m = ctx;

	if (m->n + k > 12)
		return cli_fail(err, CC_ERR_PARSE, m->name, line,
		               "more than 12 numbers (a 3x4 matrix, row-major)");
	memcpy(m->v + m->n, v, (size_t)k * sizeof *v);
	m->n += k;
	return CC_OK;
}

/* Read 12 numbers, in any arrangement of lines, from path. */
static cc_status read_matrix(const char *path, double M[3][4], cc_error *err)
{
	matrix_ctx m = { { 0 }, 0, strcmp(path, "-") == 0 ? "<stdin>" : path };
	FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
	cc_status s;

	if (f == NULL)
		return cli_fail(err, CC_ERR_IO, path, 0, "%s", strerror(errno));
	s = cc_table_read(f, m.name, 0, NULL, matrix_row, &m, err);
	if (f != stdin)
		fclose(f);
	if (s == CC_OK && m.n != 12)
		s = cli_fail(err, CC_ERR_PARSE, m.name, 0,
		            "%d numbers: a 3x4 matrix needs 12 (row-major)", m.n);
	for (int i = 0; s == CC_OK && i < 12; i++)
		M[i / 4][i % 4] = m.v[i];
	return s;
}

int cmd_decompose(int argc, char **argv)
{
	const char *output = NULL, *in;
	double M[3][4];
	cc_calib *c;
	cc_error err;
	cc_status s;
	cli_out out;
	int rc = cmd_small_opts(argc, argv, CMD_DECOMPOSE_USAGE, 1, &output);

	if (rc >= 0)
		return rc;
	if (argc - optind > 1) {
		cmd_usage(CMD_DECOMPOSE_USAGE, stderr);
		return EXIT_USAGE;
	}
	in = argc - optind == 1 ? argv[optind] : "-";
	{
		const char *const names[1] = { "-o" };
		const char *outs[1] = { output ? output : "-" };
		if ((rc = cli_out_paths(outs, names, 1, &in, 1)) != 0)
			return rc;
	}
	c = calloc(1, sizeof *c);
	if (c == NULL) {
		cli_msg("out of memory");
		return EXIT_FAIL;
	}
	memset(&err, 0, sizeof err);
	s = read_matrix(in, M, &err);
	if (s == CC_OK)
		s = cc_decompose(M, NULL, 0, &c->cam, &c->diag, &err);
	rc = EXIT_FAIL;
	if (s != CC_OK) {
		cli_error(&err, s, in);
	} else if (cli_out_open(&out, output) == 0) {
		cli_warnings(&err);
		if (c->cam.mirrored)
			cli_msg("warning: the pixel frame is mirrored relative "
			        "to the world: beta is negative");
		c->has_pose = 1;
		for (int i = 0; i < CC_P_COUNT; i++)
			c->sigma[i] = -1;
		s = cc_camera_write(out.f, c, CC_FMT_CAMCAL, NULL, &err);
		if (s != CC_OK) {
			cli_out_abort(&out);
			cli_error(&err, s, output);
		} else if (cli_out_commit(&out) == 0) {
			rc = EXIT_OK;
		}
	}
	free(c);
	return rc;
}
