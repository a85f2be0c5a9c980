/*
 * cmd.h - the subcommands.  Each takes (argc, argv) with argv[0] the
 * command's name and returns an exit status (cli.h).  The usage strings
 * are the man page's SYNOPSIS, word for word.
 */
#ifndef CLI_CMD_H
#define CLI_CMD_H

#include <stdio.h>

typedef struct {
	const char *name;
	int (*fn)(int argc, char **argv);
	const char *usage;
	const char *options; /* what --help adds after the usage, or NULL */
} cmd_def;

#define CMD_CALIBRATE_USAGE \
	"       camcal calibrate [-v] [--model perspective|affine] [--joint]\n" \
	"                        [--linear] [--no-normalize]\n" \
	"                        [--distortion fp|brown|rational|fisheye]\n" \
	"                        [--radial N] [--tangential] [--thin-prism] [--tilt]\n" \
	"                        [--fix LIST]\n" \
	"                        [--zero-skew] [--unit-aspect] [--fix-center]\n" \
	"                        [--max-iter N] [--xtol X] [--ftol X] [--gtol X]\n" \
	"                        [--format camcal|opencv|ros|kalibr] [--image-size WxH]\n" \
	"                        [--camera-name NAME] [--residuals FILE] [--plot FILE]\n" \
	"                        [--reject K] [--loss huber|cauchy] [--loss-scale PX]\n" \
	"                        [--ransac] [--seed N] [--ransac-threshold PX]\n" \
	"                        [--board COLSxROWS --square S [--board-warp]]\n" \
	"                        [-o FILE | -O DIR] [FILE ...]\n" \
	"       camcal calibrate --rig [model, solver, board and layout options]\n" \
	"                        [--alpha A] [-o FILE | -O DIR]\n" \
	"                        --camera NAME FILE|--skip... --camera NAME ...\n"
#define CMD_CALIBRATE_OPTIONS \
	"options (camcal(1) says more):\n" \
	"  -v                      a summary on stderr\n" \
	"  --model perspective|affine   the camera model (perspective)\n" \
	"  --joint                 every FILE is one view of one camera\n" \
	"  --linear                the DLT and its decomposition only\n" \
	"  --no-normalize          the chapter's raw system (1.24)\n" \
	"  --distortion fp|brown|rational|fisheye   the chapter's radial model\n" \
	"                          (fp), OpenCV's plumb_bob, rational or fisheye\n" \
	"  --radial N              radial terms, 0 to 3 (2), fisheye 0 to 4 (4)\n" \
	"  --tangential            p1, p2 (brown; rational frees them)\n" \
	"  --thin-prism, --tilt    s1..s4, tau_x tau_y (brown, rational)\n" \
	"  --fix LIST              fix the named coefficients at 0 (k3,k5)\n" \
	"  --zero-skew, --unit-aspect, --fix-center   fix theta, tie alpha to\n" \
	"                          beta, keep the principal point\n" \
	"  --max-iter N, --xtol X, --ftol X, --gtol X   the solver's limits\n" \
	"                          (200, 1e-10, 1e-14, 1e-12)\n" \
	"  --format camcal|opencv|ros|kalibr   the camera file's layout (camcal)\n" \
	"  --image-size WxH        recorded; ROS and Kalibr need it\n" \
	"  --camera-name NAME      ROS camera_name\n" \
	"  --residuals FILE        a line per point: index, observed, predicted, error\n" \
	"  --plot FILE             an SVG of the residuals\n" \
	"  --reject K              drop points beyond K robust sigmas, refit\n" \
	"  --loss huber|cauchy, --loss-scale PX   a robust loss (automatic scale)\n" \
	"  --ransac, --seed N, --ransac-threshold PX   RANSAC first (1, 2 px)\n" \
	"  --board COLSxROWS --square S   the FILEs list a board's corners, as\n" \
	"                          detectors write them (x y, or corners.vnl)\n" \
	"  --board-warp            refine the board's bow (kx, ky) with the camera\n" \
	"  -o FILE                 the camera file (standard output)\n" \
	"  -O DIR                  a batch: DIR/NAME.yaml per FILE, a table on stdout\n" \
	"  --rig                   several cameras that saw one target at the same\n" \
	"                          instants: --camera NAME, then its views in the\n" \
	"                          order of the instants (--skip: one it missed)\n" \
	"  --alpha A               the pair's rectification: -1 no scaling, 0 only\n" \
	"                          valid pixels, 1 all pixels (-1)\n"
#define CMD_PROJECT_OPTIONS \
	"options:\n" \
	"  --nan                   nan nan for a point that cannot be projected\n" \
	"  --camera-frame          the points are in the camera's frame (so they\n" \
	"                          are for a file without a pose: OpenCV, ROS)\n" \
	"  --view N                through view N's pose (or the view so named)\n" \
	"  --sigma                 each pixel's 1-sigma too: x y sx sy rho, from\n" \
	"                          the camcal file's covariance (first order)\n" \
	"  --camera NAME           that camera of a rig file (the points in the\n" \
	"                          reference camera's frame)\n"
#define CMD_UNPROJECT_USAGE \
	"       camcal unproject [--nan] [--normalized | --undistort |\n" \
	"                        --world [--view N]] [--camera NAME] CAMERA [FILE]\n"
#define CMD_UNPROJECT_OPTIONS \
	"options (the default: the unit ray x y z in the camera frame):\n" \
	"  --nan                   nan for a pixel without a ray\n" \
	"  --normalized            the ideal normalised point x/z y/z\n" \
	"  --undistort             the undistorted pixel under the same K\n" \
	"  --world                 the ray in the world: centre, then direction\n" \
	"  --view N                --world through view N's pose (or the view\n" \
	"                          so named)\n" \
	"  --camera NAME           that camera of a rig file (--world: in the\n" \
	"                          reference camera's frame)\n"
#define CMD_BOARD_USAGE \
	"       camcal board COLSxROWS --square S\n"
#define CMD_PROJECT_USAGE \
	"       camcal project [--nan] [--sigma] [--camera-frame | --view N]\n" \
	"                      [--camera NAME] CAMERA [FILE]\n"
#define CMD_DECOMPOSE_USAGE \
	"       camcal decompose [-o FILE] [FILE]\n"
#define CMD_CONVERT_USAGE \
	"       camcal convert --format camcal|opencv|ros|kalibr [--image-size WxH]\n" \
	"                      [--camera NAME] [-o FILE] CAMERA\n"
#define CMD_INFO_USAGE \
	"       camcal info [--sensor WxH] [--image-size WxH] [--camera NAME] CAMERA\n" \
	"       camcal info --sigma-map [--grid N] [--depth Z] [--plot FILE]\n" \
	"                   [--points FILE] [--image-size WxH] [--camera NAME]\n" \
	"                   CAMERA\n"
#define CMD_INFO_OPTIONS \
	"options:\n" \
	"  --sensor WxH            the sensor in mm: focal length in mm, pixel size\n" \
	"  --image-size WxH        the image size, for files without it\n" \
	"  --sigma-map             the 1-sigma of the projection over the image, a\n" \
	"                          table: u v sigma sx sy rho (first order)\n" \
	"  --grid N                N x N nodes, corners included (16; 2-200)\n" \
	"  --depth Z               of the camera-frame points (the world origin's)\n" \
	"  --plot FILE             the map as an SVG heat map\n" \
	"  --points FILE           calibration points drawn on it (repeatable)\n"

#define CMD_DIFF_USAGE \
	"       camcal diff [--grid N] [--no-rotation] [--image-size WxH]\n" \
	"                   [--plot FILE] CAM_A CAM_B\n"
#define CMD_DIFF_OPTIONS \
	"options:\n" \
	"  --grid N                N x N pixels compared, corners included (16)\n" \
	"  --no-rotation           compare the same camera-frame rays, without\n" \
	"                          fitting the rotation between the frames\n" \
	"  --image-size WxH        the image, when the files do not give it\n" \
	"  --plot FILE             the difference over the image as an SVG map\n"

int cmd_calibrate(int argc, char **argv);
int cmd_diff(int argc, char **argv);
int cmd_project(int argc, char **argv);
int cmd_unproject(int argc, char **argv);
int cmd_board(int argc, char **argv);
int cmd_decompose(int argc, char **argv);
int cmd_convert(int argc, char **argv);
int cmd_info(int argc, char **argv);

/* Print a command's usage ("usage:" then the synopsis) to f. */
void cmd_usage(const char *usage, FILE *f);
/* The usage on stderr; EXIT_USAGE. */
int cmd_usage_error(const char *usage);
/*
 * --help: the usage, then the options (may be NULL), on stdout; EXIT_OK,
 * or EXIT_FAIL on a write error.
 */
int cmd_help(const char *usage, const char *options);
/* Flush stdout: EXIT_OK, or EXIT_FAIL (with a message) on a write error. */
int cmd_flush(void);
/*
 * The options of the small commands: -h and (when allow_o) -o FILE into
 * *out.  Returns -1 to go on (optind at the operands), or the exit status
 * to leave with.
 */
int cmd_small_opts(int argc, char **argv, const char *usage, int allow_o,
                   const char **out);

#endif
