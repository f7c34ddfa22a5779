/* Drives by name, as the library enumerates them (dose_drive_count, dose_drive_info). The numbers
 * are accepted too (the paper's D: 0 cam, 1 hydraulic), so that a config written from the C
 * API's values still reads. */
#include "drive.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dose.h"

int drive_parse(const char *text)
{
    int drive = dose_drive_find(text);
    if (drive >= 0) return drive;
    char *end;
    long number = strtol(text, &end, 10);
    if (end != text && *end == '\0' && number >= 0 && number < dose_drive_count()) return (int)number;
    return -1;
}

const char *drive_name(int drive)
{
    dose_drive_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    return dose_drive_info(drive, &info) == DOSE_OK ? info.name : "?";
}

int drive_reports(int drive)
{
    dose_drive_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    return dose_drive_info(drive, &info) == DOSE_OK ? info.reports : 0;
}

int drive_count(void) { return dose_drive_count(); }

/* The paper's order for the built-in pair (hydraulic before cam), then the others by number. */
int drive_listed(int k) { return k < 2 && dose_drive_count() >= 2 ? 1 - k : k; }

const char *drive_names(char *out, size_t size)
{
    int n = dose_drive_count(), used = 0;
    out[0] = '\0';
    for (int k = 0; k < n && used >= 0 && (size_t)used < size; k++)
        used += snprintf(out + used, size - (size_t)used, "%s%s", k == 0 ? "" : k == n - 1 ? " or " : ", ",
                         drive_name(drive_listed(k)));
    return out;
}

double drive_param_default(const dose_param_info_t *p, int index, int drive)
{
    double value = 0.0;
    (void)p;
    dose_param_default(index, drive, &value);
    return value;
}

int drive_param_info(int index, int drive, dose_param_info_t *p)
{
    memset(p, 0, sizeof *p);
    p->size = sizeof *p;
    if (dose_param_info(index, p) != DOSE_OK) return 0;
    return drive < 0 || (p->drives & (1 << drive)) != 0;
}
