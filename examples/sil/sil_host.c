/* The SIL tests on the host: run examples/sil/sil_scenario.c against the model, print the
 * responses as CSV on stdout (one row per stroke; lines starting with # are the verdicts) and
 * exits with the number of failed checks. `make check-sil` runs it; plot_response.py draws
 * the CSV. */
#include <stdio.h>
#include <stdlib.h>

#include "dose.h"
#include "sil_scenario.h"

void sil_emit_text(const char *text) { fputs(text, stdout); }

void sil_emit_row(const sil_row_t *r)
{
    printf("%s,%.3f,%.4f,%.4f,%.4f,%.4f,%.3f\n", r->drive == DOSE_DRIVE_CAM ? "cam" : "hydraulic", r->t,
           r->setpoint * 6e7, r->flow_true * 6e7, r->flow_est * 6e7,
           r->drive == DOSE_DRIVE_CAM ? r->command : r->command * 60.0, r->p_line * 1e-6);
}

int main(void)
{
    size_t size = dose_model_size();
    void *mem = malloc(size);
    if (mem == NULL) {
        fprintf(stderr, "sil_host: no memory\n");
        return 1;
    }
    int failed = sil_scenarios(mem, size);
    free(mem);
    return failed != 0;
}
