/* The drives by name, as the library lists them and the command line and config files spell them. */
#ifndef DOSESIM_DRIVE_H
#define DOSESIM_DRIVE_H

#include <stddef.h>

#include "dose.h"

/* The drive of that name ("hydraulic", "cam", ...) or number ("1", "0"); -1 otherwise. */
int drive_parse(const char *text);
/* Its name ("hydraulic"). */
const char *drive_name(int drive);
/* Its DOSE_REPORTS_* flags. */
int drive_reports(int drive);
int drive_count(void);
/* The k-th drive in listing order (columns, default designs of compare): hydraulic, cam, others. */
int drive_listed(int k);
/* "hydraulic or cam": every drive's name, for messages. */
const char *drive_names(char *out, size_t size);
/* Parameter `index`'s default for a drive. */
double drive_param_default(const dose_param_info_t *p, int index, int drive);
/* Parameter `index` of the library's table into *p; 1 if it exists and the drive uses it (drive
 * < 0: any drive), else 0. */
int drive_param_info(int index, int drive, dose_param_info_t *p);

#endif
