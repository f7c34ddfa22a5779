/* The output the SIL scenario (examples/sil/sil_scenario.h) asks of the program that runs it,
 * in the Cortex-M image: the same CSV as the host's sil_host.c, through print.h. */
#include "dose.h"
#include "print.h"
#include "sil_scenario.h"

void sil_emit_text(const char *text) { print_str(text); }

void sil_emit_row(const sil_row_t *r)
{
    print_str(r->drive == DOSE_DRIVE_CAM ? "cam," : "hydraulic,");
    print_fixed(r->t, 3);
    print_str(",");
    print_fixed(r->setpoint * 6e7, 4);
    print_str(",");
    print_fixed(r->flow_true * 6e7, 4);
    print_str(",");
    print_fixed(r->flow_est * 6e7, 4);
    print_str(",");
    print_fixed(r->drive == DOSE_DRIVE_CAM ? r->command : r->command * 60.0, 4);
    print_str(",");
    print_fixed(r->p_line * 1e-6, 3);
    print_str("\n");
}
