/*
 * yaml_util.h - a thin layer over libyaml for the camera-file modules:
 * an emitter with sticky errors, and typed look-ups in a loaded document.
 */
#ifndef CC_YAML_UTIL_H
#define CC_YAML_UTIL_H

#include <stdio.h>
#include <yaml.h>

#include "camcal.h"

/* ---- writing ---- */

typedef struct {
	yaml_emitter_t em;
	FILE *f;
	int failed; /* an emitter or write error happened */
} cc_ye;

/* Start a stream and a document whose root is a block mapping. */
int cc_ye_begin(cc_ye *y, FILE *f, int explicit_start);
/* Close the root mapping, the document and the stream; flush. 0 on success. */
int cc_ye_end(cc_ye *y);
void cc_ye_str(cc_ye *y, const char *s);
void cc_ye_tagged_map(cc_ye *y, const char *tag); /* block map with tag */
void cc_ye_num(cc_ye *y, double v); /* %.17g */
void cc_ye_int(cc_ye *y, long v);
void cc_ye_bool(cc_ye *y, int v);
void cc_ye_map(cc_ye *y, int flow);
void cc_ye_map_end(cc_ye *y);
void cc_ye_seq(cc_ye *y, int flow);
void cc_ye_seq_end(cc_ye *y);
/* A flow sequence of n numbers. */
void cc_ye_vec(cc_ye *y, const double *v, int n);
/* A block sequence of r flow rows of c numbers, row-major input. */
void cc_ye_mat(cc_ye *y, const double *m, int r, int c);

/* ---- reading ---- */

typedef struct {
	yaml_document_t doc;
	int loaded;
	const char *name; /* for messages */
} cc_yr;

/* Largest camera file accepted, in bytes. */
#define CC_YAML_MAX_BYTES (1u << 20)

/*
 * Load the first document of f.  A leading "%YAML:1.0" line (OpenCV's
 * non-standard directive) is accepted.
 */
cc_status cc_yr_load(cc_yr *r, FILE *f, const char *name, cc_error *err);
void cc_yr_free(cc_yr *r);
yaml_node_t *cc_yr_root(cc_yr *r);
/* The value of key in mapping node m, or NULL. */
yaml_node_t *cc_yr_get(cc_yr *r, yaml_node_t *m, const char *key);
/* A scalar's text, or NULL when node is not a scalar. */
const char *cc_yr_text(yaml_node_t *node);
/* Typed values; each returns CC_OK or CC_ERR_FORMAT with a message naming
   the key and the file's line. */
cc_status cc_yr_num(cc_yr *r, yaml_node_t *m, const char *key, double *v,
                    cc_error *err);
cc_status cc_yr_int(cc_yr *r, yaml_node_t *m, const char *key, long lo,
                    long hi, long *v, cc_error *err);
/* Exactly n numbers, as a flat sequence or nested rows (row-major). */
cc_status cc_yr_vec(cc_yr *r, yaml_node_t *m, const char *key, double *v,
                    int n, cc_error *err);
/* Like cc_yr_vec on a node already found. */
cc_status cc_yr_node_vec(cc_yr *r, yaml_node_t *node, const char *what,
                         double *v, int n, cc_error *err);

#endif
