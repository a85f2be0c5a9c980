/*
 * cli.h - what the command-line front end shares: messages, strict number
 * parsing, and output that is all or nothing.  Not part of the library.
 */
#ifndef CC_CLI_H
#define CC_CLI_H

#include <stdio.h>

#include "camcal.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

extern const char *cli_prog; /* "camcal" */

/* "camcal: ..." on stderr. */
void cli_msg(const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 1, 2)))
#endif
	;
/* Report a library failure: "camcal: FILE:LINE: msg" plus its warnings. */
void cli_error(const cc_error *e, cc_status s, const char *fallback);
/* Print the warnings recorded in e, one "camcal: warning: " line each. */
void cli_warnings(const cc_error *e);

/* Strict conversions of an option argument; 0 on success. */
int cli_long(const char *s, long lo, long hi, long *v);
int cli_double(const char *s, double *v);
/* "WxH" with two positive numbers (integers when ints is set). */
int cli_size(const char *s, double *w, double *h, int ints);

/*
 * Output to a path ("-" or NULL is stdout).  A regular file is written to
 * a temporary file in its directory and renamed into place by
 * cli_out_commit; cli_out_abort removes it; either way the target is never
 * left half-written.  Standard output is held in memory and written at the
 * commit.  A device or FIFO is written directly.
 */
typedef struct {
	FILE *f;
	char *path; /* target, NULL for stdout */
	char *tmp;  /* temporary file */
	int direct; /* a device or FIFO, written in place */
	int nosync; /* set by the caller: rename without fsync (batch) */
	char *mem;  /* stdout: the output is held here until the commit */
	size_t memlen;
} cli_out;

int cli_out_open(cli_out *o, const char *path);
int cli_out_commit(cli_out *o); /* 0 on success; reports its own errors */
void cli_out_abort(cli_out *o);

#endif
