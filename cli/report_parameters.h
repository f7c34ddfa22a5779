/* The report's parameter table: every parameter the run's drives use, in engineering units with
 * the SI value beside, the rows set by a file or the command line highlighted. */
#ifndef DOSESIM_REPORT_PARAMETERS_H
#define DOSESIM_REPORT_PARAMETERS_H

#include <stdio.h>

#include "report.h"

void report_parameters(FILE *f, const report_t *r);

#endif
