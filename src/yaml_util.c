/*
 * yaml_util.c - libyaml emitter and document helpers for the camera files.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "yaml_util.h"

/* ---- writing ---- */

static int write_handler(void *data, unsigned char *buf, size_t size)
{
	cc_ye *y = data;

	if (fwrite(buf, 1, size, y->f) != size) {
		y->failed = 1;
		return 0;
	}
	return 1;
}

static void emit(cc_ye *y, yaml_event_t *ev, int ok)
{
	if (!ok) {
		y->failed = 1;
		return;
	}
	if (y->failed) {
		yaml_event_delete(ev);
		return;
	}
	if (!yaml_emitter_emit(&y->em, ev))
		y->failed = 1;
}

int cc_ye_begin(cc_ye *y, FILE *f, int explicit_start)
{
	yaml_event_t ev;

	memset(y, 0, sizeof *y);
	y->f = f;
	if (!yaml_emitter_initialize(&y->em))
		return -1;
	yaml_emitter_set_output(&y->em, write_handler, y);
	yaml_emitter_set_width(&y->em, 1 << 20);
	yaml_emitter_set_unicode(&y->em, 1);
	emit(y, &ev, yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING));
	emit(y, &ev, yaml_document_start_event_initialize(&ev, NULL, NULL, NULL,
	                                                  !explicit_start));
	cc_ye_map(y, 0);
	return y->failed ? -1 : 0;
}

int cc_ye_end(cc_ye *y)
{
	yaml_event_t ev;

	cc_ye_map_end(y);
	emit(y, &ev, yaml_document_end_event_initialize(&ev, 1));
	emit(y, &ev, yaml_stream_end_event_initialize(&ev));
	if (!y->failed && !yaml_emitter_flush(&y->em))
		y->failed = 1;
	yaml_emitter_delete(&y->em);
	if (fflush(y->f) != 0 || ferror(y->f))
		y->failed = 1;
	return y->failed ? -1 : 0;
}

static void scalar(cc_ye *y, const char *s, yaml_scalar_style_t style)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_scalar_event_initialize(&ev, NULL, NULL,
	                                          (yaml_char_t *)s, (int)strlen(s),
	                                          1, 1, style));
}

void cc_ye_str(cc_ye *y, const char *s)
{
	scalar(y, s, YAML_ANY_SCALAR_STYLE);
}

void cc_ye_num(cc_ye *y, double v)
{
	char b[40];

	if (v == 0)
		v = 0; /* no "-0" in files */
	snprintf(b, sizeof b, "%.17g", v);
	scalar(y, b, YAML_PLAIN_SCALAR_STYLE);
}

void cc_ye_int(cc_ye *y, long v)
{
	char b[24];

	snprintf(b, sizeof b, "%ld", v);
	scalar(y, b, YAML_PLAIN_SCALAR_STYLE);
}

void cc_ye_bool(cc_ye *y, int v)
{
	scalar(y, v ? "true" : "false", YAML_PLAIN_SCALAR_STYLE);
}

void cc_ye_map(cc_ye *y, int flow)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1,
	     flow ? YAML_FLOW_MAPPING_STYLE : YAML_BLOCK_MAPPING_STYLE));
}

void cc_ye_tagged_map(cc_ye *y, const char *tag)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_mapping_start_event_initialize(&ev, NULL,
	     (yaml_char_t *)tag, 0, YAML_BLOCK_MAPPING_STYLE));
}

void cc_ye_map_end(cc_ye *y)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_mapping_end_event_initialize(&ev));
}

void cc_ye_seq(cc_ye *y, int flow)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_sequence_start_event_initialize(&ev, NULL, NULL, 1,
	     flow ? YAML_FLOW_SEQUENCE_STYLE : YAML_BLOCK_SEQUENCE_STYLE));
}

void cc_ye_seq_end(cc_ye *y)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_sequence_end_event_initialize(&ev));
}

void cc_ye_vec(cc_ye *y, const double *v, int n)
{
	cc_ye_seq(y, 1);
	for (int i = 0; i < n; i++)
		cc_ye_num(y, v[i]);
	cc_ye_seq_end(y);
}

void cc_ye_mat(cc_ye *y, const double *m, int r, int c)
{
	cc_ye_seq(y, 0);
	for (int i = 0; i < r; i++)
		cc_ye_vec(y, m + (size_t)i * (size_t)c, c);
	cc_ye_seq_end(y);
}

/* ---- reading ---- */

/* Read all of f, at most CC_YAML_MAX_BYTES, into a NUL-terminated buffer. */
static cc_status slurp(FILE *f, const char *name, char **out, size_t *len,
                       cc_error *err)
{
	size_t cap = 4096, n = 0;
	char *b = malloc(cap);

	if (b == NULL)
		return cc_fail(err, CC_ERR_NOMEM, name, 0, "out of memory");
	for (;;) {
		size_t got;
		if (n + 1 >= cap) {
			char *nb;
			if (cap > CC_YAML_MAX_BYTES) {
				free(b);
				return cc_fail(err, CC_ERR_LIMIT, name, 0,
				               "camera file larger than %u bytes",
				               CC_YAML_MAX_BYTES);
			}
			nb = realloc(b, 2 * cap);
			if (nb == NULL) {
				free(b);
				return cc_fail(err, CC_ERR_NOMEM, name, 0,
				               "out of memory");
			}
			b = nb, cap *= 2;
		}
		got = fread(b + n, 1, cap - 1 - n, f);
		n += got;
		if (got == 0)
			break;
	}
	if (ferror(f)) {
		free(b);
		return cc_fail(err, CC_ERR_IO, name, 0, "read error: %s",
		               strerror(errno));
	}
	if (n > CC_YAML_MAX_BYTES) { /* the buffer may hold up to twice that */
		free(b);
		return cc_fail(err, CC_ERR_LIMIT, name, 0,
		               "camera file larger than %u bytes",
		               CC_YAML_MAX_BYTES);
	}
	b[n] = '\0';
	*out = b;
	*len = n;
	return CC_OK;
}

/* A camera file is one document: anything after it is an error. */
static cc_status only_document(yaml_parser_t *p, const char *name,
                               cc_error *err)
{
	yaml_document_t next;
	int more;

	if (!yaml_parser_load(p, &next))
		return cc_fail(err, CC_ERR_FORMAT, name,
		               (long)p->problem_mark.line + 1, "YAML error: %s",
		               p->problem ? p->problem : "unknown");
	more = yaml_document_get_root_node(&next) != NULL;
	yaml_document_delete(&next);
	if (more)
		return cc_fail(err, CC_ERR_FORMAT, name, 0,
		               "more than one YAML document: a camera file "
		               "holds one");
	return CC_OK;
}

cc_status cc_yr_load(cc_yr *r, FILE *f, const char *name, cc_error *err)
{
	yaml_parser_t p;
	char *buf = NULL;
	size_t len = 0;
	cc_status s;

	memset(r, 0, sizeof *r);
	r->name = name;
	if ((s = slurp(f, name, &buf, &len, err)) != CC_OK)
		return s;
	if (memchr(buf, '\0', len) != NULL) {
		free(buf);
		return cc_fail(err, CC_ERR_FORMAT, name, 0,
		               "binary data (a NUL byte)");
	}
	/* OpenCV writes "%YAML:1.0", which YAML 1.1 parsers refuse */
	if (strncmp(buf, "%YAML:1.0", 9) == 0)
		buf[0] = '#';
	if (!yaml_parser_initialize(&p)) {
		free(buf);
		return cc_fail(err, CC_ERR_NOMEM, name, 0, "out of memory");
	}
	yaml_parser_set_input_string(&p, (const unsigned char *)buf, len);
	if (!yaml_parser_load(&p, &r->doc)) {
		s = cc_fail(err, CC_ERR_FORMAT, name, (long)p.problem_mark.line + 1,
		            "YAML error: %s", p.problem ? p.problem : "unknown");
	} else if (yaml_document_get_root_node(&r->doc) == NULL) {
		yaml_document_delete(&r->doc);
		s = cc_fail(err, CC_ERR_FORMAT, name, 0, "empty camera file");
	} else {
		r->loaded = 1;
		s = only_document(&p, name, err);
		if (s != CC_OK)
			cc_yr_free(r);
	}
	yaml_parser_delete(&p);
	free(buf);
	return s;
}

void cc_yr_free(cc_yr *r)
{
	if (r != NULL && r->loaded)
		yaml_document_delete(&r->doc);
	if (r != NULL)
		r->loaded = 0;
}

yaml_node_t *cc_yr_root(cc_yr *r)
{
	return r->loaded ? yaml_document_get_root_node(&r->doc) : NULL;
}

const char *cc_yr_text(yaml_node_t *n)
{
	return n != NULL && n->type == YAML_SCALAR_NODE
	               ? (const char *)n->data.scalar.value : NULL;
}

yaml_node_t *cc_yr_get(cc_yr *r, yaml_node_t *m, const char *key)
{
	yaml_node_pair_t *pr;

	if (m == NULL || m->type != YAML_MAPPING_NODE)
		return NULL;
	for (pr = m->data.mapping.pairs.start; pr < m->data.mapping.pairs.top;
	     pr++) {
		const char *k = cc_yr_text(yaml_document_get_node(&r->doc, pr->key));
		if (k != NULL && strcmp(k, key) == 0)
			return yaml_document_get_node(&r->doc, pr->value);
	}
	return NULL;
}

static long line_of(yaml_node_t *n)
{
	return n ? (long)n->start_mark.line + 1 : 0;
}

static int parse_double(const char *s, double *v)
{
	char *end;

	if (s == NULL || *s == '\0')
		return -1;
	errno = 0;
	*v = strtod(s, &end);
	if (*end != '\0' || end == s || !isfinite(*v) ||
	    (errno == ERANGE && fabs(*v) == HUGE_VAL))
		return -1;
	return 0;
}

cc_status cc_yr_num(cc_yr *r, yaml_node_t *m, const char *key, double *v,
                    cc_error *err)
{
	yaml_node_t *n = cc_yr_get(r, m, key);

	if (n == NULL)
		return cc_fail(err, CC_ERR_FORMAT, r->name, line_of(m),
		               "missing key '%s'", key);
	if (parse_double(cc_yr_text(n), v) != 0)
		return cc_fail(err, CC_ERR_FORMAT, r->name, line_of(n),
		               "'%s' is not a finite number", key);
	return CC_OK;
}

cc_status cc_yr_int(cc_yr *r, yaml_node_t *m, const char *key, long lo,
                    long hi, long *v, cc_error *err)
{
	double d = 0;
	cc_status s = cc_yr_num(r, m, key, &d, err);

	if (s != CC_OK)
		return s;
	if (d != floor(d) || d < (double)lo || d > (double)hi)
		return cc_fail(err, CC_ERR_FORMAT, r->name,
		               line_of(cc_yr_get(r, m, key)),
		               "'%s' must be an integer from %ld to %ld", key, lo,
		               hi);
	*v = (long)d;
	return CC_OK;
}

/* Collect scalars of a sequence (one nesting level allowed) into v. */
static int flatten(cc_yr *r, yaml_node_t *s, double *v, int n, int *k,
                   int depth)
{
	yaml_node_item_t *it;

	if (s == NULL || s->type != YAML_SEQUENCE_NODE || depth > 1)
		return -1;
	for (it = s->data.sequence.items.start; it < s->data.sequence.items.top;
	     it++) {
		yaml_node_t *e = yaml_document_get_node(&r->doc, *it);
		if (e != NULL && e->type == YAML_SEQUENCE_NODE) {
			if (flatten(r, e, v, n, k, depth + 1) != 0)
				return -1;
			continue;
		}
		if (*k >= n || parse_double(cc_yr_text(e), &v[*k]) != 0)
			return -1;
		(*k)++;
	}
	return 0;
}

cc_status cc_yr_node_vec(cc_yr *r, yaml_node_t *node, const char *what,
                         double *v, int n, cc_error *err)
{
	int k = 0;

	if (node == NULL)
		return cc_fail(err, CC_ERR_FORMAT, r->name, 0, "missing key '%s'",
		               what);
	if (flatten(r, node, v, n, &k, 0) != 0 || k != n)
		return cc_fail(err, CC_ERR_FORMAT, r->name, line_of(node),
		               "'%s' must be a list of %d finite numbers", what, n);
	return CC_OK;
}

cc_status cc_yr_vec(cc_yr *r, yaml_node_t *m, const char *key, double *v,
                    int n, cc_error *err)
{
	yaml_node_t *node = cc_yr_get(r, m, key);

	if (node == NULL)
		return cc_fail(err, CC_ERR_FORMAT, r->name, line_of(m),
		               "missing key '%s'", key);
	return cc_yr_node_vec(r, node, key, v, n, err);
}
