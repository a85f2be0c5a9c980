/*
 * calibrate.h - what the parts of `camcal calibrate` share: the options
 * (cmd_calibrate.c), the outputs (calibrate_out.c) and the runs: one
 * input, several views, a batch (calibrate_run.c).
 */
#ifndef CLI_CALIBRATE_H
#define CLI_CALIBRATE_H

#include "camcal.h"
#include "output.h"

typedef struct {
	cc_calib_opts co;
	int verbose;
	cc_format format;
	int width, height;
	const char *camera_name;
	const char *output, *outdir, *residuals, *plot;
	int joint;           /* every input is a view of one camera */
	cc_board board;      /* --board, --square: cols 0 when not given */
	unsigned long long given; /* the options given, 1 << (option -
	                             O_FIRST): 64 bits on every target */
	/* the lens model's options, resolved once all are read */
	cc_dist_model dist;
	int radial;          /* --radial N, -1: the model's default */
	int tangential;
	unsigned dflags;     /* --thin-prism, --tilt */
	const char *fix;     /* --fix LIST */
	int max_iter;        /* --max-iter N, 0: the model's default */
	/* --rig: the cameras in order, each with its views (NULL: --skip,
	   an instant it did not see); operands in argv order */
	int rig, ncams;
	struct rig_camera {
		const char *name;
		const char **files;
		int nfiles;
		cc_calib_opts co; /* its model: the options before the first
		                     --camera and after its own, resolved */
		int width, height; /* its --image-size, the same way */
	} cams[CC_RIG_MAXCAMS];
	double alpha;        /* --alpha A: the rectification's, -1 default */
} options;

/* The outputs of one calibration, all opened before it, all committed
   after it (or all discarded). */
typedef struct {
	cli_out cam, res, plot;
	int has_res, has_plot;
} outset;

/* Open the outputs o asks for, the camera at campath; 0, or -1 after a
   message (nothing is left behind). */
int outset_open(outset *s, const options *o, const char *campath);
/*
 * Write the camera, the residuals and the plot of c: one input (pts, mask
 * the points kept or NULL) or the views d.  0, or -1 after a message.
 */
int outset_write(outset *s, const options *o, const cc_calib *c,
                 const cc_points *pts, const cc_view_data *d);
/* Commit every output: 0, or -1 after a message. */
int outset_commit(outset *s);
void outset_abort(outset *s);

/* The -v summary on stderr; files names the views (joint), else NULL;
   nwarn warnings were printed just before it. */
void calibrate_summary(const char *name, const cc_calib *c,
                       char *const *files, int nwarn);

/* The runs; each returns an exit status. */
int calibrate_single(const options *o, const char *path);
int calibrate_joint(const options *o, int nfiles, char **files);
int calibrate_batch(const options *o, int nfiles, char **files);
int calibrate_rig(const options *o);

/* A warning when the pixels of name fall well outside o's --image-size. */
void check_size(const options *o, const cc_corr *p, size_t n,
                const char *name);

/* DIR/NAME.yaml for the first len bytes of name (malloc'd, or NULL). */
char *dir_yaml(const char *dir, const char *name, size_t len);
/* DIR/NAME.yaml for input path (NAME its base name without extension). */
char *batch_path(const char *dir, const char *path);

#endif
