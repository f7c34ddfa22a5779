/* The registry of drives: the one place that lists them, in the order of their numbers (the
 * paper's D: 0 cam, 1 hydraulic). A build may append one more drive, defined elsewhere, with
 * -DDOSE_EXTRA_DRIVE=its_table (the Makefile's DRIVE_EXTRA: tests/drives/ has one that proves the
 * interface, docs/drives.md). Nothing else in the library names a drive. */
#include <string.h>

#include "model/drive.h"
#include "model/model_internal.h"

extern const dose_drive_t dose_drive_cam;
extern const dose_drive_t dose_drive_hydraulic;
#ifdef DOSE_EXTRA_DRIVE
extern const dose_drive_t DOSE_EXTRA_DRIVE;
#endif

static const dose_drive_t *const registry[] = {
    &dose_drive_cam,
    &dose_drive_hydraulic,
#ifdef DOSE_EXTRA_DRIVE
    &DOSE_EXTRA_DRIVE,
#endif
};

enum { N_DRIVES = (int)(sizeof registry / sizeof registry[0]) };

/* DOSE_USED_BY_* masks are 1 << drive in an int */
typedef char drives_fit_a_mask[N_DRIVES <= 16 ? 1 : -1];

int dose_drive_count(void) { return N_DRIVES; }

const dose_drive_t *dose_drive_at(int drive) { return drive >= 0 && drive < N_DRIVES ? registry[drive] : NULL; }

/* Each drive's parameter struct after the previous ones', at a multiple of sizeof(double). */
size_t dose_drive_params_offset(int drive)
{
    size_t offset = 0;
    for (int d = 0; d < drive && d < N_DRIVES; d++)
        offset += (registry[d]->params_size + sizeof(double) - 1) / sizeof(double) * sizeof(double);
    return offset;
}

int dose_drive_info(int drive, dose_drive_info_t *info)
{
    const dose_drive_t *d = dose_drive_at(drive);
    if (d == NULL || info == NULL) return DOSE_EINVAL;
    dose_drive_info_t full;
    memset(&full, 0, sizeof full);
    full.name = d->name;
    full.description = d->description;
    full.reports = d->reports;
    return dose_struct_copy_out(info, &full, sizeof full);
}

int dose_drive_find(const char *name)
{
    for (int d = 0; name != NULL && d < N_DRIVES; d++)
        if (strcmp(registry[d]->name, name) == 0) return d;
    return DOSE_EUNKNOWN;
}
