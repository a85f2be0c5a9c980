/*
 * views.c - reading the views of a joint calibration (see views.h).
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "views.h"

/* A new, empty view named name; NULL after a message. */
static cc_points *add_view(viewset *v, const char *name)
{
	char *n;

	if (v->n == v->cap) {
		int cap = v->cap ? 2 * v->cap : 16;
		cc_points *p = realloc(v->pts, (size_t)cap * sizeof *p);
		char **nm = p ? realloc(v->names, (size_t)cap * sizeof *nm) : NULL;
		if (p != NULL)
			v->pts = p;
		if (nm == NULL) {
			cli_msg("out of memory");
			return NULL;
		}
		v->names = nm;
		v->cap = cap;
	}
	if ((n = cli_escape(name)) == NULL) {
		cli_msg("out of memory");
		return NULL;
	}
	if (strcmp(n, name) != 0)
		cli_msg("warning: %s: the name is not UTF-8 text; the camera file "
		        "names the view with its bytes escaped", n);
	memset(&v->pts[v->n], 0, sizeof v->pts[v->n]);
	v->names[v->n] = n;
	return &v->pts[v->n++];
}

/* A corners.vnl's image: a view, or one more image without a board. */
static cc_status vnl_view(const char *image, const cc_corr *pts, size_t n,
                          void *ctx, cc_error *err)
{
	viewset *v = ctx;
	cc_points *p;

	if (pts == NULL) {
		/* reported, at most a few names: a long video has many */
		if (v->skipped++ < 5) {
			cli_nwarn++;
			fprintf(stderr, "%s: warning: no board in ", cli_prog);
			cli_put_escaped(stderr, image);
			fputc('\n', stderr);
		}
		if (v->keep_empty && add_view(v, image) == NULL)
			return cli_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
		return CC_OK;
	}
	if ((p = add_view(v, image)) == NULL)
		return cli_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	if ((p->p = malloc(n * sizeof *p->p)) == NULL)
		return cli_fail(err, CC_ERR_NOMEM, NULL, 0, "out of memory");
	memcpy(p->p, pts, n * sizeof *pts);
	p->n = p->cap = n;
	return CC_OK;
}

/* A line of exactly two fields that both begin as names do ("x y",
   "u,v"): an x-y file's header, not a corners.vnl line. */
static int xy_header(const char *p)
{
	int n = 0;

	while (*p != '\0' && *p != '\n' && *p != '\r') {
		if (!((*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z') ||
		      *p == '_' || *p == '"'))
			return 0;
		n++;
		p += strcspn(p, " \t,\r\n");
		p += strspn(p, " \t,");
	}
	return n == 2;
}

/*
 * A corners.vnl rather than "x y" lines: mrgingham's header, or a first
 * data line whose first field is not a number (and that is not an x-y
 * file's two-name header).
 */
static int is_vnl(const char *path, FILE *f)
{
	char line[512];
	int vnl = 0;
	long at = ftell(f);

	if (strlen(path) > 4 && strcmp(path + strlen(path) - 4, ".vnl") == 0)
		return 1;
	while (fgets(line, sizeof line, f) != NULL) {
		char *p = line + strspn(line, " \t");
		if (strncmp(p, "# filename", 10) == 0) {
			vnl = 1;
			break;
		}
		if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0')
			continue;
		vnl = !(*p == '-' || *p == '+' || *p == '.' ||
		        (*p >= '0' && *p <= '9')) && !xy_header(p);
		break;
	}
	if (at < 0 || fseek(f, at, SEEK_SET) != 0)
		return -1;
	return vnl;
}

static int load_board(viewset *v, const char *path, FILE *f,
                      const cc_board *b)
{
	const char *name = cli_display_name(path);
	cc_error err;
	cc_points *p;
	cc_status s;
	int vnl = is_vnl(path, f);

	memset(&err, 0, sizeof err);
	if (vnl < 0) {
		cli_msg("%s: --board needs a file it can read twice (not a pipe): "
		        "save the corners to a file first", name);
		return -1;
	}
	if (vnl)
		s = cc_board_read_vnl(f, name, b, vnl_view, v, &err);
	else if ((p = add_view(v, path)) == NULL)
		return -1;
	else
		s = cc_board_read_xy(f, name, b, p, &err);
	if (s != CC_OK) {
		cli_error(&err, s, name);
		return -1;
	}
	return 0;
}

int views_load(viewset *v, const char *path, const cc_board *board)
{
	FILE *f = stdin;
	cc_error err;
	cc_points *p;
	cc_status s;
	int rc;

	if (strcmp(path, "-") != 0) /* a FIFO's open may be interrupted */
		while ((f = fopen(path, "r")) == NULL && errno == EINTR)
			;
	if (f == NULL) {
		cli_msg("%s: cannot open: %s", path, strerror(errno));
		return -1;
	}
	if (board != NULL) {
		rc = load_board(v, path, f, board);
	} else if ((p = add_view(v, path)) == NULL) {
		rc = -1;
	} else {
		memset(&err, 0, sizeof err);
		s = cc_points_read(f, cli_display_name(path), p, &err);
		if (s != CC_OK)
			cli_error(&err, s, cli_display_name(path));
		rc = s == CC_OK ? 0 : -1;
		if (rc == 0 && p->n == 0 && v->keep_empty) {
			/* an instant the camera missed is said, not an empty file */
			cli_msg("%s: no points (an instant the camera did not see is "
			        "--skip)", cli_display_name(path));
			rc = -1;
		}
	}
	if (f != stdin)
		fclose(f);
	return rc;
}

int views_skip(viewset *v)
{
	return add_view(v, "-") != NULL ? 0 : -1;
}

void views_free(viewset *v)
{
	for (int k = 0; k < v->n; k++) {
		cc_points_free(&v->pts[k]);
		free(v->names[k]);
	}
	free(v->pts);
	free(v->names);
	memset(v, 0, sizeof *v);
}
