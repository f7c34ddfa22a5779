/* The one copy-out of a size-versioned struct (docs/api.md, "Size-versioned structs"). */
#include <string.h>

#include "dose.h"
#include "struct_copy.h"

int dose_struct_copy_out(void *dst, const void *full, size_t full_size)
{
    uint32_t size;
    memcpy(&size, dst, sizeof size);
    if (size < sizeof(uint32_t)) return DOSE_EINVAL;
    if (size > full_size) size = (uint32_t)full_size;
    memcpy(dst, full, size);
    memcpy(dst, &size, sizeof size);
    return DOSE_OK;
}
