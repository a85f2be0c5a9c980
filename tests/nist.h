/*
 * nist.h - the NIST StRD nonlinear regression problems, for testing the
 * Levenberg-Marquardt solver: a reader for NIST's .dat files and the 27
 * models with analytic derivatives.  Test code only; not installed.
 */
#ifndef NIST_H
#define NIST_H

#include <stddef.h>

#define NIST_MAX_K 9    /* ENSO has the most parameters */
#define NIST_MAX_X 2    /* Nelson has the most predictors */
#define NIST_NPROBLEMS 27

/*
 * A model y = f(b; x).  x holds the problem's predictors (one, or two for
 * Nelson); grad, when not NULL, receives the K partial derivatives
 * d f / d b_j.
 */
typedef double (*nist_model_fn)(const double *b, const double *x,
                                double *grad);

typedef struct {
	const char *name; /* also the file name without ".dat" */
	int k;            /* parameters b1..bK */
	int nx;           /* predictors per observation */
	int log_y;        /* the model predicts log(y) (Nelson) */
	nist_model_fn f;
} nist_problem;

/* The 27 problems in NIST's order of difficulty (lower, average, higher). */
extern const nist_problem nist_problems[NIST_NPROBLEMS];

/* One problem's file. */
typedef struct {
	int k, n, nx;
	double start[2][NIST_MAX_K]; /* Start 1, Start 2 */
	double cert[NIST_MAX_K];     /* certified estimates */
	double cert_sd[NIST_MAX_K];  /* and their standard deviations */
	double rss, rsd;             /* certified RSS and residual std. dev. */
	int dof, nobs;
	double *y; /* n responses, as in the file (not logged) */
	double *x; /* n * nx predictors, observation i at x + nx * i */
} nist_data;

/*
 * Read the .dat file at path for a problem with nx predictors.  The line
 * ranges are taken from the header (lines 5-7).  Returns 0, or -1 with a
 * message in msg (msglen bytes) on a read or format error; d is then
 * empty.
 */
int nist_load(const char *path, int nx, nist_data *d, char *msg,
              size_t msglen);
void nist_free(nist_data *d);

/* The value the model is fitted to: y, or log(y) when p->log_y. */
double nist_response(const nist_problem *p, double y);

/* Residual sum of squares of the model at b over the data. */
double nist_rss(const nist_problem *p, const nist_data *d, const double *b);

#endif
