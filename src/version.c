/* Run-time version: lets a program check the library it loaded against the header it built with. */
#include "dose.h"

#define DOSE_STRINGIFY2(x) #x
#define DOSE_STRINGIFY(x) DOSE_STRINGIFY2(x)

int dose_version(void) { return DOSE_VERSION_NUMBER; }

const char *dose_version_string(void)
{
    return DOSE_STRINGIFY(DOSE_VERSION_MAJOR) "." DOSE_STRINGIFY(DOSE_VERSION_MINOR) "." DOSE_STRINGIFY(
        DOSE_VERSION_PATCH);
}
