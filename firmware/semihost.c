/* Semihosting through BKPT 0xAB (the M-profile form): r0 the operation, r1 its argument.
 * Our own two calls instead of newlib's rdimon, so that the image links nothing it does not use. */
#include <stdint.h>

#include "semihost.h"

enum {
    SYS_WRITE0 = 0x04,
    SYS_EXIT = 0x18,
    SYS_EXIT_EXTENDED = 0x20,
    ADP_STOPPED_APPLICATION_EXIT = 0x20026
};

static uintptr_t semihost_call(uintptr_t op, const void *arg)
{
    register uintptr_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write(const char *text) { semihost_call(SYS_WRITE0, text); }

void semihost_exit(int status)
{
    /* SYS_EXIT_EXTENDED takes a block {reason, subcode}: the subcode is the exit status. */
    const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    semihost_call(SYS_EXIT_EXTENDED, block);
    /* A host without the extended call: plain SYS_EXIT cannot carry a status on AArch32,
     * so failure is reported as a stop for another reason (QEMU exits with 1 then). */
    semihost_call(SYS_EXIT, (const void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT : 0x20023));
    for (;;) {
    }
}
