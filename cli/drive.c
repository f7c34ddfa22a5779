/* Drive names. The numbers are the paper's D (0 cam, 1 hydraulic), accepted too so that a config
 * written from the C API's values still reads. */
#include "drive.h"

#include <string.h>

#include "dose.h"

int drive_parse(const char *text)
{
    if (strcmp(text, "hydraulic") == 0 || strcmp(text, "1") == 0) return DOSE_DRIVE_HYDRAULIC;
    if (strcmp(text, "cam") == 0 || strcmp(text, "0") == 0) return DOSE_DRIVE_CAM;
    return -1;
}

const char *drive_name(int drive) { return drive == DOSE_DRIVE_CAM ? "cam" : "hydraulic"; }

int drive_param_info(int index, int drive, dose_param_info_t *p)
{
    memset(p, 0, sizeof *p);
    p->size = sizeof *p;
    if (dose_param_info(index, p) != DOSE_OK) return 0;
    return drive < 0 || (p->drives & (1 << drive)) != 0;
}
