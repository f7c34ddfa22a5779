/* The cam over its angle: lift, pressure angle and follower force of one cycle against the cam
 * angle (0…360°), the plots a cam designer reads (the time figure shows time, not angle). */
#ifndef DOSESIM_SVG_CAM_H
#define DOSESIM_SVG_CAM_H

#include <stddef.h>
#include <stdio.h>

#include "series.h"

/* An inline <svg> (for HTML) of the points first .. first+count-1 of s, one revolution. */
void svg_cam_write(FILE *f, const series_t *s, size_t first, size_t count, const char *title);

#endif
