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
	char *iobuf;  /* the temporary's stdio buffer, freed after fclose */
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
 * The outputs outs[0..nout) (NULL: none; "-": standard output) given by
 * the options names[], against each other and the inputs ins[0..nin)
 * ("-": standard input), before anything is read: 0, or a message and
 * EXIT_USAGE for an empty or too long name, an output descriptor that is
 * not open, an output that is an input (the same regular file or FIFO,
 * through links, /dev/stdin and /dev/fd/N; standard input included),
 * two outputs that are one file or descriptor (however spelled, "-" and
 * the file standard output is redirected to included), or a stream read
 * twice ("-" twice, a FIFO under two names).
 */
int cli_out_paths(const char *const *outs, const char *const *names,
                  int nout, const char *const *ins, int nin);

/*
 * A filter's operands (project, unproject): the camera and the input
 * (what names its lines in the message) not both standard input, and
 * standard output neither of them.  -1 when fine, else EXIT_USAGE after
 * a message.
 */
int cli_filter_paths(const char *cam, const char *in, const char *what);

/* Reopen closed standard descriptors on /dev/null, unusable; at start. */
void cli_std_guard(void);

/* Open an output; 0, or -1 after a message naming the path. */
int cli_out_open(cli_out *o, const char *path);
/* Make it visible: 0 on success; reports its own errors. */
int cli_out_commit(cli_out *o);
/*
 * Make v[0..n) visible together: the files' contents are written out
 * first, then devices and standard output, and the files renamed into
 * place last, so that a failure leaves every target file as it was
 * (outputs already on a device or stream cannot be taken back).
 * 0, or -1 after a message; every output is closed either way.
 */
int cli_out_commit_all(cli_out *const *v, int n);
/* Discard it: the target is as it was. */
void cli_out_abort(cli_out *o);

#endif
