/* The images' check of the library against the host: the cases of cycle_figures.c, every
 * figure within the case's bound of the host's (the reference header that
 * firmware/host_reference.c writes at build time). */
#ifndef FIRMWARE_CHECK_CYCLES_H
#define FIRMWARE_CHECK_CYCLES_H

/* Run the cycles in the model memory `mem` (`size` bytes); print every run's largest relative
 * difference and work counters beside the host's. Returns the number of failed runs. */
int check_cycles(void *mem, unsigned long size);

#endif
