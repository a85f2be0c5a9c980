/*
 * output.c - output that is all or nothing (see output.h).
 */
/* realpath(), fchown() and friends are X/Open interfaces */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cmd.h"
#include "output.h"

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

/* ------------------------------------------------------------------ */
/* Temporaries, removed by the signal handler                          */

enum { MAX_TEMPS = 16 };
static char *temps[MAX_TEMPS];

static void block(int how, sigset_t *old)
{
	sigset_t s;

	sigemptyset(&s);
	sigaddset(&s, SIGINT);
	sigaddset(&s, SIGTERM);
	sigaddset(&s, SIGHUP);
	sigaddset(&s, SIGPIPE);
	sigaddset(&s, SIGQUIT);
	sigaddset(&s, SIGALRM);
	sigaddset(&s, SIGUSR1);
	sigaddset(&s, SIGUSR2);
	sigaddset(&s, SIGXCPU);
	sigaddset(&s, SIGVTALRM);
	sigaddset(&s, SIGPROF);
	sigprocmask(how, &s, old);
}

/* Track (or, with forget set, stop tracking) a temporary's name. */
static void track(char *tmp, int forget)
{
	sigset_t old;

	block(SIG_BLOCK, &old);
	for (int i = 0; i < MAX_TEMPS; i++)
		if (forget ? temps[i] == tmp : temps[i] == NULL) {
			temps[i] = forget ? NULL : tmp;
			break;
		}
	sigprocmask(SIG_SETMASK, &old, NULL);
}

static void on_signal(int sig)
{
	for (int i = 0; i < MAX_TEMPS; i++)
		if (temps[i] != NULL)
			unlink(temps[i]); /* async-signal-safe */
	signal(sig, SIG_DFL);
	raise(sig); /* die of it: the shell reports 128 + sig */
}

/*
 * The signals that end a process by default, but SIGXFSZ: ignored, so
 * that a file-size limit (ulimit -f) fails the write with EFBIG and the
 * output is abandoned as on a full disk.  A signal ignored on entry
 * stays ignored: `nohup camcal ...` must survive a hangup, and a shell's
 * background job its SIGINT, as with any tool.
 */
void cli_out_signals(void)
{
	static const int sigs[] = {
		SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT, SIGALRM, SIGUSR1,
		SIGUSR2, SIGXCPU, SIGVTALRM, SIGPROF
	};
	static int done;

	if (done)
		return;
	done = 1;
	signal(SIGXFSZ, SIG_IGN);
	for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
		struct sigaction sa, old;
		if (sigaction(sigs[i], NULL, &old) == 0 &&
		    old.sa_handler == SIG_IGN)
			continue;
		memset(&sa, 0, sizeof sa);
		sa.sa_handler = on_signal;
		sigemptyset(&sa.sa_mask);
		sigaction(sigs[i], &sa, NULL);
	}
}

/* ------------------------------------------------------------------ */
/* Paths                                                               */

int cli_out_check(const char *opt, const char *path)
{
	size_t part = 0;

	if (path == NULL)
		return 0;
	if (path[0] == '\0') {
		cli_msg("%s: an empty file name (an unset variable?)", opt);
		return EXIT_USAGE;
	}
	/* too long a name fails only at the rename, after the work */
	for (const char *p = path; *p; p++)
		if (*p == '/')
			part = 0;
		else if (++part > NAME_MAX)
			break;
	if (part > NAME_MAX || strlen(path) >= PATH_MAX) {
		cli_msg("%s %s: %s", opt, path, strerror(ENAMETOOLONG));
		return EXIT_USAGE;
	}
	return 0;
}

/* Reopen a closed standard descriptor on /dev/null, in the mode that
   makes any use of it fail (as gnulib's stdopen): a closed stderr must
   not become the first temporary, and the messages go into the camera. */
void cli_std_guard(void)
{
	for (int fd = 0; fd <= 2; fd++)
		if (fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
			int nfd = open("/dev/null", fd == 0 ? O_WRONLY
			                                    : O_RDONLY);
			if (nfd >= 0 && nfd != fd) {
				dup2(nfd, fd);
				close(nfd);
			}
		}
}

/* The descriptor a path names: /dev/stdout, /dev/fd/N, ...; else -1. */
static int named_fd(const char *path)
{
	static const char *const prefix[] = { "/dev/fd/", "/proc/self/fd/" };
	long n;

	if (strcmp(path, "/dev/stdin") == 0)
		return 0;
	if (strcmp(path, "/dev/stdout") == 0)
		return 1;
	if (strcmp(path, "/dev/stderr") == 0)
		return 2;
	for (int i = 0; i < 2; i++) {
		size_t len = strlen(prefix[i]);
		if (strncmp(path, prefix[i], len) == 0 &&
		    cli_long(path + len, 0, INT_MAX, &n) == 0)
			return (int)n;
	}
	return -1;
}

/* The file descriptor 1 or 2 is open on, or NULL: asked once, since
   neither is reopened once cli_std_guard has run (a batch asks twice a
   file). */
static const struct stat *std_file(int fd)
{
	static struct stat st[2];
	static int known[2]; /* 0: not asked yet; 1: in st; -1: not open */

	if (known[fd - 1] == 0)
		known[fd - 1] = fstat(fd, &st[fd - 1]) == 0 ? 1 : -1;
	return known[fd - 1] > 0 ? &st[fd - 1] : NULL;
}

/* The open standard descriptor (1 or 2) that is the file a, or -1. */
static int std_of(const struct stat *a)
{
	for (int fd = 1; fd <= 2; fd++) {
		const struct stat *b = std_file(fd);
		if (b != NULL && a->st_dev == b->st_dev && a->st_ino == b->st_ino)
			return fd;
	}
	return -1;
}

/* The process's umask and effective user, asked once (a batch would ask
   for every file). */
static mode_t file_umask(void)
{
	static mode_t mask;
	static int known;

	if (!known) {
		mask = umask(0);
		umask(mask);
		known = 1;
	}
	return mask;
}

static uid_t euid(void)
{
	static uid_t me;
	static int known;

	if (!known) {
		me = geteuid();
		known = 1;
	}
	return me;
}

/* dir/name of a link's target (relative targets are from the link's dir) */
static char *join_link(const char *link, const char *target)
{
	const char *slash = strrchr(link, '/');
	size_t dl = target[0] == '/' || slash == NULL
	                    ? 0 : (size_t)(slash - link) + 1;
	char *s = malloc(dl + strlen(target) + 1);

	if (s != NULL) {
		memcpy(s, link, dl);
		strcpy(s + dl, target);
	}
	return s;
}

/*
 * The file a path names for replacing: itself, or through symbolic links
 * their final target (which need not exist yet).  NULL with errno set
 * (ELOOP for a loop).  *exists: the target is there, its stat(2) in *st.
 */
static char *target_of(const char *path, struct stat *st, int *exists)
{
	char *cur = strdup(path), buf[PATH_MAX];

	for (int depth = 0; cur != NULL; depth++) {
		ssize_t len;
		char *next;
		*exists = lstat(cur, st) == 0;
		if (!*exists || !S_ISLNK(st->st_mode))
			return cur; /* not a link: lstat is stat */
		if (depth == 40) {
			free(cur);
			errno = ELOOP;
			return NULL;
		}
		len = readlink(cur, buf, sizeof buf - 1);
		if (len < 0) {
			free(cur);
			return NULL;
		}
		buf[len] = '\0';
		next = join_link(cur, buf);
		free(cur);
		cur = next;
	}
	return NULL;
}

/*
 * The absolute name of directory dir, or NULL.  The last one is kept: a
 * batch's outputs all lie in one directory, which realpath would walk
 * (a system call a component) for each.
 */
static const char *real_dir(const char *dir)
{
	static char *last, *real;
	char *r, *d;

	if (last != NULL && strcmp(last, dir) == 0)
		return real;
	r = realpath(dir, NULL);
	d = strdup(dir);
	if (r == NULL || d == NULL) {
		free(r);
		free(d);
		return NULL;
	}
	free(last);
	free(real);
	last = d;
	real = r;
	return real;
}

/* "dir/name" with dir made absolute: a name for files not there yet. */
static char *canonical(const char *path)
{
	const char *slash = strrchr(path, '/');
	const char *real;
	char *dir, *out;

	dir = slash ? strndup(path, (size_t)(slash - path) + 1) : strdup(".");
	if (dir == NULL)
		return NULL;
	real = real_dir(dir);
	free(dir);
	if (real == NULL)
		return NULL;
	out = malloc(strlen(real) + strlen(path) + 2);
	if (out != NULL)
		sprintf(out, "%s/%s", real, slash ? slash + 1 : path);
	return out;
}

/* What a name writes to or reads from: enough to tell two apart. */
typedef struct {
	int fd;          /* an output held for this descriptor, else -1 */
	int known;       /* st is the file */
	struct stat st;
	char *name;      /* the canonical name of a file not there yet */
} ident;

/*
 * An output's destination (out set) or an input's source; "-" is
 * standard output or input.  0, or -1 for an output descriptor that is
 * not open.  A name that cannot be resolved stays unknown: opening it
 * reports why.
 */
static int ident_of(const char *path, int out, ident *d)
{
	char *t;

	memset(d, 0, sizeof *d);
	d->fd = -1;
	if (strcmp(path, "-") == 0) {
		d->fd = out ? STDOUT_FILENO : STDIN_FILENO;
	} else if (out && (d->fd = named_fd(path)) < 0) {
		/* the file the path names, through links: a standard
		   descriptor's, an existing file, or a name */
		if ((t = target_of(path, &d->st, &d->known)) == NULL) {
			d->known = 0;
			return 0;
		}
		if (!d->known || (d->fd = std_of(&d->st)) < 0) {
			if (!d->known)
				d->name = canonical(t);
			free(t);
			return 0;
		}
		free(t);
	}
	if (d->fd >= 0) {
		int fl = fcntl(d->fd, F_GETFL);
		d->known = fstat(d->fd, &d->st) == 0;
		if (!out)
			d->fd = -1; /* inputs compare by their files */
		else if (strcmp(path, "-") != 0 &&
		         (fl == -1 || (fl & O_ACCMODE) == O_RDONLY))
			return -1; /* not open, or not for writing (a closed
			              stdout is a write error, as in any tool) */
		return out && !d->known ? -1 : 0;
	}
	d->known = stat(path, &d->st) == 0; /* an input; /dev/stdin too */
	return 0;
}

/* One file: one descriptor, one regular file or FIFO, or one name. */
static int ident_same(const ident *a, const ident *b)
{
	if (a->fd >= 0 && a->fd == b->fd)
		return 1;
	if (a->known && b->known)
		return a->st.st_dev == b->st.st_dev &&
		       a->st.st_ino == b->st.st_ino &&
		       (S_ISREG(a->st.st_mode) || S_ISFIFO(a->st.st_mode));
	return a->name != NULL && b->name != NULL &&
	       strcmp(a->name, b->name) == 0;
}

/* The check of cli_out_paths, on resolved names. */
static int conflicts(const ident *o, const char *const *outs,
                     const char *const *names, int nout, const ident *in,
                     const char *const *ins, int nin)
{
	for (int i = 0; i < nin; i++)
		for (int j = 0; j < i; j++)
			if ((strcmp(ins[i], "-") == 0 && strcmp(ins[j], "-") == 0) ||
			    (ident_same(&in[i], &in[j]) &&
			     !S_ISREG(in[i].st.st_mode))) {
				cli_msg("%s and %s are one stream, which can be "
				        "read once", cli_display_name(ins[j]),
				        cli_display_name(ins[i]));
				return EXIT_USAGE;
			}
	for (int i = 0; i < nout; i++) {
		if (outs[i] == NULL)
			continue;
		for (int j = 0; j < nin; j++)
			if (ident_same(&o[i], &in[j])) {
				cli_msg("%s %s is the input %s: it would be "
				        "replaced", names[i], outs[i],
				        cli_display_name(ins[j]));
				return EXIT_USAGE;
			}
		for (int j = 0; j < i; j++)
			if (outs[j] != NULL && ident_same(&o[i], &o[j])) {
				cli_msg("%s and %s name the same file, %s",
				        names[j], names[i], outs[i]);
				return EXIT_USAGE;
			}
	}
	return 0;
}

/* What two identities share when ident_same finds them one file: a
   descriptor, a file (device and inode), a name; or both are "-" inputs. */
typedef struct {
	int kind;        /* 0 descriptor, 1 file, 2 name, 3 standard input */
	int fd;
	dev_t dev;
	ino_t ino;
	const char *name;
} share_key;

static int key_cmp(const void *pa, const void *pb)
{
	const share_key *a = pa, *b = pb;

	if (a->kind != b->kind)
		return a->kind < b->kind ? -1 : 1;
	if (a->kind == 0 && a->fd != b->fd)
		return a->fd < b->fd ? -1 : 1;
	if (a->kind == 1 && a->dev != b->dev)
		return a->dev < b->dev ? -1 : 1;
	if (a->kind == 1 && a->ino != b->ino)
		return a->ino < b->ino ? -1 : 1;
	return a->kind == 2 ? strcmp(a->name, b->name) : 0;
}

/*
 * 0 when no two of the outputs and inputs share anything that could make
 * them one file, so that conflicts has nothing to find: a batch's
 * thousand files, sorted, rather than a million pairs compared.  1 (let
 * conflicts look) otherwise, or when out of memory.
 */
static int maybe_shared(const ident *o, const char *const *outs, int nout,
                        const ident *in, const char *const *ins, int nin)
{
	size_t m = 0, total = (size_t)nout + (size_t)nin;
	share_key *k = malloc(3 * total * sizeof *k + 1);
	int dup = 0;

	if (k == NULL)
		return 1;
	for (size_t i = 0; i < total; i++) {
		const ident *d = i < (size_t)nout ? &o[i] : &in[i - (size_t)nout];
		share_key z = { 0, 0, 0, 0, NULL };
		if (i < (size_t)nout && outs[i] == NULL)
			continue;
		if (i >= (size_t)nout && strcmp(ins[i - (size_t)nout], "-") == 0)
			z.kind = 3, k[m++] = z;
		if (d->fd >= 0)
			z.kind = 0, z.fd = d->fd, k[m++] = z;
		if (d->known)
			z.kind = 1, z.dev = d->st.st_dev, z.ino = d->st.st_ino,
			k[m++] = z;
		if (d->name != NULL)
			z.kind = 2, z.name = d->name, k[m++] = z;
	}
	qsort(k, m, sizeof *k, key_cmp);
	for (size_t i = 1; i < m && !dup; i++)
		dup = key_cmp(&k[i - 1], &k[i]) == 0;
	free(k);
	return dup;
}

int cli_out_paths(const char *const *outs, const char *const *names,
                  int nout, const char *const *ins, int nin)
{
	ident *o = calloc((size_t)nout + (size_t)nin + 1, sizeof *o);
	ident *in = o + nout;
	int rc = 0;

	if (o == NULL)
		return cli_msg("out of memory"), EXIT_FAIL;
	for (int i = 0; i < nout && rc == 0; i++) {
		if (outs[i] == NULL)
			continue;
		if ((rc = cli_out_check(names[i], outs[i])) == 0 &&
		    ident_of(outs[i], 1, &o[i]) != 0) {
			cli_msg("%s %s: %s", names[i], outs[i],
			        "not a descriptor open for writing");
			rc = EXIT_USAGE;
		}
	}
	for (int i = 0; i < nin && rc == 0; i++)
		(void)ident_of(ins[i], 0, &in[i]);
	if (rc == 0 && maybe_shared(o, outs, nout, in, ins, nin))
		rc = conflicts(o, outs, names, nout, in, ins, nin);
	for (int i = 0; i < nout + nin; i++)
		free(o[i].name);
	free(o);
	return rc;
}

/* ------------------------------------------------------------------ */
/* Opening                                                             */

/* The temporary's name: ".NAME.XXXXXX" beside it, shorter if need be. */
static char *temp_name(const char *path)
{
	const char *slash = strrchr(path, '/');
	size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
	const char *base = path + dirlen;
	char *t = malloc(dirlen + strlen(base) + 16);

	if (t == NULL)
		return NULL;
	if (strlen(base) + 8 <= NAME_MAX)
		sprintf(t, "%.*s.%s.XXXXXX", (int)dirlen, path, base);
	else
		sprintf(t, "%.*s.camcal.XXXXXX", (int)dirlen, path);
	return t;
}

enum { IOBUF = 1 << 16 };

/* A temporary file beside o->path, with the mode the file will have. */
static int open_temp(cli_out *o)
{
	mode_t mask;
	int fd;

	if ((o->tmp = temp_name(o->path)) == NULL) {
		cli_msg("%s: out of memory", o->path);
		return -1;
	}
	fd = mkstemp(o->tmp);
	if (fd < 0) {
		cli_msg("%s: cannot create a file there: %s", o->path,
		        strerror(errno));
		free(o->tmp); /* nothing was created: nothing to remove */
		o->tmp = NULL;
		return -1;
	}
	track(o->tmp, 0);
	/* the owner first: chown clears the set-id bits the mode may have */
	if (o->keep && euid() == 0)
		(void)!fchown(fd, o->old.st_uid, o->old.st_gid);
	mask = file_umask(); /* mkstemp makes 0600: give 0666 less the umask */
	fchmod(fd, o->keep ? o->old.st_mode & 07777 : 0666 & ~mask);
	o->f = fdopen(fd, "w");
	if (o->f == NULL) {
		cli_msg("%s: %s", o->path, strerror(errno));
		close(fd);
		return -1;
	}
	/* one buffer of our size: a camera file is then one write(2), and
	   stdio need not stat the file to size its own */
	if ((o->iobuf = malloc(IOBUF)) != NULL)
		setvbuf(o->f, o->iobuf, _IOFBF, IOBUF);
	return 0;
}

/* Held in memory, written through descriptor fd at the commit. */
static int open_held(cli_out *o, int fd)
{
	o->fd = fd;
	o->f = open_memstream(&o->mem, &o->memlen);
	if (o->f == NULL) {
		cli_msg("out of memory");
		return -1;
	}
	return 0;
}

/* rename(2) over st, another user's file in a sticky directory, fails
   with EPERM: found before the work, not at the commit. */
static int sticky_other(const char *path, const struct stat *st)
{
	const char *slash = strrchr(path, '/');
	char *dir = slash ? strndup(path, (size_t)(slash - path) + 1)
	                  : strdup(".");
	struct stat ds;
	uid_t me = euid();
	int bad;

	if (dir == NULL)
		return 0;
	bad = me != 0 && stat(dir, &ds) == 0 && (ds.st_mode & S_ISVTX) &&
	      st->st_uid != me && ds.st_uid != me;
	free(dir);
	return bad;
}

int cli_out_open(cli_out *o, const char *path)
{
	struct stat st;
	int fd, exists;

	memset(o, 0, sizeof *o);
	o->fd = -1;
	cli_out_signals();
	if (path == NULL || strcmp(path, "-") == 0)
		return open_held(o, STDOUT_FILENO);
	if ((o->name = strdup(path)) == NULL) {
		cli_msg("out of memory");
		return -1;
	}
	if ((fd = named_fd(path)) >= 0)
		return open_held(o, fd);
	if ((o->path = target_of(path, &st, &exists)) == NULL) {
		cli_msg("%s: %s", path, strerror(errno));
		cli_out_abort(o);
		return -1;
	}
	if (exists && (fd = std_of(&st)) >= 0) {
		free(o->path);
		o->path = NULL;
		return open_held(o, fd);
	}
	if (exists && !S_ISREG(st.st_mode)) {
		/* a device or a FIFO is written directly */
		o->f = fopen(o->path, "w");
		free(o->path);
		o->path = NULL;
		if (o->f == NULL) {
			cli_msg("%s: %s", path, strerror(errno));
			cli_out_abort(o);
			return -1;
		}
		o->direct = 1;
		return 0;
	}
	if (exists) {
		/* rename would replace a file we may not write, as cp and
		   a shell's > would not */
		if (access(o->path, W_OK) != 0 && errno == EACCES) {
			cli_msg("%s: %s", path, strerror(EACCES));
			cli_out_abort(o);
			return -1;
		}
		if (sticky_other(o->path, &st)) {
			cli_msg("%s: another user's file in a sticky directory "
			        "(as /tmp): only its owner may replace it", path);
			cli_out_abort(o);
			return -1;
		}
		o->keep = 1;
		o->old = st;
	}
	if (open_temp(o) == 0)
		return 0;
	cli_out_abort(o);
	return -1;
}

/* ------------------------------------------------------------------ */
/* Committing                                                          */

static int write_fd(int fd, const char *p, size_t n)
{
	while (n > 0) {
		ssize_t w = write(fd, p, n);
		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0)
			return -1;
		p += w, n -= (size_t)w;
	}
	return 0;
}

static int commit_held(cli_out *o)
{
	int bad = fclose(o->f) != 0;

	o->f = NULL;
	/* what stdio holds for the same descriptor goes first */
	if (fflush(o->fd == STDERR_FILENO ? stderr : stdout) != 0)
		bad = 1;
	if (!bad)
		bad = write_fd(o->fd, o->mem, o->memlen) != 0;
	if (bad)
		cli_msg("%s: write error: %s", o->name ? o->name
		        : "standard output", strerror(errno));
	free(o->mem);
	free(o->name);
	o->mem = o->name = NULL;
	return bad ? -1 : 0;
}

/* A file's contents on disk, under its temporary name: 0, or -1. */
static int finish_file(cli_out *o)
{
	int bad = fflush(o->f) != 0 || ferror(o->f);

	if (!bad)
		bad = !o->nosync && fsync(fileno(o->f)) != 0 &&
		      errno != EINVAL;
	if (fclose(o->f) != 0)
		bad = 1;
	o->f = NULL;
	if (bad)
		cli_msg("%s: write error: %s", o->path, strerror(errno));
	free(o->iobuf);
	o->iobuf = NULL;
	return bad ? -1 : 0;
}

/* A finished file renamed into place: 0, or -1 (the target as it was). */
static int rename_file(cli_out *o)
{
	int bad = rename(o->tmp, o->path) != 0;

	if (bad) {
		cli_msg("%s: write error: %s", o->path, strerror(errno));
		unlink(o->tmp);
	}
	track(o->tmp, 1);
	free(o->path);
	free(o->tmp);
	free(o->name);
	memset(o, 0, sizeof *o);
	o->fd = -1;
	return bad ? -1 : 0;
}

/* A device, FIFO or held output: what cannot be taken back. */
static int commit_stream(cli_out *o)
{
	int bad;

	if (o->fd >= 0)
		return commit_held(o);
	bad = o->f == NULL || fclose(o->f) != 0;
	if (bad)
		cli_msg("%s: write error: %s", o->name ? o->name : "output",
		        strerror(errno));
	free(o->name);
	memset(o, 0, sizeof *o);
	o->fd = -1;
	return bad ? -1 : 0;
}

/*
 * The files are finished first and renamed last, so that a failure of
 * any output (a full disk, standard output closed or on /dev/full)
 * leaves every replaced file as it was.
 */
int cli_out_commit_all(cli_out *const *v, int n)
{
	int bad = 0;

	for (int i = 0; i < n && !bad; i++)
		if (v[i]->path != NULL)
			bad = finish_file(v[i]) != 0;
	for (int i = 0; i < n && !bad; i++)
		if (v[i]->path == NULL)
			bad = commit_stream(v[i]) != 0;
	for (int i = 0; i < n; i++) {
		if (bad)
			cli_out_abort(v[i]);
		else if (v[i]->path != NULL)
			bad = rename_file(v[i]) != 0;
	}
	return bad ? -1 : 0;
}

int cli_out_commit(cli_out *o)
{
	return cli_out_commit_all(&o, 1);
}

void cli_out_abort(cli_out *o)
{
	if (o->f != NULL)
		fclose(o->f);
	free(o->iobuf);
	free(o->mem);
	if (o->tmp != NULL) {
		unlink(o->tmp);
		track(o->tmp, 1);
	}
	free(o->tmp);
	free(o->path);
	free(o->name);
	memset(o, 0, sizeof *o);
	o->fd = -1;
}

int cli_filter_paths(const char *cam, const char *in, const char *what)
{
	const char *const names[1] = { "standard output" };
	const char *const outs[1] = { "-" };
	const char *const ins[2] = { cam, in };
	int rc;

	if (cli_is_stdin(cam) && cli_is_stdin(in)) {
		cli_msg("the camera and the %s cannot both be standard input",
		        what);
		return EXIT_USAGE;
	}
	rc = cli_out_paths(outs, names, 1, ins, 2);
	return rc != 0 ? rc : -1;
}
