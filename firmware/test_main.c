/* The Cortex-M test image: the library's cycles against the host's (check_cycles.c), the
 * memory the run took (model, stack high-water mark, newlib's heap), and on targets built with
 * FIRMWARE_SIL the controller example of examples/sil. The exit status is the number of
 * failures, through semihosting. */
#include <stdint.h>

#include "check_cycles.h"
#include "dose.h"
#include "newlib_glue.h"
#include "print.h"
#include "stack.h"

#ifdef FIRMWARE_SIL
#include "sil_scenario.h"
#endif

/* Caller memory for the model (dose_model_init_in): no heap for the library's objects. */
#define MODEL_MEMORY_BYTES 8704
static union {
    double align;
    unsigned char bytes[MODEL_MEMORY_BYTES];
} model_memory;

int main(void)
{
    print_str("libdose ");
    print_str(dose_version_string());
    print_str(" on " FIRMWARE_TARGET_NAME "\n");
    size_t need = dose_model_size();
    print_str("model size ");
    print_uint(need);
    print_str(" bytes (in static memory)\n");
    if (need > sizeof model_memory.bytes) {
        print_str("FAILED: MODEL_MEMORY_BYTES is smaller than dose_model_size()\n");
        return 1;
    }
    int failed = check_cycles(model_memory.bytes, sizeof model_memory.bytes);
    print_str("stack used by the cycle check ");
    print_uint(stack_used());
    print_str(" of ");
    print_uint(stack_size());
    print_str(" bytes; newlib heap used ");
    print_uint(heap_used());
    print_str(" bytes\n");
#ifdef FIRMWARE_SIL
    failed += sil_scenarios(model_memory.bytes, sizeof model_memory.bytes);
    print_str("stack used in all ");
    print_uint(stack_used());
    print_str(" bytes; newlib heap used ");
    print_uint(heap_used());
    print_str(" bytes\n");
#endif
    print_str(failed ? "FAILED\n" : "PASSED\n");
    return failed;
}
