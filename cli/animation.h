/* The mechanism of a run over its last cycle, animated in the report: the driven shaft (the cam,
 * or the pump shaft of the hydraulic drive) turning, the plunger moving, the supply and delivery
 * valves opening and closing, and a time cursor on the report's figure. SVG with a small inline
 * script; nothing outside the page. */
#ifndef DOSESIM_ANIMATION_H
#define DOSESIM_ANIMATION_H

#include <stdio.h>

#include "design.h"
#include "simulate.h"
#include "svg.h"

/* Write the section (a heading, the drawing, the script). Nothing when no samples were kept. */
void animation_write(FILE *f, const design_t *d, const run_result_t *r, const plot_t *plot);

#endif
