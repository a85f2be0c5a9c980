/*
 * bench.c - camcal's benchmark (`make bench`; see bench/README.md).
 *
 *   build/bench [--camcal PATH] [--sample FILE] [--min-time S]
 *       the whole table, in one run:
 *       1. in-process cc_calibrate for n = 6 ... 10^6 synthetic points and
 *          three configurations, each size in a forked child whose peak
 *          RSS comes from wait4();
 *       2. whole-process wall time of `camcal calibrate` on the sample
 *          and of `camcal --version`, against /bin/true;
 *       3. batch throughput: one `camcal calibrate -O DIR` call on 1000
 *          inputs of 500 points;
 *       4. 10^6 points end to end (parse + calibrate + write), wall time and
 *          peak RSS.
 *       5. joint calibration of 3, 20 and 200 views of a board;
 *       r. a rig of 2 and 4 cameras, 20 instants of a board;
 *       6. with --release OLD_CAMCAL OLD_BENCH (bench/release.sh): the
 *          current binary against the previous release's, as new/old
 *          ratios measured in the same run, interleaved.
 *       7. the time per calibration of each lens model (fp, brown,
 *          rational with thin-prism and tilt terms, fisheye).
 *       8. --ransac in-process on 2000, 20000 and 200000 points with 80%
 *          outliers: time, samples drawn, the sequential test's work.
 *       9. small machines: the static binary's start-up, memory, streams.
 *       l. limits: the LM's time, instructions and cycles per point and
 *          evaluation (brown k1 k2, 10^5 points), the analytic flop count,
 *          a peak kernel and the share of it the LM reaches.
 *   build/bench --one FILE [--min-time S]
 *       in-process median time and RMS of one calibration of FILE with
 *       brown k1 k2, zero skew (the model OpenCV's calibrateCamera fits);
 *       one key=value line, read by bench/compare_opencv.py.
 *   build/bench --one-joint FILE... [--min-time S]
 *       the same for a joint calibration, a view a file.
 *   build/bench --limits-one lm|lin N
 *       section l's calibration once, for bench/count_ops.py.
 *
 * All data are synthetic and seeded: the same binary prints the same
 * numbers except for the times.  Times are CLOCK_MONOTONIC.
 */
#define _DEFAULT_SOURCE /* wait4(), struct rusage in <sys/wait.h> */

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <stdint.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
/* the kernel's header has C11 anonymous unions */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#include <linux/perf_event.h>
#pragma GCC diagnostic pop
#endif

#include "camcal.h"
#include "robust.h" /* section 8: what RANSAC's test did */
#include "testutil.h"

#define MB 1e6 /* decimal megabytes throughout */

/* Targets printed next to the figures. */
#define T_N500_BROWN_MS 0.3
#define T_PROC_MS       3.0
#define T_1E6_WALL_S    1.0  /* parse + calibrate + write */
#define T_1E6_RSS_MB    (2 * 40e6 / MB + 32) /* 2 x parsed bytes + 32 MB */
#define T_BATCH_PER_S   2500.0 /* on one core */
#define T_JOINT200_MS   100.0  /* section 5, 200 views */

static const char *camcal_path = "./camcal";
static const char *sample_path = "data/sample.txt";
static double min_time = 0.2; /* seconds of repeats per in-process cell */
static char tmpdir[4096];
static const char *only = NULL; /* --only LIST: the sections to run */

static int want(int section)
{
	return only == NULL || strchr(only, '0' + section) != NULL;
}

static double now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
	qsort(v, n, sizeof *v, cmp_double);
	return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/* "12.3 us", "1.234 ms", "2.345 s" in a 12-character field. */
static const char *fmt_time(double s, char *buf)
{
	if (s < 1e-3)
		sprintf(buf, "%8.2f us", s * 1e6);
	else if (s < 1)
		sprintf(buf, "%8.3f ms", s * 1e3);
	else
		sprintf(buf, "%8.3f s ", s);
	return buf;
}

static const char *verdict(int ok)
{
	return ok ? "PASS" : "FAIL";
}

static void *xmalloc(size_t n)
{
	void *p = malloc(n ? n : 1);

	if (p == NULL) {
		fprintf(stderr, "bench: out of memory (%zu bytes)\n", n);
		exit(1);
	}
	return p;
}

/* ------------------------------------------------------------------ */
/* Synthetic data                                                      */

#define SIZE 100.0 /* half-width of the point box, world units */
#define NOISE 0.2  /* pixel noise sigma */

/*
 * The benchmark camera: tu_camera with a fixed seed, square pixels (so that
 * the n = 6 fits, which tie alpha to beta, fit the true model), mild
 * barrel distortion in the brown model.
 */
static void bench_camera(cc_camera *cam)
{
	tu_rng r;

	tu_seed(&r, 20240613);
	tu_camera(&r, 0, SIZE, cam);
	cam->in.beta = cam->in.alpha;
	cam->dist.model = CC_DIST_BROWN;
	cam->dist.nrad = 2;
	cam->dist.k[0] = -0.10;
	cam->dist.k[1] = 0.02;
}

/*
 * Six well-spread points in [-1, 1]^3: no four of them are coplanar (the
 * smallest |det| of the three edge vectors over all 15 quadruples is 1.1).
 */
static const double SIX[6][3] = {
	{ 0.14, -0.92, 0.64 }, { 0.96, 0.96, 0.66 }, { -0.92, -0.77, 0.96 },
	{ 0.08, -0.78, -0.99 }, { -0.77, 0.76, -0.40 }, { 0.49, 0.87, -0.29 }
};

static int six_points(const cc_camera *cam, cc_corr *out)
{
	tu_rng r;

	tu_seed(&r, 6);
	for (int i = 0; i < 6; i++) {
		double P[3] = { SIX[i][0] * SIZE, SIX[i][1] * SIZE,
		                SIX[i][2] * SIZE }, p[2];
		if (cc_project(cam, P, p) != CC_OK)
			return -1;
		out[i].X = P[0], out[i].Y = P[1], out[i].Z = P[2];
		out[i].x = p[0] + NOISE * tu_gauss(&r);
		out[i].y = p[1] + NOISE * tu_gauss(&r);
	}
	return 0;
}

/* n points of the benchmark camera (the first n of one seeded stream). */
static cc_corr *bench_points(size_t n)
{
	cc_camera cam;
	cc_corr *p = xmalloc(n * sizeof *p);
	tu_rng r;

	bench_camera(&cam);
	if (n == 6) {
		if (six_points(&cam, p) != 0)
			goto bad;
		return p;
	}
	tu_seed(&r, 1);
	if (tu_points(&r, &cam, SIZE, n, NOISE, p) != 0)
		goto bad;
	return p;
bad:
	fprintf(stderr, "bench: a synthetic point could not be projected\n");
	exit(1);
}

/* ------------------------------------------------------------------ */
/* In-process timing                                                   */

typedef struct {
	const char *name;
	int nonlinear;
	cc_dist_model dist;
	int nrad;
} config;

static const config CONFIGS[] = {
	{ "linear only", 0, CC_DIST_NONE, 0 },
	{ "linear + LM fp q=2", 1, CC_DIST_FP, 2 },
	{ "linear + LM brown k1 k2", 1, CC_DIST_BROWN, 2 },
};
enum { NCONF = sizeof CONFIGS / sizeof CONFIGS[0] };

typedef struct {
	int status;       /* cc_status of the calibration */
	int nfree;        /* free parameters of the LM (0: linear) */
	unsigned fix;     /* CC_FIX_* used */
	long runs;
	double med, min;  /* seconds per calibration */
	int iterations;   /* LM trial steps */
	double rms;       /* px, final */
	char msg[512];    /* the error message when status != CC_OK */
} cell;

static cc_calib_opts config_opts(const config *c, size_t n)
{
	cc_calib_opts o = cc_calib_default_opts();

	o.nonlinear = c->nonlinear;
	if (c->nonlinear) {
		o.dist = c->dist;
		o.nrad = c->nrad;
		/*
		 * 13 free parameters need 2n > 13 residuals: at n = 6 (12
		 * residuals) tie alpha to beta and fix the skew, leaving 11.
		 */
		if (2 * n <= 13)
			o.fix = CC_FIX_SKEW | CC_FIX_RATIO;
	}
	return o;
}

/*
 * Median time of cc_calibrate(pts, n, o): one untimed warm-up (small n),
 * then at least 3 timed runs and at least min_time seconds of them.
 */
static void time_calib(const cc_corr *pts, size_t n, const cc_calib_opts *o,
                       double mintime, cell *c)
{
	cc_calib *out = xmalloc(sizeof *out);
	size_t cap = 1024;
	double *t = xmalloc(cap * sizeof *t), total = 0;
	cc_error err;
	long runs = 0;

	memset(c, 0, sizeof *c);
	c->fix = o->fix;
	memset(&err, 0, sizeof err);
	if (n < 100000) {
		c->status = cc_calibrate(pts, n, o, out, &err);
		if (c->status != CC_OK)
			goto fail;
	}
	while (runs < 3 || total < mintime) {
		double t0 = now(), dt;
		memset(&err, 0, sizeof err);
		c->status = cc_calibrate(pts, n, o, out, &err);
		dt = now() - t0;
		if (c->status != CC_OK)
			goto fail;
		if ((size_t)runs == cap)
			t = realloc(t, (cap *= 2) * sizeof *t);
		if (t == NULL) {
			fprintf(stderr, "bench: out of memory\n");
			exit(1);
		}
		t[runs++] = dt;
		total += dt;
	}
	c->runs = runs;
	c->min = t[0];
	for (long i = 1; i < runs; i++)
		if (t[i] < c->min)
			c->min = t[i];
	c->med = median(t, (size_t)runs);
	c->nfree = out->nonlinear ? out->nfree : 0;
	c->iterations = out->nonlinear ? out->lm.iterations : 0;
	c->rms = out->final.rms;
	free(t);
	free(out);
	return;
fail:
	snprintf(c->msg, sizeof c->msg, "%s", err.msg[0] ? err.msg
	                                                  : cc_strerror(c->status));
	free(t);
	free(out);
}

/* ------------------------------------------------------------------ */
/* Child processes                                                     */

typedef struct {
	double wall;   /* seconds, fork to reaped */
	long maxrss;   /* KiB, ru_maxrss of the child */
	double cpu;    /* seconds of CPU, user + system, of the child */
	int status;    /* wait status */
} proc;

static int proc_ok(const proc *p)
{
	return WIFEXITED(p->status) && WEXITSTATUS(p->status) == 0;
}

static void proc_describe(const proc *p, char *buf, size_t len)
{
	if (WIFEXITED(p->status) && WEXITSTATUS(p->status) == 127)
		snprintf(buf, len, "exit status 127: could not be executed");
	else if (WIFEXITED(p->status))
		snprintf(buf, len, "exit status %d", WEXITSTATUS(p->status));
	else if (WIFSIGNALED(p->status))
		snprintf(buf, len, "killed by signal %d", WTERMSIG(p->status));
	else
		snprintf(buf, len, "wait status %d", p->status);
}

static void reap(pid_t pid, double t0, proc *p)
{
	struct rusage ru;

	while (wait4(pid, &p->status, 0, &ru) < 0) {
		if (errno != EINTR) {
			perror("bench: wait4");
			exit(1);
		}
	}
	p->wall = now() - t0;
	p->maxrss = ru.ru_maxrss;
	p->cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
	         (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/*
 * fork + exec argv (argv[0] a path), wait4.  one_thread sets
 * OPENBLAS_NUM_THREADS=1 in the child; stdout goes to /dev/null.
 */
static void run_exec(char *const argv[], int one_thread, proc *p)
{
	double t0;
	pid_t pid;

	fflush(NULL);
	t0 = now();
	pid = fork();
	if (pid < 0) {
		perror("bench: fork");
		exit(1);
	}
	if (pid == 0) {
		int fd = open("/dev/null", O_WRONLY);
		if (fd >= 0)
			dup2(fd, STDOUT_FILENO);
		if (one_thread)
			setenv("OPENBLAS_NUM_THREADS", "1", 1);
		else
			unsetenv("OPENBLAS_NUM_THREADS");
		execv(argv[0], argv);
		_exit(127);
	}
	reap(pid, t0, p);
}

/*
 * Run fn(arg, fd) in a forked child that writes `len` bytes of results to
 * the pipe fd; read them into res.  Returns 0 when the child exited 0 and
 * wrote everything.
 */
static int run_child(void (*fn)(const void *arg, int fd), const void *arg,
                     void *res, size_t len, proc *p)
{
	int fds[2];
	size_t got = 0;
	double t0;
	pid_t pid;

	if (pipe(fds) != 0) {
		perror("bench: pipe");
		exit(1);
	}
	fflush(NULL);
	t0 = now();
	pid = fork();
	if (pid < 0) {
		perror("bench: fork");
		exit(1);
	}
	if (pid == 0) {
		close(fds[0]);
		fn(arg, fds[1]);
		_exit(0);
	}
	close(fds[1]);
	while (got < len) {
		ssize_t k = read(fds[0], (char *)res + got, len - got);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			break;
		got += (size_t)k;
	}
	close(fds[0]);
	reap(pid, t0, p);
	return proc_ok(p) && got == len ? 0 : -1;
}

static void write_all(int fd, const void *buf, size_t len)
{
	const char *b = buf;

	while (len > 0) {
		ssize_t k = write(fd, b, len);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			_exit(1);
		b += k, len -= (size_t)k;
	}
}

/* ------------------------------------------------------------------ */
/* 1. In-process scaling                                               */

static void child_idle(const void *arg, int fd)
{
	char c = 0;

	(void)arg;
	write_all(fd, &c, 1);
}

static void child_size(const void *arg, int fd)
{
	size_t n = *(const size_t *)arg;
	cc_corr *pts = bench_points(n);
	cell cells[NCONF];

	for (int k = 0; k < NCONF; k++) {
		cc_calib_opts o = config_opts(&CONFIGS[k], n);
		time_calib(pts, n, &o, min_time, &cells[k]);
	}
	write_all(fd, cells, sizeof cells);
	free(pts);
}

static void section_inprocess(void)
{
	static const size_t sizes[] = { 6, 50, 500, 5000, 50000, 500000,
	                                1000000 };
	cc_camera cam;
	proc idle;
	char c, b1[64], b2[32];
	int n500_ok = -1;
	double n500 = 0;

	bench_camera(&cam);
	printf("== 1. In-process cc_calibrate, per calibration\n");
	printf("   Synthetic data: one camera (tu_camera seed 20240613, alpha = "
	       "beta = %.1f px,\n", cam.in.alpha);
	printf("   brown k1 = %.2f, k2 = %.2f), points uniform in [-%g, %g]^3 "
	       "(seed 1), noise %.1f px;\n", cam.dist.k[0], cam.dist.k[1],
	       SIZE, SIZE, NOISE);
	printf("   n = 6: fixed well-spread points (no 4 coplanar).  Median "
	       "of >= 3 runs and >= %.2f s\n", min_time);
	printf("   per cell, after one warm-up run (n < 1e5).  p = free LM "
	       "parameters.  Each size runs\n");
	printf("   in its own forked child; peak RSS = ru_maxrss from "
	       "wait4(), the child's whole process.\n");
	if (run_child(child_idle, NULL, &c, 1, &idle) != 0) {
		fprintf(stderr, "bench: the idle child failed\n");
		exit(1);
	}
	printf("   An idle forked child (no data) peaks at %.1f MB: that "
	       "baseline is inside every RSS figure.\n\n", idle.maxrss * 1024 / MB);
	printf("  %9s  %-24s %3s %7s %12s %12s %5s %8s  %9s %9s\n", "n",
	       "configuration", "p", "runs", "time/calib", "time/point", "iter",
	       "rms_px", "peak RSS", "40 B/pt");
	for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
		size_t n = sizes[s];
		cell cells[NCONF];
		proc p;
		int rc = run_child(child_size, &n, cells, sizeof cells, &p);

		if (rc != 0) {
			proc_describe(&p, b1, sizeof b1);
			printf("  %9zu  the child failed (%s)\n", n, b1);
			continue;
		}
		for (int k = 0; k < NCONF; k++) {
			const cell *ce = &cells[k];
			char rss[16] = "", pb[16] = "";
			if (k == 0) {
				snprintf(rss, sizeof rss, "%6.1f MB", p.maxrss * 1024 / MB);
				snprintf(pb, sizeof pb, "%6.2f MB", n * 40 / MB);
			}
			if (ce->status != CC_OK) {
				printf("  %9zu  %-24s %3s %7s %12s %12s %5s %8s  %9s %9s\n"
				       "             n/a: %s: %s\n", n, CONFIGS[k].name,
				       "-", "-", "n/a", "n/a", "-", "-", rss, pb,
				       cc_strerror((cc_status)ce->status), ce->msg);
				continue;
			}
			printf("  %9zu  %-24s %3s %7ld %12s %9.1f ns %5d %8.4f  %9s "
			       "%9s\n", n, CONFIGS[k].name,
			       ce->nfree ? (sprintf(b2, "%d", ce->nfree), b2) : "-",
			       ce->runs, fmt_time(ce->med, b1),
			       ce->med / (double)n * 1e9, ce->iterations, ce->rms,
			       rss, pb);
			if (ce->fix & CC_FIX_RATIO)
				printf("             (p = %d: 2n = %zu residuals cannot "
				       "fit the 13 parameters, so zero skew and unit "
				       "aspect)\n", ce->nfree, 2 * n);
			if (n == 500 && k == 2)
				n500 = ce->med, n500_ok = ce->med * 1e3 <= T_N500_BROWN_MS;
		}
	}
	printf("\n   target: n = 500, linear + LM brown k1 k2 <= %.1f ms "
	       "in-process: ", T_N500_BROWN_MS);
	if (n500_ok < 0)
		printf("n/a\n\n");
	else
		printf("%.3f ms  %s\n\n", n500 * 1e3, verdict(n500_ok));
}

/* ------------------------------------------------------------------ */
/* 2. Whole process on the sample                                      */

static int exists_exec(const char *path)
{
	return access(path, X_OK) == 0;
}

static void section_process(void)
{
	enum { RUNS = 101 };
	char out[4200], b1[64], b2[32];
	char *cal[] = { (char *)camcal_path, "calibrate", (char *)sample_path,
	                "-o", out, NULL };
	char *ver[] = { (char *)camcal_path, "--version", NULL };
	char *tru[] = { "/bin/true", NULL };
	struct { const char *what; char **argv; int one; } rows[] = {
		{ "/bin/true (fork/exec floor)", tru, 0 },
		{ "camcal --version (start-up)", ver, 0 },
		{ "camcal calibrate sample", cal, 0 },
	};
	enum { NR = sizeof rows / sizeof rows[0] };
	double t[NR][RUNS], med[NR], mn[NR];
	long rss[NR] = { 0 };

	snprintf(out, sizeof out, "%s/x.yaml", tmpdir);
	printf("== 2. Whole process: `%s calibrate %s -o %s`\n", camcal_path,
	       sample_path, out);
	printf("   fork + exec + wait4, wall time, median of %d runs per row "
	       "(rows interleaved,\n   one warm-up round first); stdout to "
	       "/dev/null.\n\n", RUNS);
	for (int round = -1; round < RUNS; round++)
		for (int r = 0; r < NR; r++) {
			proc p;
			run_exec(rows[r].argv, rows[r].one, &p);
			if (!proc_ok(&p)) {
				proc_describe(&p, b1, sizeof b1);
				printf("   %s failed (%s)\n\n", rows[r].what, b1);
				unlink(out);
				return;
			}
			if (round >= 0)
				t[r][round] = p.wall;
			if (p.maxrss > rss[r])
				rss[r] = p.maxrss;
		}
	unlink(out);
	printf("   %-50s %12s %12s %9s\n", "command", "median", "min",
	       "peak RSS");
	for (int r = 0; r < NR; r++) {
		mn[r] = t[r][0];
		for (int i = 1; i < RUNS; i++)
			mn[r] = t[r][i] < mn[r] ? t[r][i] : mn[r];
		med[r] = median(t[r], RUNS);
		printf("   %-50s %12s %12s %6.1f MB\n", rows[r].what,
		       fmt_time(med[r], b1), fmt_time(mn[r], b2),
		       rss[r] * 1024 / MB);
	}
	printf("\n   start-up over the fork/exec floor (--version - /bin/true): "
	       "%s median\n", fmt_time(med[1] - med[0], b1));
	printf("   calibration over start-up (calibrate - --version): %s "
	       "median\n", fmt_time(med[2] - med[1], b1));
	printf("   target: whole process on the sample <= %.1f ms: %.3f ms  "
	       "%s\n\n", T_PROC_MS, med[2] * 1e3,
	       verdict(med[2] * 1e3 <= T_PROC_MS));
}

/* ------------------------------------------------------------------ */
/* Writing inputs                                                      */

static int write_points(const char *path, const cc_corr *p, size_t n)
{
	FILE *f = fopen(path, "w");

	if (f == NULL)
		return -1;
	fprintf(f, "# camcal bench: synthetic X Y Z x y\n");
	for (size_t i = 0; i < n; i++)
		fprintf(f, "%.6f %.6f %.6f %.6f %.6f\n", p[i].X, p[i].Y, p[i].Z,
		        p[i].x, p[i].y);
	return fclose(f);
}

/* ------------------------------------------------------------------ */
/* 3. Batch                                                            */

enum { NBATCH = 1000, NBATCH_PTS = 500 };

static int batch_camera(int i, cc_camera *cam)
{
	tu_rng r;

	tu_seed(&r, 7000 + (uint64_t)i);
	tu_camera(&r, 0, SIZE, cam);
	cam->dist.model = CC_DIST_FP;
	cam->dist.nrad = 2;
	cam->dist.k[0] = tu_uniform(&r, 0, 0.2);
	cam->dist.k[1] = tu_uniform(&r, 0, 0.05);
	return 0;
}

/*
 * The batch inputs (also section 6's): NBATCH files of NBATCH_PTS points in
 * tmpdir, and argv = { camcal, "calibrate", "-O", outdir, f1 ... fN, NULL }
 * with argv[0] and argv[3] left for the caller.  *bytes: the input size.
 */
static char **batch_setup(long *bytes)
{
	char **argv = xmalloc((NBATCH + 5) * sizeof *argv);
	cc_corr *p = xmalloc(NBATCH_PTS * sizeof *p);

	*bytes = 0;
	argv[1] = "calibrate";
	argv[2] = "-O";
	for (int i = 0; i < NBATCH; i++) {
		cc_camera cam;
		tu_rng r;
		struct stat st;
		char *path = xmalloc(strlen(tmpdir) + 32);

		sprintf(path, "%s/b%04d.txt", tmpdir, i);
		batch_camera(i, &cam);
		tu_seed(&r, 9000 + (uint64_t)i);
		if (tu_points(&r, &cam, SIZE, NBATCH_PTS, NOISE, p) != 0 ||
		    write_points(path, p, NBATCH_PTS) != 0) {
			fprintf(stderr, "bench: cannot write %s\n", path);
			exit(1);
		}
		if (stat(path, &st) == 0)
			*bytes += (long)st.st_size;
		argv[4 + i] = path;
	}
	argv[4 + NBATCH] = NULL;
	free(p);
	return argv;
}

/* TMP/name, created, for the batch outputs. */
static void batch_outdir(const char *name, char *buf, size_t len)
{
	snprintf(buf, len, "%s/%s", tmpdir, name);
	if (mkdir(buf, 0700) != 0 && errno != EEXIST) {
		perror(buf);
		exit(1);
	}
}

/* Remove the outputs that a batch call wrote to outdir, and outdir. */
static void batch_clear(const char *outdir)
{
	for (int i = 0; i < NBATCH; i++) {
		char o[4300];
		snprintf(o, sizeof o, "%s/b%04d.yaml", outdir, i);
		unlink(o);
	}
	rmdir(outdir);
}

static void batch_free(char **argv)
{
	for (int i = 0; i < NBATCH; i++) {
		unlink(argv[4 + i]);
		free(argv[4 + i]);
	}
	free(argv);
}

static void section_batch(void)
{
	enum { ROUNDS = 3 };
	char outdir[4200], b1[64], b2[32];
	char **argv;
	double t[ROUNDS], cpu[ROUNDS], med;
	long bytes;

	printf("== 3. Batch: one `camcal calibrate -O DIR f1 ... f%d` call, "
	       "%d points each\n", NBATCH, NBATCH_PTS);
	printf("   %d different cameras (tu_camera seeds 7000..%d, fp "
	       "distortion kappa1 in [0, 0.2],\n   kappa2 in [0, 0.05]), noise "
	       "%.1f px, default options (linear + LM fp q=2);\n   the summary "
	       "on stdout to /dev/null.  %d calls, median.\n\n", NBATCH,
	       7000 + NBATCH - 1, NOISE, ROUNDS);
	batch_outdir("out", outdir, sizeof outdir);
	argv = batch_setup(&bytes);
	argv[0] = (char *)camcal_path;
	argv[3] = outdir;
	for (int k = 0; k < ROUNDS; k++) {
		proc pr;
		run_exec(argv, 0, &pr);
		if (!proc_ok(&pr)) {
			proc_describe(&pr, b1, sizeof b1);
			printf("   the batch failed (%s)\n\n", b1);
			goto out;
		}
		t[k] = pr.wall;
		cpu[k] = pr.cpu;
		printf("   call %d: %s  (%.0f calibrations/s, %.0f per CPU second, "
		       "peak RSS %.1f MB)\n", k + 1, fmt_time(pr.wall, b1),
		       NBATCH / pr.wall, NBATCH / pr.cpu, pr.maxrss * 1024 / MB);
	}
	med = median(t, ROUNDS);
	printf("   inputs: %.1f MB in %d files; median %s per call = %s per "
	       "calibration\n", bytes / MB, NBATCH, fmt_time(med, b1),
	       fmt_time(med / NBATCH, b2));
	printf("   camcal is single-threaded: the call runs on one core "
	       "(CPU time / wall, median: %.2f)\n", median(cpu, ROUNDS) / med);
	printf("   target: batch >= %.0f calibrations/s on one core (wall): "
	       "%.0f/s  %s\n\n", T_BATCH_PER_S, NBATCH / med,
	       verdict(NBATCH / med >= T_BATCH_PER_S));
out:
	batch_clear(outdir);
	batch_free(argv);
}

/* ------------------------------------------------------------------ */
/* 4. 10^6 points end to end                                           */

typedef struct {
	int status;
	size_t n;
	double t_load, t_calib; /* seconds */
	double rms;
	int iterations;
	char msg[512];
} e2e;

/* In-process breakdown: cc_points_load, then cc_calibrate (defaults). */
static void child_e2e(const void *arg, int fd)
{
	const char *path = arg;
	cc_points pts = { 0 };
	cc_calib *c = xmalloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	cc_error err;
	e2e r;
	double t0;

	memset(&r, 0, sizeof r);
	memset(&err, 0, sizeof err);
	t0 = now();
	r.status = cc_points_load(path, &pts, &err);
	r.t_load = now() - t0;
	r.n = pts.n;
	if (r.status == CC_OK) {
		t0 = now();
		r.status = cc_calibrate(pts.p, pts.n, &o, c, &err);
		r.t_calib = now() - t0;
		r.rms = c->final.rms;
		r.iterations = c->lm.iterations;
	}
	snprintf(r.msg, sizeof r.msg, "%s", err.msg);
	write_all(fd, &r, sizeof r);
	cc_points_free(&pts);
	free(c);
}

static void section_million(void)
{
	enum { N = 1000000, CHUNK = 10000, ROUNDS = 3 };
	char path[4200], out[4200], b1[64], b2[32];
	char *argv[] = { (char *)camcal_path, "calibrate", path, "-o", out,
	                 NULL };
	cc_corr *p = xmalloc(CHUNK * sizeof *p);
	cc_camera cam;
	tu_rng r;
	FILE *f;
	struct stat st;
	double t[ROUNDS], med, rss_mb, tw;
	long rss = 0;
	proc pr;
	e2e br;

	snprintf(path, sizeof path, "%s/million.txt", tmpdir);
	snprintf(out, sizeof out, "%s/million.yaml", tmpdir);
	printf("== 4. n = 10^6 end to end: `camcal calibrate FILE -o OUT` "
	       "(parse + calibrate + write)\n");
	/* the section-1 camera and point stream, written as %.6f */
	bench_camera(&cam);
	tu_seed(&r, 1);
	tw = now();
	f = fopen(path, "w");
	if (f == NULL) {
		perror(path);
		exit(1);
	}
	fprintf(f, "# camcal bench: %d synthetic points X Y Z x y\n", N);
	for (int done = 0; done < N; done += CHUNK) {
		if (tu_points(&r, &cam, SIZE, CHUNK, NOISE, p) != 0) {
			fprintf(stderr, "bench: projection failed\n");
			exit(1);
		}
		for (int i = 0; i < CHUNK; i++)
			fprintf(f, "%.6f %.6f %.6f %.6f %.6f\n", p[i].X, p[i].Y,
			        p[i].Z, p[i].x, p[i].y);
	}
	if (fclose(f) != 0 || stat(path, &st) != 0) {
		perror(path);
		exit(1);
	}
	tw = now() - tw;
	free(p);
	printf("   input: %d points, %.1f MB of text (%.1f B/line), written "
	       "in %.2f s (not timed below)\n", N, st.st_size / MB,
	       (double)st.st_size / N, tw);
	printf("   default options (linear + LM fp q=2); %d runs, median wall; "
	       "peak RSS = max ru_maxrss\n\n", ROUNDS);
	for (int k = 0; k < ROUNDS; k++) {
		run_exec(argv, 0, &pr);
		if (!proc_ok(&pr)) {
			proc_describe(&pr, b1, sizeof b1);
			printf("   camcal failed (%s)\n\n", b1);
			goto out;
		}
		t[k] = pr.wall;
		rss = pr.maxrss > rss ? pr.maxrss : rss;
		printf("   run %d: wall %s, peak RSS %.1f MB\n", k + 1,
		       fmt_time(pr.wall, b1), pr.maxrss * 1024 / MB);
	}
	med = median(t, ROUNDS);
	rss_mb = rss * 1024 / MB;
	if (run_child(child_e2e, path, &br, sizeof br, &pr) == 0 &&
	    br.status == CC_OK)
		printf("   in-process breakdown (forked child): cc_points_load "
		       "%s (%.0f ns/point), cc_calibrate %s\n   (%d LM "
		       "iterations, rms %.4f px); child peak RSS %.1f MB\n",
		       fmt_time(br.t_load, b1), br.t_load / N * 1e9,
		       fmt_time(br.t_calib, b2), br.iterations, br.rms,
		       pr.maxrss * 1024 / MB);
	else
		printf("   in-process breakdown failed: %s\n", br.msg);
	printf("   parsed points: %.1f MB (40 B/point); RSS / parsed = %.2f\n",
	       N * 40 / MB, rss_mb / (N * 40 / MB));
	printf("   target: wall <= %.1f s, parsing included: %.3f s  %s\n",
	       T_1E6_WALL_S, med, verdict(med <= T_1E6_WALL_S));
	printf("   target: RSS <= 2 x parsed bytes + 32 MB = 2 x 40 MB + 32 MB "
	       "= %.0f MB: %.1f MB  %s\n\n", T_1E6_RSS_MB, rss_mb,
	       verdict(rss_mb <= T_1E6_RSS_MB));
out:
	unlink(path);
	unlink(out);
}

/* ------------------------------------------------------------------ */
/* 6. Against the previous release (bench/release.sh)                 */

#define T_REL_ONE   1.1 /* in-process, new/old time, at most */
#define T_REL_PROC  1.3 /* whole process, new/old time, at most */
#define T_REL_BATCH 0.9 /* batch, new/old calibrations/s, at least */

static const char *old_camcal, *old_bench; /* --release OLD_CAMCAL OLD_BENCH */
static const char *self_path;              /* this binary, for its --one */

/*
 * fork + exec argv with stdout into buf (NUL-terminated, the rest
 * dropped); stderr is left alone so that a failing child explains itself.
 */
static void run_capture(char *const argv[], char *buf, size_t len, proc *p)
{
	int fds[2];
	size_t got = 0;
	double t0;
	pid_t pid;

	if (pipe(fds) != 0) {
		perror("bench: pipe");
		exit(1);
	}
	fflush(NULL);
	t0 = now();
	if ((pid = fork()) < 0) {
		perror("bench: fork");
		exit(1);
	}
	if (pid == 0) {
		close(fds[0]);
		dup2(fds[1], STDOUT_FILENO);
		execv(argv[0], argv);
		_exit(127);
	}
	close(fds[1]);
	for (;;) {
		char junk[256];
		int room = got + 1 < len;
		ssize_t k = read(fds[0], room ? buf + got : junk,
		                 room ? len - 1 - got : sizeof junk);
		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0)
			break;
		got += room ? (size_t)k : 0;
	}
	buf[got] = '\0';
	close(fds[0]);
	reap(pid, t0, p);
}

/* The number after " key=" in a --one line; NAN when it is not there. */
static double one_value(const char *line, const char *key)
{
	char pat[64];
	const char *s;

	snprintf(pat, sizeof pat, " %s=", key);
	s = strstr(line, pat);
	return s ? strtod(s + strlen(pat), NULL) : NAN;
}

typedef struct {
	double ms;  /* median_ms of the child's --one */
	double rms; /* rms_px, to show that both fit the same camera */
	int iterations;
	char why[128]; /* why it failed, when ms is NAN */
} one_fig;

/* `bench --one SAMPLE --min-time S` in a child: its median_ms and fit. */
static void one_child(const char *bench, one_fig *f)
{
	char mt[32], line[4096];
	char *argv[] = { (char *)bench, "--one", (char *)sample_path,
	                 "--min-time", mt, NULL };
	proc p;

	snprintf(mt, sizeof mt, "%g", min_time);
	run_capture(argv, line, sizeof line, &p);
	f->ms = one_value(line, "median_ms");
	f->rms = one_value(line, "rms_px");
	f->iterations = (int)one_value(line, "iterations");
	f->why[0] = '\0';
	if (!proc_ok(&p))
		proc_describe(&p, f->why, sizeof f->why);
	else if (!isfinite(f->ms))
		snprintf(f->why, sizeof f->why, "no median_ms in its output");
	if (f->why[0])
		f->ms = NAN;
}

/* One row of the table: what, new, old, new/old, target, verdict. */
static void release_row(const char *what, const char *nw, const char *old,
                        double ratio, const char *target, const char *v)
{
	printf("   %-34s %12s %12s %7.3fx  %-9s %s\n", what, nw, old, ratio,
	       target, v);
}

/*
 * In-process calibration of the sample: both benchmarks' --one as child
 * processes with the same --min-time, taking turns at going first.
 */
static void release_inprocess(void)
{
	enum { ROUNDS = 7 };
	const char *bin[2] = { self_path, old_bench };
	double ms[2][ROUNDS], med[2], ratio;
	one_fig f[2];
	char b1[32], b2[32], what[64];

	for (int round = 0; round < ROUNDS; round++)
		for (int j = 0; j < 2; j++) {
			int w = j ^ (round & 1);
			one_child(bin[w], &f[w]);
			if (!isfinite(f[w].ms)) {
				printf("   in-process: `%s --one` failed (%s)\n", bin[w],
				       f[w].why);
				return;
			}
			ms[w][round] = f[w].ms;
		}
	for (int w = 0; w < 2; w++)
		med[w] = median(ms[w], ROUNDS) * 1e-3;
	ratio = med[0] / med[1];
	snprintf(what, sizeof what, "in-process --one, %d rounds", ROUNDS);
	release_row(what, fmt_time(med[0], b1), fmt_time(med[1], b2), ratio,
	            "<= 1.10x", verdict(ratio <= T_REL_ONE));
	printf("      same fit? rms %.9f px, %d LM steps (new); %.9f px, %d "
	       "(old)\n", f[0].rms, f[0].iterations, f[1].rms, f[1].iterations);
}

/* Whole process, both binaries: calibrate the sample, and --version. */
static void release_process(void)
{
	enum { RUNS = 101 };
	char out[4200], b1[32], b2[32], b3[32], b4[32];
	char *cal_new[] = { (char *)camcal_path, "calibrate", "--distortion",
	                    "brown", "--radial", "2", "--zero-skew",
	                    (char *)sample_path, "-o", out, NULL };
	char *cal_old[] = { (char *)old_camcal, "calibrate", "--distortion",
	                    "brown", "--radial", "2", "--zero-skew",
	                    (char *)sample_path, "-o", out, NULL };
	char *ver_new[] = { (char *)camcal_path, "--version", NULL };
	char *ver_old[] = { (char *)old_camcal, "--version", NULL };
	char **rows[4] = { cal_new, cal_old, ver_new, ver_old };
	double t[4][RUNS], med[4], ratio;

	snprintf(out, sizeof out, "%s/x.yaml", tmpdir);
	/* round -1 warms up; odd rounds run old before new */
	for (int round = -1; round < RUNS; round++)
		for (int k = 0; k < 4; k++) {
			int r = k ^ ((round + 1) & 1);
			proc p;
			run_exec(rows[r], 0, &p);
			if (!proc_ok(&p)) {
				proc_describe(&p, b1, sizeof b1);
				printf("   whole process: `%s %s` failed (%s)\n", rows[r][0],
				       rows[r][1], b1);
				unlink(out);
				return;
			}
			if (round >= 0)
				t[r][round] = p.wall;
		}
	unlink(out);
	for (int r = 0; r < 4; r++)
		med[r] = median(t[r], RUNS);
	ratio = med[0] / med[1];
	release_row("camcal calibrate brown, sample", fmt_time(med[0], b1),
	            fmt_time(med[1], b2), ratio, "<= 1.30x",
	            verdict(ratio <= T_REL_PROC));
	release_row("camcal --version (start-up)", fmt_time(med[2], b3),
	            fmt_time(med[3], b4), med[2] / med[3], "-", "(no target)");
	/* median() sorted t: t[r][0] is the fastest run */
	printf("      calibrate - --version (beyond start-up): %s new, %s old\n"
	       "      fastest calibrate:                      %s new, %s old\n",
	       fmt_time(med[0] - med[2], b1),
	       fmt_time(med[1] - med[3], b2), fmt_time(t[0][0], b3),
	       fmt_time(t[1][0], b4));
}

/* Section 3's batch with both binaries, calls alternating. */
static void release_batch(void)
{
	enum { ROUNDS = 3 };
	const char *bin[2] = { camcal_path, old_camcal };
	char outdir[2][4200], b1[64], nb[32], ob[32];
	double t[2][ROUNDS], rate[2];
	char **argv;
	long bytes;

	batch_outdir("out-new", outdir[0], sizeof outdir[0]);
	batch_outdir("out-old", outdir[1], sizeof outdir[1]);
	argv = batch_setup(&bytes);
	for (int round = 0; round < ROUNDS; round++)
		for (int j = 0; j < 2; j++) {
			int w = j ^ (round & 1);
			proc p;
			argv[0] = (char *)bin[w];
			argv[3] = outdir[w];
			run_exec(argv, 0, &p);
			if (!proc_ok(&p)) {
				proc_describe(&p, b1, sizeof b1);
				printf("   batch: %s failed (%s)\n", bin[w], b1);
				goto out;
			}
			t[w][round] = p.wall;
		}
	for (int w = 0; w < 2; w++)
		rate[w] = NBATCH / median(t[w], ROUNDS);
	snprintf(nb, sizeof nb, "%9.0f /s", rate[0]);
	snprintf(ob, sizeof ob, "%9.0f /s", rate[1]);
	release_row("batch -O, calibrations/s", nb, ob, rate[0] / rate[1],
	            ">= 0.90x", verdict(rate[0] / rate[1] >= T_REL_BATCH));
out:
	batch_clear(outdir[0]);
	batch_clear(outdir[1]);
	batch_free(argv);
}

static void release_size(void)
{
	struct stat st[2];
	char nb[32], ob[32];

	if (stat(camcal_path, &st[0]) != 0 || stat(old_camcal, &st[1]) != 0) {
		printf("   binary size: n/a (%s)\n", strerror(errno));
		return;
	}
	snprintf(nb, sizeof nb, "%ld B", (long)st[0].st_size);
	snprintf(ob, sizeof ob, "%ld B", (long)st[1].st_size);
	release_row("binary size (file, incl. -g)", nb, ob,
	            (double)st[0].st_size / (double)st[1].st_size, "-",
	            "(no target)");
}

/*
 * What `ldd PATH` lists, one library a line, without the load addresses
 * (they change from run to run).  Through popen, so PATH is quoted for sh.
 */
static void print_ldd(const char *label, const char *path)
{
	char *cmd = xmalloc(4 * strlen(path) + 128), *c, line[1024];
	int st, lines = 0, nodyn = 0;
	FILE *f;

	c = cmd + sprintf(cmd, "command -v ldd >/dev/null 2>&1 || { echo "
	                  "'ldd is not installed'; exit 0; }; ldd '");
	for (const char *s = path; *s; s++) {
		if (*s == '\'') {
			memcpy(c, "'\\''", 4); /* close, an escaped ', reopen */
			c += 4;
		} else
			*c++ = *s;
	}
	strcpy(c, "' 2>&1");
	printf("   ldd %s (%s):\n", path, label);
	if ((f = popen(cmd, "r")) == NULL) {
		printf("      popen failed: %s\n", strerror(errno));
		free(cmd);
		return;
	}
	while (fgets(line, sizeof line, f) != NULL) {
		char *s = line + strspn(line, " \t"), *a = strstr(s, " (0x");
		if (a != NULL)
			*a = '\0';
		s[strcspn(s, "\n")] = '\0';
		nodyn |= strstr(s, "not a dynamic executable") != NULL;
		printf("      %s\n", s);
		lines++;
	}
	st = pclose(f);
	if (!nodyn && (lines == 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0))
		printf("      (ldd failed: wait status %d)\n", st);
	free(cmd);
}

static void section_release(void)
{
	printf("== 6. Against the previous release: new = %s and %s,\n"
	       "   old = %s and %s\n", camcal_path, self_path, old_camcal,
	       old_bench);
	printf("   Measured in this run, pairs interleaved (who goes first "
	       "alternates) so that\n   drifting load hits both alike; ratio "
	       "= new / old.\n");
	printf("   in-process: `BENCH --one %s --min-time %g` (brown k1 k2, "
	       "zero skew),\n   median of the rounds' median_ms.  whole "
	       "process: `camcal calibrate --distortion\n   brown --radial 2 "
	       "--zero-skew %s -o TMP/x.yaml`, fork + exec + wait4,\n   median "
	       "of 101 runs after one warm-up.  batch: section 3's %d inputs, "
	       "3 calls\n   each, the median call.\n\n", sample_path, min_time,
	       sample_path, NBATCH);
	printf("   %-34s %12s %12s %8s  %s\n", "what", "new", "old", "ratio",
	       "target");
	release_inprocess();
	release_process();
	release_batch();
	release_size();
	printf("\n");
	print_ldd("new", camcal_path);
	print_ldd("old", old_camcal);
	printf("\n");
}

/*
 * Section 6 runs only when there is an old release to compare with; asked
 * for by --only without --release it says what it needs.
 */
static void release_dispatch(void)
{
	if (old_camcal == NULL) {
		if (only != NULL)
			printf("== 6: n/a: needs --release OLD_CAMCAL OLD_BENCH "
			       "(sh bench/release.sh builds them)\n\n");
	} else if (!exists_exec(camcal_path) || !exists_exec(old_camcal) ||
	           !exists_exec(old_bench))
		printf("== 6: n/a: %s, %s and %s must all be executables\n\n",
		       camcal_path, old_camcal, old_bench);
	else
		section_release();
}

/* ------------------------------------------------------------------ */
/* --one FILE                                                          */

static int one(const char *path)
{
	cc_points pts = { 0 };
	cc_calib_opts o = cc_calib_default_opts();
	cc_calib *c = xmalloc(sizeof *c);
	cc_error err;
	cell ce;
	cc_status s;
	double K[3][3];

	memset(&err, 0, sizeof err);
	if ((s = cc_points_load(path, &pts, &err)) != CC_OK) {
		fprintf(stderr, "bench: %s: %s\n", path, err.msg);
		return 1;
	}
	/* OpenCV's model: fx, fy, cx, cy, k1, k2 free; no skew, p = k3 = 0 */
	o.dist = CC_DIST_BROWN;
	o.nrad = 2;
	o.tangential = 0;
	o.fix = CC_FIX_SKEW;
	time_calib(pts.p, pts.n, &o, min_time, &ce);
	if (ce.status != CC_OK) {
		fprintf(stderr, "bench: %s: %s\n", path, ce.msg);
		return 1;
	}
	memset(&err, 0, sizeof err);
	cc_calibrate(pts.p, pts.n, &o, c, &err);
	cc_camera_K(&c->cam.in, K);
	printf("camcal_one file=%s n=%zu runs=%ld median_ms=%.6f min_ms=%.6f "
	       "rms_px=%.9f iterations=%d nfree=%d fx=%.9g fy=%.9g cx=%.9g "
	       "cy=%.9g k1=%.9g k2=%.9g\n", path, pts.n, ce.runs, ce.med * 1e3,
	       ce.min * 1e3, c->final.rms, c->lm.iterations, c->nfree,
	       K[0][0], K[1][1], K[0][2], K[1][2], c->cam.dist.k[0],
	       c->cam.dist.k[1]);
	cc_points_free(&pts);
	free(c);
	return 0;
}

/*
 * --one-joint FILE...: one view a file (X Y Z x y, the board's points
 * with Z = 0), calibrated jointly with OpenCV's model, as --one.
 */
static int one_joint(char **files, int nv)
{
	cc_points *pts = xmalloc((size_t)nv * sizeof *pts);
	cc_view_data *d = xmalloc((size_t)nv * sizeof *d);
	cc_view_result *vr = xmalloc((size_t)nv * sizeof *vr);
	cc_calib *c = xmalloc(sizeof *c);
	cc_calib_opts o = cc_calib_default_opts();
	size_t n = 0, cap = 1024;
	double *t = xmalloc(cap * sizeof *t), total = 0, mn, K[3][3];
	long runs = 0;
	cc_error err;
	int rc = 1;

	memset(pts, 0, (size_t)nv * sizeof *pts);
	for (int v = 0; v < nv; v++) {
		memset(&err, 0, sizeof err);
		if (cc_points_load(files[v], &pts[v], &err) != CC_OK) {
			fprintf(stderr, "bench: %s: %s\n", files[v], err.msg);
			goto out;
		}
		d[v].pts = pts[v].p;
		d[v].n = pts[v].n;
		n += pts[v].n;
	}
	/* OpenCV's model: fx, fy, cx, cy, k1, k2 free; no skew, p = k3 = 0 */
	o.dist = CC_DIST_BROWN;
	o.nrad = 2;
	o.tangential = 0;
	o.fix = CC_FIX_SKEW;
	/* one untimed warm-up, then >= 3 runs and >= min_time seconds */
	for (long k = -1; k < 3 || total < min_time; k++) {
		double t0 = now(), dt;
		memset(&err, 0, sizeof err);
		if (cc_calibrate_joint(d, nv, &o, c, vr, &err) != CC_OK) {
			fprintf(stderr, "bench: joint calibration of %d views: %s\n",
			        nv, err.msg);
			goto out;
		}
		dt = now() - t0;
		if (k < 0)
			continue;
		if ((size_t)runs == cap && (t = realloc(t, (cap *= 2) *
		                                            sizeof *t)) == NULL) {
			fprintf(stderr, "bench: out of memory\n");
			exit(1);
		}
		t[runs++] = dt;
		total += dt;
	}
	mn = t[0];
	for (long i = 1; i < runs; i++)
		mn = t[i] < mn ? t[i] : mn;
	cc_camera_K(&c->cam.in, K);
	printf("camcal_one_joint views=%d n=%zu runs=%ld median_ms=%.6f "
	       "min_ms=%.6f rms_px=%.17g iterations=%d jacobians=%d "
	       "nfree=%d fx=%.17g fy=%.17g cx=%.17g cy=%.17g k1=%.17g "
	       "k2=%.17g sigma_fx=%.6g sigma_fy=%.6g sigma_cx=%.6g "
	       "sigma_cy=%.6g sigma_k1=%.6g sigma_k2=%.6g\n", nv, n, runs,
	       median(t, (size_t)runs) * 1e3, mn * 1e3, c->final.rms,
	       c->lm.iterations, c->lm.jacobians, c->nfree, K[0][0], K[1][1],
	       K[0][2], K[1][2], c->cam.dist.k[0], c->cam.dist.k[1],
	       c->sigma[CC_P_ALPHA], c->sigma_fy, c->sigma[CC_P_X0],
	       c->sigma[CC_P_Y0], c->sigma[CC_P_D0], c->sigma[CC_P_D0 + 1]);
	rc = 0;
out:
	for (int v = 0; v < nv; v++)
		cc_points_free(&pts[v]);
	free(pts), free(d), free(vr), free(c), free(t);
	return rc;
}

/* ------------------------------------------------------------------ */

/*
 * The load average, to show how busy the machine was (Linux only); own is
 * the benchmark's own share (about 1 at the end of a run).
 */
/*
 * Section 5: joint calibration of V views of a 10 x 7 board (30 mm
 * pitch), brown k1 k2, zero skew, 0.2 px noise: time per calibration.
 */
enum { BGX = 10, BGY = 7, BNB = BGX * BGY };

static void board_views(tu_rng *r, int nv, cc_corr *pts, cc_view_data *d)
{
	cc_camera K;

	memset(&K, 0, sizeof K);
	K.in.alpha = 820, K.in.beta = 818, K.in.theta_deg = 90;
	K.in.x0 = 330, K.in.y0 = 245;
	K.dist.model = CC_DIST_BROWN, K.dist.nrad = 2;
	K.dist.k[0] = -0.2, K.dist.k[1] = 0.05;
	for (int v = 0; v < nv; v++) {
		double w[3], ang = tu_uniform(r, 15, 45) * 3.14159265358979 / 180;
		double a = tu_uniform(r, 0, 6.2831853), c[3] = { 135, 90, 0 };
		cc_camera cam = K;
		w[0] = ang * cos(a), w[1] = ang * sin(a);
		w[2] = tu_uniform(r, -0.5, 0.5);
		cc_rodrigues(w, cam.R);
		for (int i = 0; i < 3; i++)
			cam.t[i] = (i == 2 ? tu_uniform(r, 500, 800)
			                   : tu_uniform(r, -30, 30)) -
			           (cam.R[i][0] * c[0] + cam.R[i][1] * c[1]);
		for (int j = 0; j < BNB; j++) {
			double P[3] = { 30.0 * (j % BGX), 30.0 * (j / BGX), 0 }, p[2];
			cc_corr *q = &pts[(size_t)v * BNB + j];
			cc_project(&cam, P, p);
			q->X = P[0], q->Y = P[1], q->Z = 0;
			q->x = p[0] + 0.2 * tu_gauss(r);
			q->y = p[1] + 0.2 * tu_gauss(r);
		}
		d[v].pts = pts + (size_t)v * BNB;
		d[v].n = BNB;
	}
}

static void section_joint(void)
{
	static const int sizes[] = { 3, 20, 200 };
	double t200 = -1;

	printf("== 5. Joint calibration of V views of a 10 x 7 board (brown k1 "
	       "k2, zero skew,\n   0.2 px noise; Zhang's closed form, then one "
	       "LM with the poses eliminated)\n\n");
	printf("      views  points  free   runs   time/calib   iter   rms_px  "
	       "  fx +- sigma\n");
	for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
		int nv = sizes[s], runs = 0, failed = 0;
		cc_corr *pts = xmalloc((size_t)nv * BNB * sizeof *pts);
		cc_view_data *d = xmalloc((size_t)nv * sizeof *d);
		cc_view_result *vr = xmalloc((size_t)nv * sizeof *vr);
		cc_calib *c = xmalloc(sizeof *c);
		cc_calib_opts o = cc_calib_default_opts();
		double t[64], t0 = now();
		char buf[32];
		tu_rng r;
		tu_seed(&r, 99);
		board_views(&r, nv, pts, d);
		o.dist = CC_DIST_BROWN, o.nrad = 2, o.fix = CC_FIX_SKEW;
		while (runs < 64 && (runs < 3 || now() - t0 < min_time)) {
			double a = now();
			if (cc_calibrate_joint(d, nv, &o, c, vr, NULL) != CC_OK) {
				printf("%11d  failed\n", nv);
				failed = 1;
				break;
			}
			t[runs++] = now() - a;
		}
		if (runs > 0 && !failed)
			printf("%11d %7d %5d %6d %12s %6d %8.4f  %.3f +- %.3f\n", nv,
			       nv * BNB, c->nfree, runs,
			       fmt_time(median(t, (size_t)runs), buf),
			       c->lm.iterations, c->final.rms, c->cam.in.alpha,
			       c->sigma[CC_P_ALPHA]);
		if (runs > 0 && !failed && nv == 200)
			t200 = median(t, (size_t)runs);
		free(pts), free(d), free(vr), free(c);
	}
	printf("\n   target: 200 views <= %.0f ms: ", T_JOINT200_MS);
	if (t200 < 0)
		printf("n/a (the calibration failed)\n\n");
	else
		printf("%.3f ms  %s\n\n", t200 * 1e3,
		       verdict(t200 * 1e3 <= T_JOINT200_MS));
}

/*
 * Section r: a rig of C cameras (2 and 4: a stereo pair, a 2 x 2 block
 * with 120 mm and 100 mm baselines) that see the 10 x 7 board of section 5
 * at 20 instants, brown k1 k2, zero skew, 0.2 px noise: time per rig
 * calibration (each camera's own joint calibration, then the rig's LM).
 */
static void rig_views(tu_rng *r, int nc, int ni, cc_corr *pts,
                      cc_view_data *d)
{
	static const double off[4][3] = { { 0, 0, 0 }, { -120, 0, 0 },
	                                  { 0, -100, 0 }, { -120, -100, 0 } };
	cc_camera K;

	memset(&K, 0, sizeof K);
	K.in.alpha = 820, K.in.beta = 818, K.in.theta_deg = 90;
	K.in.x0 = 330, K.in.y0 = 245;
	K.dist.model = CC_DIST_BROWN, K.dist.nrad = 2;
	K.dist.k[0] = -0.2, K.dist.k[1] = 0.05;
	for (int i = 0; i < ni; i++) {
		double w[3], R[3][3], t[3], c[3] = { 135, 90, 0 };
		double ang = tu_uniform(r, 10, 35) * 3.14159265358979 / 180;
		double a = tu_uniform(r, 0, 6.2831853);
		w[0] = ang * cos(a), w[1] = ang * sin(a);
		w[2] = tu_uniform(r, -0.3, 0.3);
		cc_rodrigues(w, R);
		for (int k = 0; k < 3; k++)
			t[k] = (k == 2 ? tu_uniform(r, 650, 900) : k == 0
			        ? tu_uniform(r, 20, 80) : tu_uniform(r, 20, 70)) -
			       (R[k][0] * c[0] + R[k][1] * c[1]);
		for (int v = 0; v < nc; v++) {
			cc_camera cam = K;
			cc_view_data *dv = &d[(size_t)v * ni + i];
			memcpy(cam.R, R, sizeof R);
			for (int k = 0; k < 3; k++)
				cam.t[k] = t[k] + off[v][k];
			cam.in.x0 += 3 * v, cam.in.alpha += 5 * v;
			dv->pts = pts + ((size_t)v * ni + i) * BNB;
			dv->n = BNB;
			for (int j = 0; j < BNB; j++) {
				double P[3] = { 30.0 * (j % BGX), 30.0 * (j / BGX), 0 };
				double p[2];
				cc_corr *q = pts + ((size_t)v * ni + i) * BNB + j;
				cc_project(&cam, P, p);
				q->X = P[0], q->Y = P[1], q->Z = 0;
				q->x = p[0] + 0.2 * tu_gauss(r);
				q->y = p[1] + 0.2 * tu_gauss(r);
			}
		}
	}
}

static void section_rig(void)
{
	static const int ncams[] = { 2, 4 };
	enum { NI = 20 };

	printf("== r. A rig of C cameras, 20 instants of the 10 x 7 board (brown "
	       "k1 k2, zero\n   skew, 0.2 px noise; each camera alone, then one "
	       "LM with the instants eliminated)\n\n");
	printf("    cameras  points  free   runs    time/rig   iter   rms_px  "
	       "baseline 1 +- sigma\n");
	for (size_t s = 0; s < sizeof ncams / sizeof ncams[0]; s++) {
		int nc = ncams[s], runs = 0;
		cc_corr *pts = xmalloc((size_t)nc * NI * BNB * sizeof *pts);
		cc_view_data *d = xmalloc((size_t)nc * NI * sizeof *d);
		cc_rig_input in[4];
		cc_rig *rig = xmalloc(sizeof *rig);
		double t[64], t0 = now();
		char buf[32];
		tu_rng r;
		tu_seed(&r, 77);
		rig_views(&r, nc, NI, pts, d);
		for (int v = 0; v < nc; v++) {
			static const char *const names[4] = { "a", "b", "c", "d" };
			in[v].name = names[v];
			in[v].views = d + (size_t)v * NI;
			in[v].opts = cc_calib_default_opts();
			in[v].opts.dist = CC_DIST_BROWN, in[v].opts.nrad = 2;
			in[v].opts.fix = CC_FIX_SKEW;
			in[v].width = 640, in[v].height = 480;
		}
		while (runs < 64 && (runs < 3 || now() - t0 < min_time)) {
			double a = now();
			if (cc_calibrate_rig(in, nc, NI, rig, NULL, NULL) != CC_OK) {
				printf("%11d  failed\n", nc);
				break;
			}
			t[runs++] = now() - a;
		}
		if (runs > 0)
			printf("%11d %7d %5d %6d %12s %6d %8.4f  %.3f +- %.3f\n", nc,
			       nc * NI * BNB, rig->nfree, runs,
			       fmt_time(median(t, (size_t)runs), buf),
			       rig->lm.iterations, rig->final.rms,
			       rig->cams[1].baseline, rig->cams[1].sigma_baseline);
		free(pts), free(d), free(rig);
	}
	printf("\n");
}

/*
 * Section 7: the time per calibration of each lens model, one rig of 500
 * points with 0.2 px of noise: a wide-angle pinhole camera (f 600 px, the
 * rig 1.9 sizes away, points to 55 degrees off the axis) for the OpenCV
 * models, a fisheye over 160 and 190 degrees for Kannala-Brandt.
 */
typedef struct {
	const char *name;
	cc_dist_model dist;
	unsigned flags;
	double fov; /* 0: the pinhole rig */
} lens_row;

static void lens_points(const lens_row *L, cc_corr *pts, size_t n)
{
	static const double k[CC_DIST_MAXK] = { 0.5, 0.1, 0.001, -0.0015, 0,
	                                        0.9, 0.2, 0.02, 0.002, -0.0005,
	                                        -0.0015, 0.0003, 0.01, -0.008 };
	tu_rng r;
	cc_camera cam;

	tu_seed(&r, 61);
	if (L->fov > 0) {
		tu_fisheye_camera(&r, &cam);
		tu_fisheye_points(&r, &cam, L->fov, n, 0.2, pts);
		return;
	}
	tu_camera(&r, 0, 1, &cam);
	cam.in.alpha = 600, cam.in.beta = 606, cam.t[2] = 1.9;
	cam.dist.model = L->dist == CC_DIST_FP ? CC_DIST_BROWN : L->dist;
	cam.dist.flags = L->flags;
	for (int j = 0; j < cc_dist_count(&cam.dist); j++)
		cam.dist.k[j] = cam.dist.model == CC_DIST_BROWN && j >= 5 && j < 8
		                ? 0 : k[j];
	if (cam.dist.model == CC_DIST_BROWN) /* a barrel lens brown can hold */
		cam.dist.k[0] = -0.25, cam.dist.k[1] = 0.08, cam.dist.k[4] = -0.01;
	tu_points(&r, &cam, 1, n, 0.2, pts);
}

#define T_LENS_RATIO 1.5 /* a pinhole model's time / brown k1 k2's */

static void section_lens(void)
{
	static const lens_row rows[] = {
		{ "brown k1 k2", CC_DIST_BROWN, 0, 0 },
		{ "fp q=2", CC_DIST_FP, 0, 0 },
		{ "brown k1 k2 p1 p2 k3", CC_DIST_BROWN, 0, 0 },
		{ "brown + thin prism (12)", CC_DIST_BROWN, CC_DIST_THIN_PRISM, 0 },
		{ "brown + prism + tilt (14)", CC_DIST_BROWN,
		  CC_DIST_THIN_PRISM | CC_DIST_TILT, 0 },
		{ "rational (8)", CC_DIST_RATIONAL, 0, 0 },
		{ "rational + thin prism (12)", CC_DIST_RATIONAL,
		  CC_DIST_THIN_PRISM, 0 },
		{ "rational + prism + tilt (14)", CC_DIST_RATIONAL,
		  CC_DIST_THIN_PRISM | CC_DIST_TILT, 0 },
		{ "fisheye, 160 deg", CC_DIST_FISHEYE, 0, 160 },
		{ "fisheye, 190 deg", CC_DIST_FISHEYE, 0, 190 },
	};
	enum { N = 500, NR = sizeof rows / sizeof rows[0] };
	cc_corr *pts = xmalloc(N * sizeof *pts);
	cell ce[NR];
	double ref;
	int pass = 0, judged = 0;

	printf("== 7. Time per calibration of each lens model: one rig of %d "
	       "points, 0.2 px noise,\n   skew fixed (wide-angle pinhole rig "
	       "for OpenCV's models, a fisheye rig for the fisheye).\n", N);
	printf("   ratio = the model's time / brown k1 k2's, both measured "
	       "here (brown k1 k2 is timed\n   first and again last, its "
	       "figure the mean of both medians).  Target: the pinhole\n"
	       "   models within %.1fx of brown k1 k2; the fisheye rows (another "
	       "rig, another start)\n   have no target.\n\n", T_LENS_RATIO);
	printf("   model                          free   runs   time/calib   "
	       "iter   rms_px   ratio  target\n");
	for (size_t i = 0; i <= NR; i++) {
		const lens_row *L = &rows[i % NR]; /* brown k1 k2 again, last */
		cc_calib_opts o = cc_calib_default_opts();
		cell again, *c = i < NR ? &ce[i] : &again;
		cc_calib_opts_dist(&o, L->dist);
		if (strcmp(L->name, "brown k1 k2 p1 p2 k3") == 0)
			o.nrad = 3, o.tangential = 1;
		o.dist_flags = L->flags;
		o.fix = CC_FIX_SKEW;
		lens_points(L, pts, N);
		time_calib(pts, N, &o, min_time, c);
		if (i == NR && again.status == CC_OK && ce[0].status == CC_OK)
			ce[0].med = (ce[0].med + again.med) / 2;
	}
	ref = ce[0].status == CC_OK ? ce[0].med : NAN;
	for (size_t i = 0; i < NR; i++) {
		const lens_row *L = &rows[i];
		const cell *c = &ce[i];
		char buf[32], tg[32] = "-";
		double ratio = c->med / ref;
		if (c->status != CC_OK) {
			printf("   %-30s failed: %s\n", L->name, c->msg);
			continue;
		}
		if (i > 0 && L->fov == 0 && isfinite(ratio)) {
			int ok = ratio <= T_LENS_RATIO;
			snprintf(tg, sizeof tg, "<= %.1fx %s", T_LENS_RATIO,
			         verdict(ok));
			pass += ok;
			judged++;
		} else if (L->fov > 0)
			snprintf(tg, sizeof tg, "(no target)");
		else
			snprintf(tg, sizeof tg, "(reference)");
		printf("   %-30s %4d %6ld %12s %6d %8.4f %6.2fx  %s\n", L->name,
		       c->nfree, c->runs, fmt_time(c->med, buf), c->iterations,
		       c->rms, ratio, tg);
	}
	printf("\n   target: pinhole models within %.1fx of brown k1 k2: %d of "
	       "%d rows  %s\n\n", T_LENS_RATIO, pass, judged,
	       verdict(judged > 0 && pass == judged));
	free(pts);
}

/*
 * Section 8: --ransac in-process on 2000, 20000 and 200000 points with 80%
 * outliers: cc_calibrate's time (RANSAC, then the refit loop on the
 * consensus), RANSAC's alone, the samples drawn and scored, the point
 * errors evaluated against the samples x n of scoring every sample, and
 * the planted inliers found.  Data: tu_camera seed 6, the points in
 * [-1, 1]^3 with 0.3 px of noise, 80% of them moved uniformly in the
 * pixels' bounding box at least 10 px away (tu_outliers); threshold 2 px,
 * seed 1.
 */
#define T_RANSAC_20000_S 1.0

typedef struct {
	long runs;
	double med, ransac_med; /* seconds: cc_calibrate, cci_ransac alone */
	cci_ransac_stats st;
	size_t kept_in, kept_out; /* planted inliers and outliers kept */
	cc_status status;
	char msg[512];
} ransac_cell;

static void time_ransac(const cc_corr *p, size_t n,
                        const unsigned char *is_out, ransac_cell *rc)
{
	cc_calib_opts o = cc_calib_default_opts();
	cci_ransac_par par = { 1, 2, 0, NULL, NULL };
	unsigned char *kept = xmalloc(n), *consensus = xmalloc(n);
	cc_calib *c = xmalloc(sizeof *c);
	double t[2][16], t0 = now();
	cc_error err;

	memset(rc, 0, sizeof *rc);
	o.ransac = 1;
	o.inliers = kept;
	while (rc->runs < 16 && (rc->runs < 3 || now() - t0 < min_time)) {
		double a = now();
		memset(&err, 0, sizeof err);
		rc->status = cc_calibrate(p, n, &o, c, &err);
		t[0][rc->runs] = now() - a;
		a = now();
		cci_ransac(p, n, &par, consensus, &rc->st, NULL);
		t[1][rc->runs++] = now() - a;
		if (rc->status != CC_OK)
			break;
	}
	rc->med = median(t[0], (size_t)rc->runs);
	rc->ransac_med = median(t[1], (size_t)rc->runs);
	snprintf(rc->msg, sizeof rc->msg, "%s", err.msg);
	for (size_t i = 0; rc->status == CC_OK && i < n; i++) {
		rc->kept_in += kept[i] && !is_out[i];
		rc->kept_out += kept[i] && is_out[i];
	}
	free(kept);
	free(consensus);
	free(c);
}

static void section_ransac(void)
{
	static const size_t sizes[] = { 2000, 20000, 200000 };

	printf("== 8. --ransac in-process, 80%% outliers (0.3 px noise on the "
	       "inliers, 2 px\n   threshold, seed 1): cc_calibrate (RANSAC, "
	       "then the refit loop), RANSAC alone,\n   its samples, those "
	       "scored on every point, the point errors it evaluated\n   a "
	       "sample, and samples x n (scoring every sample) over those\n\n");
	printf("     points  runs   time/calib  ransac only  samples  scored  "
	       "errors/sample  (x n)  inliers kept  outliers kept\n");
	for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
		size_t n = sizes[k], nout;
		cc_corr *p = xmalloc(n * sizeof *p);
		unsigned char *is_out = xmalloc(n);
		ransac_cell rc;
		cc_camera cam;
		char b1[32], b2[32];
		tu_rng r;
		tu_seed(&r, 6);
		tu_camera(&r, 0, 1, &cam);
		if (tu_points(&r, &cam, 1, n, 0.3, p) != 0) {
			printf("%11zu  a point could not be projected\n", n);
			goto next;
		}
		nout = tu_outliers(&r, p, n, 0.8, 10, is_out);
		time_ransac(p, n, is_out, &rc);
		printf("%11zu %5ld %12s %12s %8ld %7ld %14.1f %6.0f "
		       "%7zu/%zu %14zu\n", n, rc.runs, fmt_time(rc.med, b1),
		       fmt_time(rc.ransac_med, b2), rc.st.samples, rc.st.scored,
		       (double)rc.st.checks / (double)rc.st.samples,
		       (double)rc.st.samples * (double)n / (double)rc.st.checks,
		       rc.kept_in, n - nout, rc.kept_out);
		if (rc.status != CC_OK)
			printf("             failed: %s\n", rc.msg);
		if (n == 20000)
			printf("             target: 20000 points in <= %.1f s: "
			       "%s\n", T_RANSAC_20000_S,
			       verdict(rc.status == CC_OK &&
			               rc.med <= T_RANSAC_20000_S));
next:
		free(p);
		free(is_out);
	}
	printf("\n");
}

/* ------------------------------------------------------------------ */
/* 9. Small machines: memory and start-up budgets                      */

#define T_SMALL_RSS_MB   4.0 /* the static binary on the sample, at most */
#define T_STREAM_GROW_MB 0.1 /* project's RSS growth, 10^4 to 10^7 lines */

static const char *static_path = "build/camcal-static"; /* --static PATH */

/*
 * fork + exec argv with nlines of "X Y Z" lines written to its standard
 * input (1000 distinct points, repeated) and its output to /dev/null.
 */
static void run_fed(char *const argv[], long nlines, proc *p)
{
	static char block[1000 * 40];
	size_t len = 0;
	int fds[2];
	double t0;
	pid_t pid;
	tu_rng r;

	tu_seed(&r, 99);
	for (int i = 0; i < 1000; i++)
		len += (size_t)sprintf(block + len, "%.4f %.4f %.4f\n",
		                       tu_uniform(&r, -SIZE, SIZE),
		                       tu_uniform(&r, -SIZE, SIZE),
		                       tu_uniform(&r, -SIZE, SIZE));
	if (pipe(fds) != 0) {
		perror("bench: pipe");
		exit(1);
	}
	fflush(NULL);
	t0 = now();
	if ((pid = fork()) < 0) {
		perror("bench: fork");
		exit(1);
	}
	if (pid == 0) {
		int fd = open("/dev/null", O_WRONLY);
		dup2(fds[0], STDIN_FILENO);
		close(fds[0]);
		close(fds[1]);
		if (fd >= 0)
			dup2(fd, STDOUT_FILENO);
		execv(argv[0], argv);
		_exit(127);
	}
	close(fds[0]);
	for (long done = 0; done < nlines; done += 1000) {
		const char *b = block;
		size_t left = len;
		if (nlines - done < 1000) { /* the last lines of the block */
			left = 0;
			for (long k = 0; k < nlines - done; k++)
				left += strcspn(block + left, "\n") + 1;
		}
		while (left > 0) {
			ssize_t k = write(fds[1], b, left);
			if (k < 0 && errno == EINTR)
				continue;
			if (k <= 0)
				break;
			b += k, left -= (size_t)k;
		}
	}
	close(fds[1]);
	reap(pid, t0, p);
}

/* Start-up to exit, and peak RSS, of the dynamic and the static binary. */
static void small_startup(const char *cam)
{
	enum { RUNS = 51 };
	char out[4200], b1[32], b2[32];
	char *tru[] = { "/bin/true", NULL };
	char *dv[] = { (char *)camcal_path, "--version", NULL };
	char *sv[] = { (char *)static_path, "--version", NULL };
	char *dc[] = { (char *)camcal_path, "calibrate", (char *)sample_path,
	               "-o", out, NULL };
	char *sc[] = { (char *)static_path, "calibrate", (char *)sample_path,
	               "-o", out, NULL };
	struct { const char *what; char **argv; } rows[] = {
		{ "/bin/true", tru },
		{ "camcal --version", dv },
		{ "camcal-static --version", sv },
		{ "camcal calibrate sample", dc },
		{ "camcal-static calibrate sample", sc },
	};
	enum { NR = sizeof rows / sizeof rows[0] };
	double t[NR][RUNS], med[NR];
	long rss[NR] = { 0 };

	snprintf(out, sizeof out, "%s", cam);
	printf("   start-up to exit: fork + exec + wait4, median of %d runs, "
	       "rows interleaved\n\n   %-34s %12s %12s %9s\n", RUNS, "command",
	       "median", "- /bin/true", "peak RSS");
	for (int round = -1; round < RUNS; round++)
		for (int k = 0; k < NR; k++) {
			proc p;
			run_exec(rows[k].argv, 0, &p);
			if (!proc_ok(&p)) {
				proc_describe(&p, b1, sizeof b1);
				printf("   %s failed (%s)\n\n", rows[k].what, b1);
				return;
			}
			if (round >= 0)
				t[k][round] = p.wall;
			rss[k] = p.maxrss > rss[k] ? p.maxrss : rss[k];
		}
	for (int k = 0; k < NR; k++) {
		med[k] = median(t[k], RUNS);
		printf("   %-34s %12s %12s %6.2f MB\n", rows[k].what,
		       fmt_time(med[k], b1), fmt_time(med[k] - med[0], b2),
		       rss[k] * 1024 / MB);
	}
	printf("\n   target: the static binary's peak RSS on the sample "
	       "< %.0f MB: %.2f MB  %s\n\n", T_SMALL_RSS_MB,
	       rss[4] * 1024 / MB, verdict(rss[4] * 1024 / MB < T_SMALL_RSS_MB));
}

/* 10^6 points, calibrated by both binaries: peak RSS. */
static void small_million(void)
{
	enum { N = 1000000, CHUNK = 10000 };
	char path[4200], out[4200], b1[32];
	char *argv[] = { NULL, "calibrate", path, "-o", out, NULL };
	const char *bins[2] = { camcal_path, static_path };
	cc_corr *p = xmalloc(CHUNK * sizeof *p);
	cc_camera cam;
	tu_rng r;
	FILE *f;

	snprintf(path, sizeof path, "%s/small-million.txt", tmpdir);
	snprintf(out, sizeof out, "%s/small-million.yaml", tmpdir);
	bench_camera(&cam);
	tu_seed(&r, 1);
	if ((f = fopen(path, "w")) == NULL) {
		perror(path);
		exit(1);
	}
	for (int done = 0; done < N; done += CHUNK) {
		if (tu_points(&r, &cam, SIZE, CHUNK, NOISE, p) != 0) {
			fprintf(stderr, "bench: projection failed\n");
			exit(1);
		}
		for (int i = 0; i < CHUNK; i++)
			fprintf(f, "%.6f %.6f %.6f %.6f %.6f\n", p[i].X, p[i].Y,
			        p[i].Z, p[i].x, p[i].y);
	}
	free(p);
	if (fclose(f) != 0) {
		perror(path);
		exit(1);
	}
	printf("   10^6 points (section 4's camera and stream), default "
	       "options, one run each:\n");
	for (int k = 0; k < 2; k++) {
		proc pr;
		argv[0] = (char *)bins[k];
		run_exec(argv, 0, &pr);
		if (!proc_ok(&pr)) {
			proc_describe(&pr, b1, sizeof b1);
			printf("   %s failed (%s)\n", bins[k], b1);
			continue;
		}
		printf("   %-34s wall %s, peak RSS %.1f MB (%.1f MB of "
		       "points)\n", k ? "camcal-static" : "camcal",
		       fmt_time(pr.wall, b1), pr.maxrss * 1024 / MB,
		       N * 40 / MB);
	}
	printf("\n");
	unlink(path);
	unlink(out);
}

/* project on a stream: peak RSS against the number of lines. */
static void small_stream(const char *cam)
{
	static const long lines[] = { 10000, 100000, 1000000, 10000000 };
	enum { NL = sizeof lines / sizeof lines[0] };
	char b1[32];
	char *argv[] = { (char *)static_path, "project", (char *)cam, "-",
	                 NULL };
	long rss[NL];

	printf("   `camcal-static project CAMERA -` on a stream of X Y Z lines "
	       "(a pipe):\n");
	for (int k = 0; k < NL; k++) {
		proc pr;
		run_fed(argv, lines[k], &pr);
		if (!proc_ok(&pr)) {
			proc_describe(&pr, b1, sizeof b1);
			printf("   project failed (%s)\n\n", b1);
			return;
		}
		rss[k] = pr.maxrss;
		printf("   %9ld lines: wall %s (%.0f ns/line), peak RSS %.2f MB\n",
		       lines[k], fmt_time(pr.wall, b1), pr.wall / lines[k] * 1e9,
		       rss[k] * 1024 / MB);
	}
	printf("   target: constant memory, growth from 10^4 to 10^7 lines "
	       "<= %.1f MB: %.3f MB  %s\n\n", T_STREAM_GROW_MB,
	       (rss[NL - 1] - rss[0]) * 1024 / MB,
	       verdict((rss[NL - 1] - rss[0]) * 1024 / MB <= T_STREAM_GROW_MB));
}

static void section_small(void)
{
	char cam[4200], b1[32];
	char *argv[] = { (char *)camcal_path, "calibrate", (char *)sample_path,
	                 "-o", cam, NULL };
	struct stat st;
	proc p;

	printf("== 9. Small machines: memory and start-up budgets (`%s`, "
	       "`%s`)\n", camcal_path, static_path);
	if (!exists_exec(camcal_path) || !exists_exec(static_path)) {
		printf("   n/a: needs both binaries (make static; --static "
		       "PATH)\n\n");
		return;
	}
	if (stat(static_path, &st) == 0)
		printf("   the static binary: %.2f MB (stripped: libc, libyaml, "
		       "LAPACK/BLAS inside)\n", st.st_size / MB);
	snprintf(cam, sizeof cam, "%s/small-cam.yaml", tmpdir);
	run_exec(argv, 0, &p);
	if (!proc_ok(&p)) {
		proc_describe(&p, b1, sizeof b1);
		printf("   calibrate failed (%s)\n\n", b1);
		return;
	}
	small_startup(cam);
	small_million();
	small_stream(cam);
	unlink(cam);
}

/* ------------------------------------------------------------------ */
/* l. Limits: the hot loop against the machine                         */

/*
 * Hardware counters of this thread, user space only, through
 * perf_event_open(2): instructions and cycles, or why there are none.
 */
typedef struct {
	int fd[2];      /* instructions, cycles; -1 when not open */
	char why[256];  /* why not, when fd[0] < 0 */
} hw_counters;

static void hw_open(hw_counters *h)
{
	h->fd[0] = h->fd[1] = -1;
	h->why[0] = '\0';
#ifdef __linux__
	{
		static const uint64_t cfg[2] = { PERF_COUNT_HW_INSTRUCTIONS,
		                                 PERF_COUNT_HW_CPU_CYCLES };
		for (int k = 0; k < 2; k++) {
			struct perf_event_attr a;
			long fd;
			memset(&a, 0, sizeof a);
			a.size = sizeof a;
			a.type = PERF_TYPE_HARDWARE;
			a.config = cfg[k];
			a.disabled = 1;
			a.exclude_kernel = 1;
			a.exclude_hv = 1;
			fd = syscall(SYS_perf_event_open, &a, 0, -1, -1, 0);
			if (fd >= 0) {
				h->fd[k] = (int)fd;
				continue;
			}
			if (errno == ENOENT || errno == EOPNOTSUPP || errno == ENODEV) {
				snprintf(h->why, sizeof h->why, "perf_event_open: %s: the "
				         "kernel offers no hardware %s counter here (a "
				         "virtual machine without a virtual PMU, say)",
				         strerror(errno), k ? "cycle" : "instruction");
			} else if (errno == EACCES || errno == EPERM) {
				FILE *f = fopen("/proc/sys/kernel/perf_event_paranoid",
				                "r");
				int par = 99;
				if (f != NULL) {
					if (fscanf(f, "%d", &par) != 1)
						par = 99;
					fclose(f);
				}
				snprintf(h->why, sizeof h->why, "perf_event_open: %s: not "
				         "permitted (kernel.perf_event_paranoid = %d; a "
				         "process's own user-space counts need <= 2, or "
				         "CAP_PERFMON)", strerror(errno), par);
			} else if (errno == ENOSYS)
				snprintf(h->why, sizeof h->why, "perf_event_open: %s: no "
				         "kernel support, or a seccomp filter refuses it",
				         strerror(errno));
			else
				snprintf(h->why, sizeof h->why, "perf_event_open: %s",
				         strerror(errno));
			if (h->fd[0] >= 0)
				close(h->fd[0]);
			h->fd[0] = h->fd[1] = -1;
			return;
		}
	}
#else
	snprintf(h->why, sizeof h->why, "perf_event_open(2) is Linux's");
#endif
}

static void hw_start(hw_counters *h)
{
#ifdef __linux__
	for (int k = 0; k < 2 && h->fd[0] >= 0; k++) {
		ioctl(h->fd[k], PERF_EVENT_IOC_RESET, 0);
		ioctl(h->fd[k], PERF_EVENT_IOC_ENABLE, 0);
	}
#else
	(void)h;
#endif
}

/* Counts since hw_start, added to v[0] (instructions), v[1] (cycles). */
static void hw_stop(hw_counters *h, double v[2])
{
#ifdef __linux__
	for (int k = 0; k < 2 && h->fd[0] >= 0; k++) {
		uint64_t c = 0;
		ioctl(h->fd[k], PERF_EVENT_IOC_DISABLE, 0);
		if (read(h->fd[k], &c, sizeof c) == (ssize_t)sizeof c)
			v[k] += (double)c;
	}
#else
	(void)h, (void)v;
#endif
}

static void hw_close(hw_counters *h)
{
	for (int k = 0; k < 2; k++)
		if (h->fd[k] >= 0)
			close(h->fd[k]);
}

/*
 * The LM's evaluations, counted: the Makefile links the benchmark with
 * -Wl,--wrap=cci_lm_solve, so that the refinement's calls of the solver
 * (cci_lm_solve, lm.h: cc_lm_solve with the final J^T J) come here: the callback goes through a counter on its way, and the time (and
 * with lm_hw, the hardware counts) inside the solver are added up.
 */
static long lm_evals_j, lm_evals_cost; /* with J (J^T J), cost only */
static double lm_time;                 /* seconds inside cc_lm_solve */
static hw_counters *lm_hw;             /* NULL, or counting inside it */
static double lm_hwv[2];               /* its instructions, cycles */

cc_status __real_cci_lm_solve(const cc_lm_problem *pb, double *p,
                              const cc_lm_params *par, void *work,
                              double *cov, double *A, cc_lm_info *info);
cc_status __wrap_cci_lm_solve(const cc_lm_problem *pb, double *p,
                              const cc_lm_params *par, void *work,
                              double *cov, double *A, cc_lm_info *info);

typedef struct {
	const cc_lm_problem *pb;
} lm_count_ctx;

static int count_normal(const double *p, double *sse, double *JtJ,
                        double *Jtr, void *ctx)
{
	const lm_count_ctx *c = ctx;

	if (JtJ != NULL)
		lm_evals_j++;
	else
		lm_evals_cost++;
	return c->pb->normal(p, sse, JtJ, Jtr, c->pb->ctx);
}

static int count_residual(const double *p, double *r, double *J, void *ctx)
{
	const lm_count_ctx *c = ctx;

	if (J != NULL)
		lm_evals_j++;
	else
		lm_evals_cost++;
	return c->pb->residual(p, r, J, c->pb->ctx);
}

cc_status __wrap_cci_lm_solve(const cc_lm_problem *pb, double *p,
                              const cc_lm_params *par, void *work,
                              double *cov, double *A, cc_lm_info *info)
{
	cc_lm_problem q;
	lm_count_ctx c;
	cc_status s;
	double t0;

	if (pb == NULL)
		return __real_cci_lm_solve(pb, p, par, work, cov, A, info);
	q = *pb;
	c.pb = pb;
	q.ctx = &c;
	if (pb->normal != NULL)
		q.normal = count_normal;
	if (pb->residual != NULL)
		q.residual = count_residual;
	if (lm_hw != NULL)
		hw_start(lm_hw);
	t0 = now();
	s = __real_cci_lm_solve(&q, p, par, work, cov, A, info);
	lm_time += now() - t0;
	if (lm_hw != NULL)
		hw_stop(lm_hw, lm_hwv);
	return s;
}

/*
 * The peak: NCHAIN independent chains x = x a + b (a multiply and an add
 * each, 2 flops), kept in registers and vectorised by the compiler with
 * the flags the library is built with.  a and b are volatile so that the
 * loop is not folded.
 */
enum { NCHAIN = 24 };
static volatile double peak_a = 0.9999999, peak_b = 1e-7;

static double peak_kernel(long reps)
{
	double x[NCHAIN], a = peak_a, b = peak_b, s = 0;

	for (int i = 0; i < NCHAIN; i++)
		x[i] = 1 + i * 1e-3;
	for (long r = 0; r < reps; r++)
		for (int i = 0; i < NCHAIN; i++)
			x[i] = x[i] * a + b;
	for (int i = 0; i < NCHAIN; i++)
		s += x[i];
	return s;
}

/* The instruction sets the compiler may use in this file. */
static const char *isa(void)
{
#if defined(__AVX512F__)
	return "AVX-512";
#elif defined(__AVX2__) && defined(__FMA__)
	return "AVX2 + FMA";
#elif defined(__AVX__)
	return "AVX";
#elif defined(__SSE2__)
	return "SSE2 (2 doubles a vector, no FMA)";
#elif defined(__ARM_NEON)
	return "NEON";
#else
	return "the target's baseline";
#endif
}

/*
 * The analytic count, brown k1 k2 (five slots computed), zero skew, one
 * view without warp, mask or loss: the +, -, x, / on doubles per point
 * of one normal-equation evaluation, counted in the source (see
 * bench/README.md "l").  m: the view's free columns.
 */
typedef struct {
	const char *what;
	int flops;
} flop_row;

static const flop_row MODEL_FLOPS[] = {
	{ "normal.c: P' = s (P - c); Xc = R P' + t", 6 + 18 },
	{ "normal.c: 1 / Xc2, n = Xc / Xc2", 3 },
	{ "normal.c: r^2, radial factor, its slope, xd, dxd/dn", 64 },
	{ "normal.c: dxd/dk for k1..k3, p1, p2", 18 },
	{ "normal.c: residual r = x - K xd", 8 },
	{ "normal.c: 2 J rows: 3 intrinsics 7, 5 slots 15, pose 37", 118 },
	{ "normal.c: |r|^2 into the cost", 4 },
};

static int model_flops(void)
{
	int f = 0;

	for (size_t i = 0; i < sizeof MODEL_FLOPS / sizeof MODEL_FLOPS[0]; i++)
		f += MODEL_FLOPS[i].flops;
	return f;
}

static int accumulation_flops(int m)
{
	/* g += f0 r0 + f1 r1: 4m; A by 4 x 4 tiles of the upper block
	   triangle (t(t + 1) / 2 tiles, t = ceil(m / 4), the diagonal
	   tiles whole), each entry f0[a] f0[b] + f1[a] f1[b]: 4 flops */
	int t = (m + 3) / 4;

	return 4 * m + 4 * 16 * (t * (t + 1) / 2);
}

typedef struct {
	double med, min;   /* seconds per calibration */
	long runs;
	double hw[2];      /* instructions, cycles inside cc_lm_solve, a
	                      calibration */
	double lm_med;     /* seconds inside cc_lm_solve, median */
	int iterations, nfree, status;
	long evals_j, evals_cost; /* the LM's evaluations, counted */
	double rms;
	char msg[512];
} limits_cell;

static void limits_time(const cc_corr *p, size_t n, const cc_calib_opts *o,
                        hw_counters *h, limits_cell *lc)
{
	cc_calib *c = xmalloc(sizeof *c);
	double t[256], tl[256], t0 = now();
	cc_error err;

	memset(lc, 0, sizeof *lc);
	lm_hw = h->fd[0] >= 0 ? h : NULL;
	while (lc->runs < 256 && (lc->runs < 3 || now() - t0 < min_time)) {
		double a;
		memset(&err, 0, sizeof err);
		lm_evals_j = lm_evals_cost = 0;
		lm_time = 0;
		a = now();
		lc->status = cc_calibrate(p, n, o, c, &err);
		t[lc->runs] = now() - a;
		tl[lc->runs] = lm_time;
		lc->evals_j = lm_evals_j, lc->evals_cost = lm_evals_cost;
		if (lc->status != CC_OK) {
			snprintf(lc->msg, sizeof lc->msg, "%s", err.msg);
			lm_hw = NULL;
			free(c);
			return;
		}
		lc->runs++;
	}
	lm_hw = NULL;
	lc->hw[0] = lm_hwv[0] / (double)lc->runs;
	lc->hw[1] = lm_hwv[1] / (double)lc->runs;
	lm_hwv[0] = lm_hwv[1] = 0;
	lc->min = t[0];
	for (long i = 1; i < lc->runs; i++)
		lc->min = t[i] < lc->min ? t[i] : lc->min;
	lc->med = median(t, (size_t)lc->runs);
	lc->lm_med = median(tl, (size_t)lc->runs);
	lc->iterations = c->nonlinear ? c->lm.iterations : 0;
	lc->nfree = c->nonlinear ? c->nfree : 0;
	lc->rms = c->final.rms;
	free(c);
}

/* The calibrations section l and count_ops.py measure, as options. */
static void limits_opts(cc_calib_opts *lm, cc_calib_opts *lin)
{
	*lm = cc_calib_default_opts();
	lm->dist = CC_DIST_BROWN, lm->nrad = 2, lm->tangential = 0;
	lm->fix = CC_FIX_SKEW;
	lm->quick = 1;
	*lin = *lm;
	lin->nonlinear = 0;
}

/*
 * --limits-one lm|lin N: one such calibration of the first N points of
 * section 1's stream, nothing timed; section l runs it under valgrind
 * when the CPU's counters are not there.  Prints the LM's trial steps.
 */
static int limits_one(const char *which, long n)
{
	cc_calib_opts lm, lin;
	cc_calib *c = xmalloc(sizeof *c);
	cc_corr *pts;
	cc_error err;
	int lmrun = strcmp(which, "lm") == 0;

	if ((!lmrun && strcmp(which, "lin") != 0) || n < 100) {
		fprintf(stderr, "bench: --limits-one lm|lin N (N >= 100)\n");
		return 2;
	}
	limits_opts(&lm, &lin);
	pts = bench_points((size_t)n);
	memset(&err, 0, sizeof err);
	lm_evals_j = lm_evals_cost = 0;
	if (cc_calibrate(pts, (size_t)n, lmrun ? &lm : &lin, c, &err) != CC_OK) {
		fprintf(stderr, "bench: %s\n", err.msg);
		return 1;
	}
	printf("limits_one which=%s n=%ld iterations=%d nfree=%d evals_j=%ld "
	       "evals_cost=%ld analytic_flops=%d\n", which, n,
	       c->nonlinear ? c->lm.iterations : 0, c->nonlinear ? c->nfree : 0,
	       lm_evals_j, lm_evals_cost,
	       c->nonlinear ? model_flops() + accumulation_flops(c->nfree) : 0);
	free(pts);
	free(c);
	return 0;
}

static void section_limits(void)
{
	enum { N = 100000, PEAK_ROUNDS = 7 };
	cc_corr *pts = bench_points(N);
	cc_calib_opts lm, lin;
	hw_counters h;
	limits_cell full;
	double gf[PEAK_ROUNDS], peak, peak_med, sink = 0, t_lm, per, flops;
	double ach;
	long reps = 1000;
	int L, m, fl = 0;
	char b1[32], b2[32];

	printf("== l. Limits: the calibration's hot loop against the machine "
	       "(one core)\n");
	printf("   (a) brown k1 k2, zero skew, %d points (section 1's camera "
	       "and stream), cc_calibrate\n   with quick = 1 (no linearity "
	       "probe).  The benchmark wraps the solver (-Wl,--wrap): it\n"
	       "   counts the LM's evaluations and times the solver (its "
	       "evaluations, its small\n   solves, the covariance) apart from "
	       "the linear start.  Median of >= 3 runs and\n   >= %.2f s.\n",
	       N, min_time);
	limits_opts(&lm, &lin);
	hw_open(&h);
	limits_time(pts, N, &lm, &h, &full);
	hw_close(&h);
	free(pts);
	if (full.status != CC_OK) {
		printf("   n/a: the calibration failed: %s\n\n", full.msg);
		return;
	}
	L = (int)full.evals_j;
	m = full.nfree; /* one view: all its columns are free */
	if (L < 1) {
		printf("   n/a: no LM evaluation was counted (is the benchmark "
		       "linked with -Wl,--wrap=cci_lm_solve?)\n\n");
		return;
	}
	t_lm = full.lm_med;
	per = t_lm / ((double)N * L);
	printf("\n   LM: %d trial steps, L = %d normal-equation evaluations with "
	       "J^T J (%ld of the cost\n   alone), m = %d free columns, rms "
	       "%.4f px\n", full.iterations, L, full.evals_cost, m, full.rms);
	printf("   time: calibration %s, of which in cc_lm_solve %s (%ld "
	       "runs)\n", fmt_time(full.med, b1), fmt_time(t_lm, b2), full.runs);
	printf("   per point and evaluation: %.2f ns (the solver's time / "
	       "(n L))\n", per * 1e9);
	if (h.fd[0] >= 0) {
		double in = full.hw[0] / ((double)N * L);
		double cy = full.hw[1] / ((double)N * L);
		printf("   hardware counters (perf_event_open, user space, inside "
		       "cc_lm_solve): %.1f\n   instructions and %.1f cycles per "
		       "point and evaluation, %.2f instructions\n   a cycle; clock "
		       "%.2f GHz (cycles / time)\n", in, cy, in / cy,
		       cy / (per * 1e9));
	} else
		printf("   hardware counters: n/a:\n      %s;\n      without "
		       "them bench/count_ops.py counts instructions and flops "
		       "under valgrind\n      (make bench runs it)\n", h.why);
	printf("   FP-operation counters: n/a: there is no generic perf event "
	       "for them (they are\n   model-specific raw events): "
	       "bench/count_ops.py counts them from the code run\n\n");
	printf("   analytic count, from the code (+ - x / on doubles per point "
	       "of one evaluation,\n   as written; the compiler may merge a "
	       "few common subexpressions):\n");
	for (size_t i = 0; i < sizeof MODEL_FLOPS / sizeof MODEL_FLOPS[0]; i++) {
		printf("     %-62s %5d\n", MODEL_FLOPS[i].what, MODEL_FLOPS[i].flops);
		fl += MODEL_FLOPS[i].flops;
	}
	printf("     %-62s %5d\n", "normal.c accumulate: J^T J, J^T r over "
	       "the m free columns,", accumulation_flops(m));
	printf("       4m + 64 t(t+1)/2, t = ceil(m/4), m = %d (the exact "
	       "upper triangle would be %d)\n", m, 4 * m + 2 * m * (m + 1));
	fl += accumulation_flops(m);
	printf("     %-62s %5d\n", "total per point and evaluation", fl);
	flops = (double)fl * N * L;
	if (full.evals_cost > 0) { /* residuals, radial part and loss only */
		int fc = 24 + 2 + 64 + 8 + 4;
		printf("     and %d a point for each of the %ld cost-only "
		       "evaluations\n", fc, full.evals_cost);
		flops += (double)fc * N * (double)full.evals_cost;
	}
	if (h.fd[0] >= 0)
		printf("     = %.2f flops per instruction, %.2f per cycle\n",
		       fl / (full.hw[0] / ((double)N * L)),
		       fl / (full.hw[1] / ((double)N * L)));

	/* (b) the peak: about 0.1 s a round */
	for (double tk = 0; tk < 0.05; reps *= 2) {
		double a = now();
		sink += peak_kernel(reps);
		tk = now() - a;
	}
	for (int k = 0; k < PEAK_ROUNDS; k++) {
		double a = now(), dt;
		sink += peak_kernel(reps);
		dt = now() - a;
		gf[k] = 2.0 * NCHAIN * (double)reps / dt * 1e-9;
	}
	peak_med = median(gf, PEAK_ROUNDS);
	peak = gf[PEAK_ROUNDS - 1]; /* median() sorted them */
	ach = flops / t_lm * 1e-9;
	printf("\n   (b) peak: %d independent chains x = x a + b (a multiply "
	       "and an add), in registers,\n   vectorised by the compiler with "
	       "the library's flags (%s),\n   %ld steps a round, %d rounds: "
	       "%.2f GFLOP/s fastest, %.2f median (checksum %.3g)\n", NCHAIN,
	       isa(), reps, PEAK_ROUNDS, peak, peak_med, sink);
	printf("   the calibration's LM: %d flops x %d points x %d evaluations "
	       "/ %s = %.2f GFLOP/s\n", fl, N, L, fmt_time(t_lm, b1), ach);
	if (full.evals_cost > 0)
		printf("   (with the cost-only evaluations' flops)\n");
	printf("   = %.1f %% of the peak; at the peak an evaluation would take "
	       "%.2f ns a point (%.2f ns now)\n\n", 100 * ach / peak,
	       fl / peak, per * 1e9);
}

static void print_load(const char *when, double own)
{
	FILE *f = fopen("/proc/loadavg", "r");
	double a, b, c;

	if (f == NULL)
		return;
	if (fscanf(f, "%lf %lf %lf", &a, &b, &c) == 3)
		printf("load average %s: %.2f %.2f %.2f (1, 5, 15 min)%s\n", when,
		       a, b, c, a > own + 0.5 ? "; other processes compete for the "
		       "CPUs, times are inflated" : "");
	fclose(f);
}

static void usage(FILE *f)
{
	fprintf(f, "usage: bench [--camcal PATH] [--sample FILE] "
	           "[--min-time SECONDS] [--only 123456789rl]\n"
	           "             [--static CAMCAL_STATIC]\n"
	           "             [--release OLD_CAMCAL OLD_BENCH]\n"
	           "       bench --one FILE [--min-time SECONDS]\n"
	           "       bench --one-joint FILE... [--min-time SECONDS]\n");
}

int main(int argc, char **argv)
{
	const char *onefile = NULL, *td;
	char **jointfiles = NULL;
	int njoint = 0;
	double t0 = now();

	for (int i = 1; i < argc; i++) {
		if (strcmp(argv[i], "--camcal") == 0 && i + 1 < argc)
			camcal_path = argv[++i];
		else if (strcmp(argv[i], "--sample") == 0 && i + 1 < argc)
			sample_path = argv[++i];
		else if (strcmp(argv[i], "--one") == 0 && i + 1 < argc)
			onefile = argv[++i];
		else if (strcmp(argv[i], "--limits-one") == 0 && i + 2 < argc)
			return limits_one(argv[i + 1], atol(argv[i + 2]));
		else if (strcmp(argv[i], "--one-joint") == 0 && i + 1 < argc) {
			jointfiles = argv + i + 1;
			while (i + 1 < argc && strncmp(argv[i + 1], "--", 2) != 0)
				i++, njoint++;
		}
		else if (strcmp(argv[i], "--min-time") == 0 && i + 1 < argc)
			min_time = atof(argv[++i]);
		else if (strcmp(argv[i], "--only") == 0 && i + 1 < argc)
			only = argv[++i];
		else if (strcmp(argv[i], "--static") == 0 && i + 1 < argc)
			static_path = argv[++i];
		else if (strcmp(argv[i], "--release") == 0 && i + 2 < argc) {
			old_camcal = argv[++i];
			old_bench = argv[++i];
		}
		else if (strcmp(argv[i], "-h") == 0 ||
		         strcmp(argv[i], "--help") == 0) {
			usage(stdout);
			return 0;
		} else {
			usage(stderr);
			return 2;
		}
	}
	if (onefile != NULL)
		return one(onefile);
	if (jointfiles != NULL) {
		if (njoint == 0) {
			usage(stderr);
			return 2;
		}
		return one_joint(jointfiles, njoint);
	}
	/* section 6 reruns this binary's --one: a bare name came from PATH */
	self_path = strchr(argv[0], '/') ? argv[0] : "/proc/self/exe";

	td = getenv("TMPDIR");
	snprintf(tmpdir, sizeof tmpdir, "%s/camcal-bench.XXXXXX",
	         td && *td ? td : "/tmp");
	if (mkdtemp(tmpdir) == NULL) {
		perror("bench: mkdtemp");
		return 1;
	}
	printf("camcal %s benchmark: %ld online CPUs; times are "
	       "CLOCK_MONOTONIC; MB = 10^6 bytes\n", CAMCAL_VERSION,
	       sysconf(_SC_NPROCESSORS_ONLN));
	print_load("at start", 0);
	printf("\n");
	/*
	 * The sections that report other processes' peak RSS come first,
	 * while this process is small: a child's ru_maxrss includes its
	 * forked copy of this process before the exec, which carries the
	 * heap the in-process sections leave behind (12 MB after them).
	 * Section 1 runs each size in a child of its own.
	 */
	if (want(1))
		section_inprocess();
	if (!want(2) && !want(3) && !want(4))
		;
	else if (!exists_exec(camcal_path))
		printf("== 2-4: n/a: %s is not an executable (build it, or pass "
		       "--camcal PATH)\n", camcal_path);
	else {
		if (want(2))
			section_process();
		if (want(3))
			section_batch();
		if (want(4))
			section_million();
	}
	if (want(9))
		section_small();
	if (want(5))
		section_joint();
	if (only == NULL || strchr(only, 'r') != NULL)
		section_rig();
	if (want(7))
		section_lens();
	if (want(8))
		section_ransac();
	if (want(6))
		release_dispatch();
	if (only == NULL || strchr(only, 'l') != NULL)
		section_limits();
	rmdir(tmpdir);
	print_load("at the end", 1);
	printf("total benchmark time %.1f s\n", now() - t0);
	return 0;
}
