/*
 * cli.c - what the subcommands share: messages, strict option values,
 * usage text, and loading a camera file.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cmd.h"

const char *cli_prog = "camcal";
int cli_line_pending;
int cli_nwarn;

/* A progress line on the terminal is cleared before a message. */
static void clear_pending(void)
{
	if (cli_line_pending) {
		fputs("\r\033[K", stderr);
		cli_line_pending = 0;
	}
}

/*
 * A message is one line: the file names it quotes are escaped as in the
 * batch table (a newline in a name must not start a line of its own, nor
 * a terminal sequence reach the terminal).
 */
void cli_msg(const char *fmt, ...)
{
	char small[512], *big = NULL;
	const char *text = small;
	va_list ap;
	int n;

	va_start(ap, fmt);
	n = vsnprintf(small, sizeof small, fmt, ap);
	va_end(ap);
	if (n >= (int)sizeof small && (big = malloc((size_t)n + 1)) != NULL) {
		va_start(ap, fmt);
		vsnprintf(big, (size_t)n + 1, fmt, ap);
		va_end(ap);
		text = big;
	}
	clear_pending();
	cli_nwarn += strncmp(n < 0 ? fmt : text, "warning:", 8) == 0;
	fprintf(stderr, "%s: ", cli_prog);
	cli_put_escaped(stderr, n < 0 ? fmt : text);
	fputc('\n', stderr);
	free(big);
}

void cli_warnings(const cc_error *e)
{
	const char *s = e->warn;

	while (*s) {
		const char *nl = strchr(s, '\n');
		size_t len = nl ? (size_t)(nl - s) : strlen(s);
		char *line = strndup(s, len);
		clear_pending();
		cli_nwarn++;
		fprintf(stderr, "%s: warning: ", cli_prog);
		if (line != NULL)
			cli_put_escaped(stderr, line);
		fputc('\n', stderr);
		free(line);
		s += len + (nl != NULL);
	}
}

/* The option that answers a failure the library could classify. */
static const char *advice(const cc_error *e)
{
	switch (e->why) {
	case CC_WHY_COPLANAR: return "use --joint";
	case CC_WHY_LAYOUT: return "use --distortion brown --zero-skew";
	case CC_WHY_IMAGE_SIZE: return "use --image-size WxH";
	case CC_WHY_NOT_RIG:
	case CC_WHY_NONE: break;
	}
	return NULL;
}

void cli_error(const cc_error *e, cc_status s, const char *fallback)
{
	const char *where = e->where[0] ? e->where : fallback;
	const char *msg = e->msg[0] ? e->msg : cc_strerror(s);
	const char *hint = advice(e);
	char tail[64] = "";

	if (hint != NULL)
		snprintf(tail, sizeof tail, " (%s)", hint);
	cli_warnings(e);
	if (where && e->line > 0)
		cli_msg("%s:%ld: %s%s", where, e->line, msg, tail);
	else if (where)
		cli_msg("%s: %s%s", where, msg, tail);
	else
		cli_msg("%s%s", msg, tail);
}

int cli_long(const char *s, long lo, long hi, long *v)
{
	char *end;
	long x;

	if (s == NULL || *s == '\0')
		return -1;
	errno = 0;
	x = strtol(s, &end, 10);
	if (*end != '\0' || errno == ERANGE || x < lo || x > hi)
		return -1;
	*v = x;
	return 0;
}

/*
 * --view s as a number: decimal digits only (a name " 7" or "+7" is not
 * view 7), in 1..n; 0 when it is none.
 */
static long view_number(const char *s, int n)
{
	long k;

	if (strspn(s, "0123456789") != strlen(s) || cli_long(s, 1, n, &k) != 0)
		return 0;
	return k;
}

long cli_view(const cc_calib *c, const char *s, const char *name)
{
	long named = 0, num = view_number(s, c->nviews);

	for (int i = 0; i < c->nviews; i++) {
		if (strcmp(c->view_names[i], s) != 0)
			continue;
		if (named > 0) {
			cli_msg("%s: views %ld and %d are both named '%s': give "
			        "the view's number", name, named, i + 1, s);
			return 0;
		}
		named = i + 1;
	}
	if (named > 0 && num > 0 && named != num) {
		cli_msg("%s: --view '%s' is ambiguous: view %ld is so named, and "
		        "view %ld has that number", name, s, named, num);
		return 0;
	}
	if (named > 0 || num > 0)
		return named > 0 ? named : num;
	cli_msg("%s: no view '%s' (the file has %d)", name, s, c->nviews);
	return 0;
}

int cli_double(const char *s, double *v)
{
	char *end;

	if (s == NULL || *s == '\0')
		return -1;
	errno = 0;
	*v = strtod(s, &end);
	if (*end != '\0' || errno == ERANGE || !isfinite(*v))
		return -1;
	return 0;
}

int cli_size(const char *s, double *w, double *h, int ints)
{
	char buf[64], *x;

	if (s == NULL || strlen(s) >= sizeof buf)
		return -1;
	strcpy(buf, s);
	x = strchr(buf, 'x');
	if (x == NULL)
		return -1;
	*x = '\0';
	if (cli_double(buf, w) != 0 || cli_double(x + 1, h) != 0 ||
	    !(*w > 0) || !(*h > 0))
		return -1;
	if (ints && (*w != floor(*w) || *h != floor(*h) || *w > 1e6 || *h > 1e6))
		return -1;
	return 0;
}

void cmd_usage(const char *usage, FILE *f)
{
	fprintf(f, "usage:\n%s", usage);
}

int cmd_usage_error(const char *usage)
{
	cmd_usage(usage, stderr);
	return EXIT_USAGE;
}

int cmd_flush(void)
{
	if (fflush(stdout) != 0 || ferror(stdout)) {
		cli_msg("standard output: write error: %s", strerror(errno));
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

int cmd_help(const char *usage, const char *options)
{
	cmd_usage(usage, stdout);
	if (options != NULL)
		printf("\n%s", options);
	return cmd_flush();
}

cc_status cli_fail(cc_error *err, cc_status s, const char *where, long line,
                   const char *fmt, ...)
{
	char m[sizeof err->msg];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(m, sizeof m, fmt, ap);
	va_end(ap);
	snprintf(err->where, sizeof err->where, "%s", where ? where : "");
	memcpy(err->msg, m, sizeof m);
	err->line = line;
	return s;
}

const char *cli_display_name(const char *path)
{
	return strcmp(path, "-") == 0 ? "<stdin>" : path;
}

int cli_is_stdin(const char *path)
{
	struct stat sp, s0;

	if (strcmp(path, "-") == 0)
		return 1;
	return fstat(STDIN_FILENO, &s0) == 0 && stat(path, &sp) == 0 &&
	       sp.st_dev == s0.st_dev && sp.st_ino == s0.st_ino;
}

/* Read the camera at path into a new cc_calib; NULL after a message. */
void cli_free_camera(cc_calib *c)
{
	cc_calib_free(c);
	free(c);
}

/* "left, right": the names of r's cameras, for a message. */
static void rig_names(const cc_rig *r, char *buf, size_t size)
{
	size_t used = 0;

	buf[0] = '\0';
	for (int k = 0; k < r->ncams && used < size; k++)
		used += (size_t)snprintf(buf + used, size - used, "%s%s",
		                         k ? ", " : "", r->cams[k].name);
}

/* Camera name of the rig at path into c; 0, or -1 after a message. */
static int load_rig_camera(const char *path, const char *name, cc_calib *c,
                           cc_format *fmt)
{
	cc_rig *r = malloc(sizeof *r);
	cc_error err;
	cc_status s;
	char names[512];
	int k;

	if (r == NULL)
		return cli_msg("out of memory"), -1;
	memset(&err, 0, sizeof err);
	if ((s = cc_rig_load(path, r, fmt, &err)) != CC_OK) {
		cli_error(&err, s, cli_display_name(path));
		free(r);
		return -1;
	}
	cli_warnings(&err);
	if ((k = cc_rig_find(r, name)) < 0) {
		rig_names(r, names, sizeof names);
		cli_msg("%s: no camera '%s' in the rig (it has %s)",
		        cli_display_name(path), name, names);
		free(r);
		return -1;
	}
	cc_rig_camera_calib(r, k, c);
	if (c->cov.n > 0 && c->cov.idx[c->cov.n - 1] < CC_P_RX &&
	    c->cov.n + 6 <= CC_P_ALL) {
		/* the reference's transform is fixed: zero pose rows, as a
		   camera file with a pose must have them (camcal(5)) */
		int n = c->cov.n, m = n + 6;
		static double C[CC_P_ALL * CC_P_ALL];
		memset(C, 0, sizeof C);
		for (int a = 0; a < n; a++)
			for (int b = 0; b < n; b++)
				C[a * m + b] = c->cov.C[a * n + b];
		for (int j = 0; j < 6; j++)
			c->cov.idx[n + j] = CC_P_RX + j;
		memcpy(c->cov.C, C, sizeof C);
		c->cov.n = m;
	}
	free(r);
	return 0;
}

/*
 * The bytes of path ("-": standard input), read once: a file is tried as
 * a rig and then as a camera, and a pipe or FIFO cannot be opened and
 * read a second time.  At most one byte more than the readers' limit is
 * kept, so that they still refuse a larger file.  NULL after a message.
 */
static char *read_file(const char *path, size_t *len)
{
	size_t cap = ((size_t)1 << 20) + 1, n = 0;
	char *buf = malloc(cap);
	FILE *f = stdin;

	if (buf == NULL)
		return cli_msg("out of memory"), NULL;
	if (strcmp(path, "-") != 0) /* a FIFO's open may be interrupted */
		while ((f = fopen(path, "rb")) == NULL && errno == EINTR)
			;
	if (f == NULL) {
		cli_msg("%s: cannot open: %s", path, strerror(errno));
		free(buf);
		return NULL;
	}
	while (n < cap && !ferror(f) && !feof(f))
		n += fread(buf + n, 1, cap - n, f);
	if (ferror(f)) {
		cli_msg("%s: cannot read: %s", cli_display_name(path),
		        strerror(errno));
		free(buf);
		buf = NULL;
	}
	if (f != stdin)
		fclose(f);
	*len = n;
	return buf;
}

int cli_load_any(const char *path, cc_rig **r, cc_calib **c, cc_format *fmt)
{
	const char *name = strcmp(path, "-") == 0 ? "<stdin>" : path;
	size_t len;
	char *buf = read_file(path, &len);
	FILE *f = buf != NULL ? fmemopen(buf, len, "rb") : NULL;
	cc_error err;
	cc_status s;
	int rc = -1;

	*r = NULL, *c = NULL;
	if (buf != NULL && f == NULL)
		cli_msg("%s: %s", cli_display_name(path), strerror(errno));
	if (f == NULL)
		goto done;
	memset(&err, 0, sizeof err);
	if ((*r = malloc(sizeof **r)) == NULL ||
	    (*c = malloc(sizeof **c)) == NULL) {
		cli_msg("out of memory");
		goto done;
	}
	if ((s = cc_rig_read(f, name, *r, fmt, &err)) == CC_OK) {
		rc = 1;
	} else if (err.why != CC_WHY_NOT_RIG) {
		cli_error(&err, s, cli_display_name(path)); /* a broken rig */
		goto done;
	} else {
		rewind(f);
		memset(&err, 0, sizeof err);
		if ((s = cc_camera_read(f, name, *c, fmt, &err)) != CC_OK) {
			cli_error(&err, s, cli_display_name(path));
			goto done;
		}
		rc = 0;
	}
	cli_warnings(&err);
done:
	if (rc != 1)
		free(*r), *r = NULL;
	if (rc != 0)
		free(*c), *c = NULL;
	if (f != NULL)
		fclose(f);
	free(buf);
	return rc;
}

cc_calib *cli_load_camera_named(const char *path, const char *name,
                                cc_format *fmt)
{
	cc_calib *c = NULL;
	cc_rig *r = NULL;
	char names[512];

	if (name != NULL) {
		if ((c = malloc(sizeof *c)) == NULL) {
			cli_msg("out of memory");
			return NULL;
		}
		if (load_rig_camera(path, name, c, fmt) != 0) {
			free(c);
			return NULL;
		}
		return c;
	}
	if (cli_load_any(path, &r, &c, fmt) == 1) {
		rig_names(r, names, sizeof names);
		cli_msg("%s: a rig of %d cameras (%s): choose one with --camera "
		        "NAME (a command without it takes one written by camcal "
		        "convert --camera NAME)", cli_display_name(path), r->ncams,
		        names);
		free(r);
	}
	return c;
}

void cli_rig_units(cc_format fmt, const cc_rig *r)
{
	double b = 0;

	if (fmt != CC_FMT_KALIBR && fmt != CC_FMT_ROS)
		return;
	for (int k = 1; k < r->ncams; k++)
		b = fmax(b, r->cams[k].baseline);
	if (b > 10)
		cli_msg("warning: the baselines are in the target's units (%g "
		        "here); %s expects metres: give --square (or the "
		        "points) in metres", b, fmt == CC_FMT_KALIBR
		        ? "Kalibr's T_cn_cnm1" : "ROS's projection (Tx)");
}

int cli_camera_view(const char *camera, const char *view)
{
	if (camera != NULL && view != NULL) {
		cli_msg("--camera and --view conflict: a rig's camera has one "
		        "pose, from the rig's reference frame");
		return EXIT_USAGE;
	}
	if (camera != NULL && camera[0] == '\0') {
		cli_msg("--camera: an empty camera name");
		return EXIT_USAGE;
	}
	if (view != NULL && view[0] == '\0') {
		cli_msg("--view: an empty view name");
		return EXIT_USAGE;
	}
	return 0;
}

cc_calib *cli_load_camera(const char *path, cc_format *fmt)
{
	return cli_load_camera_named(path, NULL, fmt);
}

static const struct option small_longopts[] = {
	{ "help", no_argument, NULL, 'h' },
	{ "output", required_argument, NULL, 'o' },
	{ NULL, 0, NULL, 0 }
};

/*
 * Options common to the small commands: -h and (when allowed) -o FILE.
 * Returns -1 to go on, or the exit status to leave with.
 */
int cmd_small_opts(int argc, char **argv, const char *usage, int allow_o,
                      const char **out)
{
	int c;

	optind = 1;
	while ((c = getopt_long(argc, argv, allow_o ? "ho:" : "h", small_longopts,
	                        NULL)) != -1) {
		if (c == 'h') {
			return cmd_help(usage, NULL);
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

void cli_hint(cc_error *err, const char *hint)
{
	size_t len = strlen(err->msg);

	snprintf(err->msg + len, sizeof err->msg - len, " (%s)", hint);
}

/* The length of the UTF-8 sequence at s (1-4), 0 when it is not one. */
static int utf8_len(const unsigned char *s)
{
	int n = s[0] < 0x80 ? 1 : (s[0] & 0xE0) == 0xC0 ? 2
	      : (s[0] & 0xF0) == 0xE0 ? 3 : (s[0] & 0xF8) == 0xF0 ? 4 : 0;
	unsigned cp;

	if (n <= 1 || s[0] < 0xC2)
		return n == 1;
	cp = s[0] & (0x7F >> n);
	for (int i = 1; i < n; i++) {
		if ((s[i] & 0xC0) != 0x80)
			return 0;
		cp = (cp << 6) | (s[i] & 0x3F);
	}
	/* no overlong forms, no surrogates, nothing past U+10FFFF */
	if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) ||
	    (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF)
		return 0;
	return n;
}

int cli_utf8(const char *s)
{
	const unsigned char *p = (const unsigned char *)s;
	int n;

	for (; *p; p += n)
		if ((n = utf8_len(p)) == 0)
			return 0;
	return 1;
}

char *cli_escape(const char *s)
{
	const unsigned char *p = (const unsigned char *)s;
	char *out = malloc(4 * strlen(s) + 1), *q = out;
	int n;

	if (out == NULL)
		return NULL;
	for (; *p; p += n) {
		if ((n = utf8_len(p)) == 0) {
			q += sprintf(q, "\\x%02X", *p);
			n = 1;
			continue;
		}
		memcpy(q, p, (size_t)n);
		q += n;
	}
	*q = '\0';
	return out;
}

void cli_put_escaped(FILE *f, const char *s)
{
	const unsigned char *p = (const unsigned char *)s;
	int n;

	for (; *p; p += n) {
		n = utf8_len(p);
		if (n == 1 && *p == '\\')
			fputs("\\\\", f);
		else if (n == 1 && *p == '\t')
			fputs("\\t", f);
		else if (n == 1 && *p == '\n')
			fputs("\\n", f);
		else if (n == 0 || (n == 1 && (*p < 0x20 || *p == 0x7F)) ||
		         (n == 2 && p[0] == 0xC2 && p[1] < 0xA0))
			fprintf(f, "\\x%02X", *p), n = n ? n : 1;
		else
			fwrite(p, 1, (size_t)n, f);
	}
}

void cli_stream_stdout(FILE *in)
{
	struct stat st;

	if (fstat(fileno(in), &st) == 0 && !S_ISREG(st.st_mode))
		setvbuf(stdout, NULL, _IOLBF, 0);
}
