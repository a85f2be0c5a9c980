/*
 * cmd_tools.c - `camcal project` (3D points through a camera file) and
 * `camcal decompose` (a 3x4 matrix to K, R, t).
 */
#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd.h"
#include "internal.h"

void cmd_usage(const char *usage, FILE *f)
{
	fprintf(f, "usage:\n%s", usage);
}

int cmd_flush(void)
{
	if (fflush(stdout) != 0 || ferror(stdout)) {
		cli_msg("standard output: write error: %s", strerror(errno));
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

int cmd_help(const char *usage)
{
	cmd_usage(usage, stdout);
	return cmd_flush();
}

static const struct option help_only[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "output", required_argument, NULL, 'o' },
	{ NULL, 0, NULL, 0 }
};

/*
 * Options common to the small commands: -h and (when allowed) -o FILE.
 * Returns -1 to go on, or the exit status to leave with.
 */
static int small_opts(int argc, char **argv, const char *usage, int allow_o,
                      const char **out)
{
	int c;

	optind = 1;
	while ((c = getopt_long(argc, argv, allow_o ? "ho:" : "h", help_only,
	                        NULL)) != -1) {
		if (c == 'h') {
			return cmd_help(usage);
		}
		if (c == 'o' && allow_o) {
			*out = optarg;
			continue;
		}
		cmd_usage(usage, stderr);
		return EXIT_USAGE;
	}
	return -1;
}

typedef struct {
	const cc_calib *c;
	const cc_camera *cam;
	FILE *out;
	const char *name;
} project_ctx;

static cc_status project_row(const double *v, int k, long line, void *ctx,
                             cc_error *err)
{
	project_ctx *pc = ctx;
	double p[2];

	(void)k;
	if (pc->c->affine)
		cc_affine_project(&pc->c->aff, v, p);
	else if (cc_project(pc->cam, v, p) != CC_OK)
		return cc_fail(err, CC_ERR_NUMERIC, pc->name, line,
		               "the point is behind the camera or outside the "
		               "range where its distortion can be inverted");
	fprintf(pc->out, "%.12g %.12g\n", p[0], p[1]);
	return CC_OK;
}

int cmd_project(int argc, char **argv)
{
	const char *dummy = NULL, *in, *name;
	cc_calib *c;
	cc_error err;
	cc_status s;
	cli_out out;
	project_ctx pc;
	FILE *f;
	int rc = small_opts(argc, argv, CMD_PROJECT_USAGE, 0, &dummy);

	if (rc >= 0)
		return rc;
	if (argc - optind < 1 || argc - optind > 2) {
		cmd_usage(CMD_PROJECT_USAGE, stderr);
		return EXIT_USAGE;
	}
	in = argc - optind == 2 ? argv[optind + 1] : "-";
	if (strcmp(argv[optind], "-") == 0 && strcmp(in, "-") == 0) {
		cli_msg("the camera and the points cannot both be standard input");
		return EXIT_USAGE;
	}
	c = malloc(sizeof *c);
	if (c == NULL) {
		cli_msg("out of memory");
		return EXIT_FAIL;
	}
	memset(&err, 0, sizeof err);
	s = cc_camera_load(argv[optind], c, NULL, &err);
	if (s == CC_OK && !c->has_pose && !c->affine)
		s = cc_fail(&err, CC_ERR_FORMAT, argv[optind], 0,
		            "the camera file has no pose (R, t): it cannot "
		            "project world points");
	if (s != CC_OK) {
		cli_error(&err, s, argv[optind]);
		free(c);
		return EXIT_FAIL;
	}
	rc = EXIT_FAIL;
	name = strcmp(in, "-") == 0 ? "<stdin>" : in;
	f = strcmp(in, "-") == 0 ? stdin : fopen(in, "r");
	if (f == NULL) {
		cli_msg("%s: %s", in, strerror(errno));
	} else if (cli_out_open(&out, NULL) == 0) {
		pc.c = c, pc.cam = &c->cam, pc.out = out.f, pc.name = name;
		s = cc_table_read(f, name, 3, "X Y Z", project_row, &pc, &err);
		if (s != CC_OK) {
			cli_out_abort(&out);
			cli_error(&err, s, name);
		} else if (cli_out_commit(&out) == 0) {
			rc = EXIT_OK;
		}
	}
	if (f != NULL && f != stdin)
		fclose(f);
	free(c);
	return rc;
}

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
		return cc_fail(err, CC_ERR_PARSE, m->name, line,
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
		return cc_fail(err, CC_ERR_IO, path, 0, "%s", strerror(errno));
	s = cc_table_read(f, m.name, 0, NULL, matrix_row, &m, err);
	if (f != stdin)
		fclose(f);
	if (s == CC_OK && m.n != 12)
		s = cc_fail(err, CC_ERR_PARSE, m.name, 0,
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
	int rc = small_opts(argc, argv, CMD_DECOMPOSE_USAGE, 1, &output);

	if (rc >= 0)
		return rc;
	if (argc - optind > 1) {
		cmd_usage(CMD_DECOMPOSE_USAGE, stderr);
		return EXIT_USAGE;
	}
	in = argc - optind == 1 ? argv[optind] : "-";
	c = calloc(1, sizeof *c);
	if (c == NULL) {
		cli_msg("out of memory");
		return EXIT_FAIL;
	}
	memset(&err, 0, sizeof err);
	s = read_matrix(in, M, &err);
	if (s == CC_OK)
		s = cc_decompose(M, NULL, 0, &c->cam, &c->diag, &err);
	if (s == CC_OK && c->cam.mirrored)
		cc_warn(&err, "the pixel frame is mirrored relative to the world: "
		        "beta is negative");
	rc = EXIT_FAIL;
	if (s != CC_OK) {
		cli_error(&err, s, in);
	} else if (cli_out_open(&out, output) == 0) {
		cli_warnings(&err);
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
