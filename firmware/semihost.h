/* Semihosting: the image's only link to the outside (QEMU, or a debug probe on a board).
 * Two calls are used: SYS_WRITE0 for text and SYS_EXIT_EXTENDED for the exit status. */
#ifndef FIRMWARE_SEMIHOST_H
#define FIRMWARE_SEMIHOST_H

/* Write a NUL-terminated string to the host's console. */
void semihost_write(const char *text);
/* End the program with the status (0 success); QEMU exits with it. Never returns. */
void semihost_exit(int status) __attribute__((noreturn));

#endif
