/*
 * report.h - the short account of a calibration for `calibrate -v` and
 * `info` (report.c).
 */
#ifndef CLI_REPORT_H
#define CLI_REPORT_H

#include <stdio.h>

#include "camcal.h"

/*
 * After the RMS and max the caller prints: the worst points (index from
 * 0, error), each view's figures and worst points (names: the views'
 * files, or NULL for c's own names), the 1-sigma of every free
 * parameter, the conditioning figures (the DLT's, the strongest
 * correlation of the covariance) and the warnings: nwarn of them already
 * printed above (calibrate), or, with nwarn < 0, those the file's
 * figures show (info).  Each line starts with in.
 */
void cli_report(FILE *f, const cc_calib *c, const char *const *names,
                int nwarn, const char *in);

#endif
