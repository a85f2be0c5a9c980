/*
 * views.h - the views of a joint calibration as the command line reads
 * them: one correspondence file each, or with --board the corners a
 * detector wrote (one "x y" file per view, or a corners.vnl of many).
 */
#ifndef CLI_VIEWS_H
#define CLI_VIEWS_H

#include "camcal.h"

typedef struct {
	int n, cap;
	cc_points *pts;  /* each view's correspondences */
	char **names;    /* each view's name, UTF-8 (bytes escaped) */
	int skipped;     /* images of a corners.vnl without a board */
	int keep_empty;  /* set by the caller: such an image is an empty
	                    view (a rig's instant the camera missed) */
} viewset;

/*
 * Append the views of file path: its correspondences, or with board
 * (may be NULL) the board's corners it lists.  0, or -1 after a message.
 */
int views_load(viewset *v, const char *path, const cc_board *board);
/* Append an empty view (an instant missed); 0, or -1 after a message. */
int views_skip(viewset *v);
void views_free(viewset *v);

#endif
