/* A design as a configuration file (the format cli/config.c reads): every parameter the drive
 * uses, with the value in force, so that the file alone reproduces the design. */
#ifndef DOSESIM_INI_WRITE_H
#define DOSESIM_INI_WRITE_H

#include <stdio.h>

#include "dose.h"

/* Write the drive and every parameter of m that its drive uses: reals with 17 significant
 * digits (the same double when read back), enumerations by label. comment: lines put first,
 * each after "# " (may be NULL). */
void ini_write_design(FILE *f, const dose_model_t *m, const char *comment);

#endif
