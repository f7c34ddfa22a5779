/* The two drives by name, as the command line and config files spell them. */
#ifndef DOSESIM_DRIVE_H
#define DOSESIM_DRIVE_H

/* DOSE_DRIVE_HYDRAULIC for "hydraulic" or "1", DOSE_DRIVE_CAM for "cam" or "0"; -1 otherwise. */
int drive_parse(const char *text);
/* "hydraulic" or "cam". */
const char *drive_name(int drive);

#endif
