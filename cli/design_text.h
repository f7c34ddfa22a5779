/* A design in words, for titles: what was run, from which file and which command-line
 * settings, so that a report names the design it shows rather than its drive's defaults. */
#ifndef DOSESIM_DESIGN_TEXT_H
#define DOSESIM_DESIGN_TEXT_H

#include <stddef.h>
#include <stdio.h>

#include "design.h"

/* "Dosing system, hydraulic drive" or "Dosing system pump-a, cam drive": the drive once. */
void design_title(const design_t *d, char *out, size_t size);
/* "design: examples/cam.ini (6 settings), then plunger.stroke = 25mm (--set), ..." or "design:
 * the built-in defaults of the cam drive, then ...", escaped for XML. */
void design_describe_xml(FILE *f, const design_t *d);

#endif
