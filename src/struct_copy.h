/* struct_copy.h - the one copy-out of a size-versioned struct to the caller. */
#ifndef DOSE_STRUCT_COPY_H
#define DOSE_STRUCT_COPY_H

#include <stddef.h>

/* Copy the first min(caller's size, full_size) bytes of full to dst and that size into dst's
 * leading uint32_t size; the caller's bytes beyond are left alone (docs/api.md,
 * "Size-versioned structs"). DOSE_EINVAL if the caller's size is unset (< 4). */
int dose_struct_copy_out(void *dst, const void *full, size_t full_size);

#endif /* DOSE_STRUCT_COPY_H */
