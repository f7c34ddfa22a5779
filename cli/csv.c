/* CSV in SI units at full precision: every number reads back as the very double the library
 * computed (number_text.h), so that scripts recompute from it exactly; ASCII only so that every
 * spreadsheet reads the header. The mode is the DOSE_MODE_* number: 0 stuck, 1 sliding forward
 * (delivery), 2 sliding backward (intake), 3 at the bottom stop, 4 at the top stop. */
#include "csv.h"

#include "number_text.h"

static const char header[] =
    "t (s),phi (rad),omega (rad/s),x (m),v (m/s),p_pow (Pa),p_disp (Pa),Q1 (m^3/s),Q2 (m^3/s),"
    "drive_torque (N*m),motor_torque (N*m),u (1),mode\n";

void csv_write_header(FILE *f) { fputs(header, f); }

void csv_write_point(FILE *f, const series_point_t *p)
{
    const double values[] = {p->t, p->phi, p->omega, p->x, p->v, p->p_pow, p->p_disp, p->q_delivery,
                             p->q_supply, p->drive_torque, p->motor_torque, p->u};
    for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) {
        number_print(f, values[k]);
        fputc(',', f);
    }
    fprintf(f, "%d\n", p->mode);
}
