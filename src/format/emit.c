/*
 * emit.c - the YAML emitter of the camera files: libyaml's, with sticky
 * errors, and numbers written with %.17g so that they read back exactly.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "emit.h"


static int write_handler(void *data, unsigned char *buf, size_t size)
{
	cci_ye *y = data;

	if (fwrite(buf, 1, size, y->f) != size) {
		y->failed = 1;
		return 0;
	}
	return 1;
}

static void emit(cci_ye *y, yaml_event_t *ev, int ok)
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

int cci_ye_begin(cci_ye *y, FILE *f, int explicit_start)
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
	cci_ye_map(y, 0);
	return y->failed ? -1 : 0;
}

int cci_ye_end(cci_ye *y)
{
	yaml_event_t ev;

	cci_ye_map_end(y);
	emit(y, &ev, yaml_document_end_event_initialize(&ev, 1));
	emit(y, &ev, yaml_stream_end_event_initialize(&ev));
	if (!y->failed && !yaml_emitter_flush(&y->em))
		y->failed = 1;
	yaml_emitter_delete(&y->em);
	if (fflush(y->f) != 0 || ferror(y->f))
		y->failed = 1;
	return y->failed ? -1 : 0;
}

static void scalar(cci_ye *y, const char *s, yaml_scalar_style_t style)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_scalar_event_initialize(&ev, NULL, NULL,
	                                          (yaml_char_t *)s, (int)strlen(s),
	                                          1, 1, style));
}

/*
 * A string that a YAML 1.1 reader (PyYAML, ROS's tools) would take for
 * null, a boolean, a number or a merge key unless it is quoted: "", ~,
 * null, yes, no, on, off, y, n, true, false in any case, << and =, and
 * anything that starts like a number (007, 0x1F, 1_000, 12:30, .5, .inf).
 */
static int looks_typed(const char *s)
{
	static const char *const words[] = {
		"~", "null", "yes", "no", "on", "off", "y", "n", "true", "false",
		"<<", "=" /* YAML 1.1's merge and value keys */
	};
	const char *d = s + (s[0] == '+' || s[0] == '-');

	if (s[0] == '\0' || (d[0] >= '0' && d[0] <= '9') || d[0] == '.')
		return 1;
	for (size_t i = 0; i < sizeof words / sizeof words[0]; i++) {
		size_t k = 0;
		while (words[i][k] != '\0' && s[k] != '\0' &&
		       (s[k] | 0x20) == words[i][k])
			k++;
		if (words[i][k] == '\0' && s[k] == '\0')
			return 1;
	}
	return 0;
}

void cci_ye_str(cci_ye *y, const char *s)
{
	scalar(y, s, looks_typed(s) ? YAML_DOUBLE_QUOTED_SCALAR_STYLE
	                            : YAML_ANY_SCALAR_STYLE);
}

void cci_ye_num(cci_ye *y, double v)
{
	char b[40];

	if (v == 0)
		v = 0; /* no "-0" in files */
	snprintf(b, sizeof b, "%.17g", v);
	scalar(y, b, YAML_PLAIN_SCALAR_STYLE);
}

void cci_ye_int(cci_ye *y, long v)
{
	char b[24];

	snprintf(b, sizeof b, "%ld", v);
	scalar(y, b, YAML_PLAIN_SCALAR_STYLE);
}

void cci_ye_bool(cci_ye *y, int v)
{
	scalar(y, v ? "true" : "false", YAML_PLAIN_SCALAR_STYLE);
}

void cci_ye_map(cci_ye *y, int flow)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1,
	     flow ? YAML_FLOW_MAPPING_STYLE : YAML_BLOCK_MAPPING_STYLE));
}

void cci_ye_tagged_map(cci_ye *y, const char *tag)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_mapping_start_event_initialize(&ev, NULL,
	     (yaml_char_t *)tag, 0, YAML_BLOCK_MAPPING_STYLE));
}

void cci_ye_map_end(cci_ye *y)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_mapping_end_event_initialize(&ev));
}

void cci_ye_seq(cci_ye *y, int flow)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_sequence_start_event_initialize(&ev, NULL, NULL, 1,
	     flow ? YAML_FLOW_SEQUENCE_STYLE : YAML_BLOCK_SEQUENCE_STYLE));
}

void cci_ye_seq_end(cci_ye *y)
{
	yaml_event_t ev;

	emit(y, &ev, yaml_sequence_end_event_initialize(&ev));
}

void cci_ye_vec(cci_ye *y, const double *v, int n)
{
	cci_ye_seq(y, 1);
	for (int i = 0; i < n; i++)
		cci_ye_num(y, v[i]);
	cci_ye_seq_end(y);
}

void cci_ye_mat(cci_ye *y, const double *m, int r, int c)
{
	cci_ye_seq(y, 0);
	for (int i = 0; i < r; i++)
		cci_ye_vec(y, m + (size_t)i * (size_t)c, c);
	cci_ye_seq_end(y);
}

