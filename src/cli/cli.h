/*
 * cli.h - what the command-line front end shares: messages, strict number
 * parsing, camera loading.  Not part of the library: the command line is
 * built against include/camcal.h alone.
 */
#ifndef CLI_CLI_H
#define CLI_CLI_H

#include <stdio.h>

#include "camcal.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

extern const char *cli_prog; /* "camcal" */

/* Set while a progress line without its newline is on the terminal:
   the next message clears it first. */
extern int cli_line_pending;
/* The warnings printed so far ("camcal: warning: ..." lines), for -v's
   count of those a run printed. */
extern int cli_nwarn;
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
/* A failure of the command line's own, into err (not NULL); returns s. */
cc_status cli_fail(cc_error *err, cc_status s, const char *where, long line,
                   const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 5, 6)))
#endif
	;

/* Append " (hint)" to err's message: which option would do. */
void cli_hint(cc_error *err, const char *hint);

/* Strict conversions of an option argument; 0 on success. */
int cli_long(const char *s, long lo, long hi, long *v);
int cli_double(const char *s, double *v);
/* "WxH" with two positive numbers (integers when ints is set). */
int cli_size(const char *s, double *w, double *h, int ints);

/*
 * The view (from 1) that --view s selects in c (camera file name): the
 * view named s, or the view numbered s; refused when s is both a view's
 * name and another view's number, or the name of two views.  0 after a
 * message: the file does not have that view (exit 1).
 */
long cli_view(const cc_calib *c, const char *s, const char *name);

/* 1 when s is valid UTF-8 text. */
int cli_utf8(const char *s);
/* A copy of s (malloc'd) with the bytes that are not UTF-8 as \xNN. */
char *cli_escape(const char *s);
/*
 * s for a terminal or a table: control characters (tab and newline as \t,
 * \n), C1 controls and bytes that are not UTF-8 as \xNN, and the
 * backslash doubled, so that a name cannot break a line or a column or
 * drive the terminal.
 */
void cli_put_escaped(FILE *f, const char *s);

/* "<stdin>" for "-", else the path itself: how messages name an input. */
const char *cli_display_name(const char *path);
/*
 * 1 when path names standard input: "-", or a name of the file open on
 * descriptor 0 (/dev/stdin, /dev/fd/0, the file redirected).
 */
int cli_is_stdin(const char *path);
/* Read the camera at path into a new cc_calib; NULL after a message. */
cc_calib *cli_load_camera(const char *path, cc_format *fmt);
/* The same, or with name not NULL camera name of the rig file at path
   (its pose: the camera's frame from the reference camera's). */
cc_calib *cli_load_camera_named(const char *path, const char *name,
                                cc_format *fmt);
/*
 * The file at path ("-": standard input), read once, as a rig (1 and a
 * malloc'd *r) or, when it is not a rig's layout, as a camera (0 and a
 * malloc'd *c); -1 after a message, a broken rig's file included (never
 * read as its first camera).
 */
int cli_load_any(const char *path, cc_rig **r, cc_calib **c, cc_format *fmt);
/*
 * A warning when rig r goes to Kalibr's or ROS's layout (which take
 * metres) with a baseline above 10 of the target's units.
 */
void cli_rig_units(cc_format fmt, const cc_rig *r);
/* --camera NAME and --view N of project and unproject: 0, or EXIT_USAGE
   after a message (both given, or either empty). */
int cli_camera_view(const char *camera, const char *view);
/*
 * A filter reading in from a pipe, FIFO or terminal answers each line as
 * it comes: standard output becomes line-buffered (from a file it stays
 * fully buffered, for speed).  Call before the first output.
 */
void cli_stream_stdout(FILE *in);
/* Release a camera cli_load_camera made (NULL: nothing). */
void cli_free_camera(cc_calib *c);

#endif
