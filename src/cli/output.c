/*
 * output.c - output that is all or nothing (see output.h).
 */
/* realpath(), fchown() and friends are X/Open interfaces */
#define _XOPEN_SOURCE 700

#include <errno.h>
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

/* A signal ignored on entry stays ignored: `nohup camcal ...` must survive
 * a hangup, and a shell's background job its SIGINT, as with any tool. */
void cli_out_signals(void)
{
	static const int sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGPIPE };
	static int done;

	if (done)
		return;
	done = 1;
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
	if (path == NULL || path[0] != '\0')
		return 0;
	cli_msg("%s: an empty file name (an unset variable?)", opt);
	return EXIT_USAGE;
}

/* The descriptor a path names: /dev/stdout, /dev/fd/N, ...; else -1. */
static int named_fd(const char *path)
{
	static const char *const prefix[] = { "/dev/fd/", "/proc/self/fd/" };
	long n;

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

/* The open standard descriptor (1 or 2) that is the file at path, or -1. */
static int same_as_std(const char *path)
{
	struct stat a, b;

	if (stat(path, &a) != 0)
		return -1;
	for (int fd = 1; fd <= 2; fd++)
		if (fstat(fd, &b) == 0 && a.st_dev == b.st_dev &&
		    a.st_ino == b.st_ino)
			return fd;
	return -1;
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
 * (ELOOP for a loop).
 */
static char *target_of(const char *path)
{
	char *cur = strdup(path), buf[PATH_MAX];

	for (int depth = 0; cur != NULL; depth++) {
		struct stat st;
		ssize_t len;
		char *next;
		if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
			return cur;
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

/* "dir/name" with dir made absolute: a name for files not there yet. */
static char *canonical(const char *path)
{
	const char *slash = strrchr(path, '/');
	char *dir, *real, *out;

	dir = slash ? strndup(path, (size_t)(slash - path) + 1) : strdup(".");
	if (dir == NULL)
		return NULL;
	real = realpath(dir, NULL);
	free(dir);
	if (real == NULL)
		return NULL;
	out = malloc(strlen(real) + strlen(path) + 2);
	if (out != NULL)
		sprintf(out, "%s/%s", real, slash ? slash + 1 : path);
	free(real);
	return out;
}

int cli_same_file(const char *a, const char *b)
{
	struct stat sa, sb;
	char *ta, *tb, *ca = NULL, *cb = NULL;
	int same = 0;

	if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
		return S_ISREG(sa.st_mode) && S_ISREG(sb.st_mode) &&
		       sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
	ta = target_of(a), tb = target_of(b);
	if (ta != NULL && tb != NULL) {
		ca = canonical(ta), cb = canonical(tb);
		same = ca != NULL && cb != NULL && strcmp(ca, cb) == 0;
	}
	free(ta), free(tb), free(ca), free(cb);
	return same;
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
	mask = umask(0); /* mkstemp makes 0600: give 0666 less the umask */
	umask(mask);
	fchmod(fd, o->keep ? o->old.st_mode & 07777 : 0666 & ~mask);
	if (o->keep && geteuid() == 0)
		(void)!fchown(fd, o->old.st_uid, o->old.st_gid);
	o->f = fdopen(fd, "w");
	if (o->f == NULL) {
		cli_msg("%s: %s", o->path, strerror(errno));
		close(fd);
		return -1;
	}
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

int cli_out_open(cli_out *o, const char *path)
{
	struct stat st;
	int fd;

	memset(o, 0, sizeof *o);
	o->fd = -1;
	cli_out_signals();
	if (path == NULL || strcmp(path, "-") == 0)
		return open_held(o, STDOUT_FILENO);
	if ((o->name = strdup(path)) == NULL) {
		cli_msg("out of memory");
		return -1;
	}
	if ((fd = named_fd(path)) >= 0 || (fd = same_as_std(path)) >= 0)
		return open_held(o, fd);
	if ((o->path = target_of(path)) == NULL) {
		cli_msg("%s: %s", path, strerror(errno));
		cli_out_abort(o);
		return -1;
	}
	if (stat(o->path, &st) == 0 && !S_ISREG(st.st_mode)) {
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
	if (stat(o->path, &st) == 0) {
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

static int commit_file(cli_out *o)
{
	int bad = fflush(o->f) != 0 || ferror(o->f);

	if (!bad)
		bad = !o->nosync && fsync(fileno(o->f)) != 0 &&
		      errno != EINVAL;
	if (fclose(o->f) != 0)
		bad = 1;
	o->f = NULL;
	if (!bad && rename(o->tmp, o->path) != 0)
		bad = 1;
	if (bad) {
		cli_msg("%s: write error: %s", o->path, strerror(errno));
		unlink(o->tmp);
	}
	track(o->tmp, 1);
	free(o->path);
	free(o->tmp);
	free(o->name);
	o->path = o->tmp = o->name = NULL;
	return bad ? -1 : 0;
}

int cli_out_commit(cli_out *o)
{
	int bad;

	if (o->fd >= 0)
		return commit_held(o);
	if (o->path != NULL)
		return commit_file(o);
	bad = o->f == NULL || fclose(o->f) != 0;
	if (bad)
		cli_msg("%s: write error: %s", o->name ? o->name : "output",
		        strerror(errno));
	free(o->name);
	memset(o, 0, sizeof *o);
	return bad ? -1 : 0;
}

void cli_out_abort(cli_out *o)
{
	if (o->f != NULL)
		fclose(o->f);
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
