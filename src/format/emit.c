/*
 * emit.c - the YAML emitter of the camera files: libyaml's, with sticky
 * errors, and numbers written with %.17g so that they read back exactly
 * (by printf's rules, but without printf for the usual magnitudes: a
 * camera file holds some 300 numbers, and printf's big-number rounding
 * was a tenth of a small calibration's time).
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "emit.h"


/* hi:lo = a b, exactly */
static void mul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
	uint64_t a0 = a & 0xFFFFFFFFu, a1 = a >> 32;
	uint64_t b0 = b & 0xFFFFFFFFu, b1 = b >> 32;
	uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
	uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);

	*lo = (mid << 32) | (p00 & 0xFFFFFFFFu);
	*hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/*
 * m 5^k 2^-s rounded to the nearest integer, ties to even, when it is
 * below 2^64 (s in -8..127); *trunc gets it rounded down.
 */
static uint64_t scaled(uint64_t m, int k, int s, uint64_t *trunc)
{
	static const uint64_t pow5[28] = {
		1u, 5u, 25u, 125u, 625u, 3125u, 15625u, 78125u, 390625u,
		1953125u, 9765625u, 48828125u, 244140625u, 1220703125u,
		6103515625u, 30517578125u, 152587890625u, 762939453125u,
		3814697265625u, 19073486328125u, 95367431640625u,
		476837158203125u, 2384185791015625u, 11920928955078125u,
		59604644775390625u, 298023223876953125u, 1490116119384765625u,
		7450580596923828125u
	};
	uint64_t hi, lo, n, rh, rl, hh, hl;

	mul64(m, pow5[k], &hi, &lo);
	if (s <= 0) { /* hi is 0: m 5^k < 2^56 here */
		*trunc = lo << -s;
		return *trunc;
	}
	if (s < 64) {
		n = lo >> s | hi << (64 - s);
		rh = 0, rl = lo & (((uint64_t)1 << s) - 1);
		hh = 0, hl = (uint64_t)1 << (s - 1);
	} else if (s == 64) {
		n = hi;
		rh = 0, rl = lo;
		hh = 0, hl = (uint64_t)1 << 63;
	} else {
		n = hi >> (s - 64);
		rh = hi & (((uint64_t)1 << (s - 64)) - 1), rl = lo;
		hh = (uint64_t)1 << (s - 65), hl = 0;
	}
	*trunc = n;
	if (rh > hh || (rh == hh && rl > hl))
		return n + 1;
	if (rh == hh && rl == hl)
		return n + (n & 1);
	return n;
}

/*
 * v as printf's "%.17g" writes it, into b (at least 32 bytes): 0 when
 * done, -1 for a value left to snprintf (0, not finite, |v| below
 * 10^-11 or from 10^16 up).  The 17 digits are v 10^(16 - x) rounded,
 * x the decimal exponent, computed exactly as m 5^k 2^-s in 128 bits.
 */
static int fast_g17(char *b, double v)
{
	const uint64_t e16 = 10000000000000000u, e17 = 10 * e16;
	double a = fabs(v);
	char d[17];
	uint64_t m, n, t;
	int e, x, k, o = 0, last;

	if (!(a >= 1e-11 && a < 1e16))
		return -1;
	m = (uint64_t)ldexp(frexp(a, &e), 53); /* a = m 2^(e - 53) */
	x = (int)floor((e - 1) * 0.30102999566398119521); /* or x + 1 */
	k = 16 - x;
	if (k > 27)
		return -1; /* 5^k would not fit in 64 bits */
	n = scaled(m, k, 53 - e - k, &t);
	if (t >= e17) {
		x++, k--;
		n = scaled(m, k, 53 - e - k, &t);
	}
	if (n == e17) /* rounded up to the next power of ten */
		n = e16, x++;
	for (int i = 16; i >= 0; i--, n /= 10)
		d[i] = (char)('0' + n % 10);
	for (last = 16; last > 0 && d[last] == '0'; last--)
		;
	if (v < 0)
		b[o++] = '-';
	if (x < -4 || x >= 17) {
		b[o++] = d[0];
		if (last > 0) {
			b[o++] = '.';
			memcpy(b + o, d + 1, (size_t)last);
			o += last;
		}
		b[o++] = 'e'; /* x is -11 to -5, or 17: two digits */
		b[o++] = x < 0 ? '-' : '+';
		b[o++] = (char)('0' + (x < 0 ? -x : x) / 10);
		b[o++] = (char)('0' + (x < 0 ? -x : x) % 10);
		b[o] = '\0';
		return 0;
	}
	if (x < 0) {
		b[o++] = '0', b[o++] = '.';
		for (int i = -1; i > x; i--)
			b[o++] = '0';
		memcpy(b + o, d, (size_t)last + 1);
		o += last + 1;
	} else {
		memcpy(b + o, d, (size_t)x + 1);
		o += x + 1;
		if (last > x) {
			b[o++] = '.';
			memcpy(b + o, d + x + 1, (size_t)(last - x));
			o += last - x;
		}
	}
	b[o] = '\0';
	return 0;
}

void cci_fmt_g17(char *b, size_t size, double v)
{
	if (size < 32 || fast_g17(b, v) != 0)
		snprintf(b, size, "%.17g", v);
}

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
	cci_fmt_g17(b, sizeof b, v);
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

