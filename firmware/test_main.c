/* The Cortex-M test image: the library's cycles against the host's (check_cycles.c), the
 * memory the run took (model, stack high-water mark, newlib's heap), the error path (a refused
 * parameter and its message), and on targets built with
 * FIRMWARE_SIL the controller example of examples/sil. The exit status is the number of
 * failures, through semihosting. */
#include <stdint.h>

#include "check_cycles.h"
#include "dose.h"
#include "model_memory.h"
#include "newlib_glue.h"
#include "print.h"
#include "stack.h"

#ifdef FIRMWARE_SIL
#include "sil_scenario.h"
#endif

static firmware_model_memory_t model_memory;

/* A refused parameter: the library's error message (vsnprintf with %g) is what makes newlib
 * allocate; the figure is the input for a malloc-free build (docs/firmware.md). Fails when the
 * call is not refused, changes the value, or the message does not name the parameter. */
static int check_error_path(void)
{
    dose_model_t *m = dose_model_init_in(model_memory.bytes, sizeof model_memory.bytes, DOSE_DRIVE_HYDRAULIC);
    double before = 0.0, after = 0.0;
    size_t heap_before = heap_used();
    int failed = m == NULL || dose_get(m, "solver.rtol", &before) != DOSE_OK ||
                 dose_set(m, "solver.rtol", -0.5) != DOSE_ERANGE || dose_get(m, "solver.rtol", &after) != DOSE_OK ||
                 after != before;
    const char *message = m ? dose_last_error(m) : "";
    const char *p = message;
    while (*p && !(p[0] == 'r' && p[1] == 't' && p[2] == 'o' && p[3] == 'l')) p++;
    if (*p == '\0') failed = 1;
    print_str("error path: \"");
    print_str(message);
    print_str("\"; newlib heap taken by formatting it ");
    print_uint(heap_used() - heap_before);
    print_str(" bytes");
    print_str(failed ? "  FAILED\n" : "\n");
    return failed;
}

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
        print_str("FAILED: FIRMWARE_MODEL_BYTES (model_memory.h) is smaller than dose_model_size()\n");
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
    failed += check_error_path();
#ifdef FIRMWARE_SIL
    failed += sil_scenarios(model_memory.bytes, sizeof model_memory.bytes);
#endif
    print_str("stack used in all ");
    print_uint(stack_used());
    print_str(" bytes; newlib heap used ");
    print_uint(heap_used());
    print_str(" bytes\n");
    print_str(failed ? "FAILED\n" : "PASSED\n");
    return failed;
}
