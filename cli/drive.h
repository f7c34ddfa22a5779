/* The two drives by name, as the command line and config files spell them. */
#ifndef DOSESIM_DRIVE_H
#define DOSESIM_DRIVE_H

#include "dose.h"

/* DOSE_DRIVE_HYDRAULIC for "hydraulic" or "1", DOSE_DRIVE_CAM for "cam" or "0"; -1 otherwise. */
int drive_parse(const char *text);
/* "hydraulic" or "cam". */
const char *drive_name(int drive);
/* Parameter `index` of the library's table into *p; 1 if it exists and the drive uses it (drive
 * < 0: any drive), else 0. */
int drive_param_info(int index, int drive, dose_param_info_t *p);

#endif
