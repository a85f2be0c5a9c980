/*
 * output.h - output that is all or nothing, for the command line.
 *
 * A regular file is written to a temporary file beside it and renamed
 * into place at the commit, keeping the replaced file's mode (and, as
 * root, its owner); through a symbolic link its target is replaced, a
 * dangling link's target is created, a link loop is an error.  Standard
 * output, and a path that names an open descriptor (/dev/stdout,
 * /dev/stderr, /dev/fd/N, /proc/self/fd/N, or any path that is the very
 * file standard output or error is open on), is held in memory and
 * written through that descriptor at the commit, so that a redirection's
 * file is appended to, never replaced.  A device or FIFO is written
 * directly.  The temporaries are removed on SIGINT, SIGTERM, SIGHUP and
 * SIGPIPE (cli_out_signals, also called by the first cli_out_open), and
 * the process then dies of the signal; a signal ignored on entry (nohup, a
 * background job) stays ignored.
 */
#ifndef CLI_OUTPUT_H
#define CLI_OUTPUT_H

#include <stdio.h>
#include <sys/stat.h>

typedef struct {
	FILE *f;      /* write here */
	char *path;   /* the file to replace, NULL when not a file */
	char *tmp;    /* its temporary */
	int fd;       /* held: the descriptor written at the commit, else -1 */
	char *mem;    /* held output */
	size_t memlen;
	int direct;   /* a device or FIFO, written in place */
	int nosync;   /* set by the caller: rename without fsync (batch) */
	int keep;     /* the replaced file's mode (and owner) are in old */
	char *name;   /* the path as given, for messages (NULL: stdout) */
	struct stat old;
} cli_out;

/* Install the signal handlers that remove temporaries; once per run. */
void cli_out_signals(void);

/*
 * An output path given by option opt: NULL or "-" is standard output;
 * "" is a usage error (0 when fine, else a message and EXIT_USAGE).
 */
int cli_out_check(const char *opt, const char *path);

/*
 * 1 when the two paths name the same file (the same device and inode,
 * through links; for files that do not exist yet, the same directory
 * and name), 0 otherwise.
 */
int cli_same_file(const char *a, const char *b);

/* Open an output; 0, or -1 after a message naming the path. */
int cli_out_open(cli_out *o, const char *path);
/* Make it visible: 0 on success; reports its own errors. */
int cli_out_commit(cli_out *o);
/* Discard it: the target is as it was. */
void cli_out_abort(cli_out *o);

#endif
