/* CSV in SI units at full precision (scripts recompute from it), ASCII only so that every
 * spreadsheet reads the header. The mode is the DOSE_MODE_* number: 0 stuck, 1 sliding forward
 * (delivery), 2 sliding backward (intake), 3 at the bottom stop, 4 at the top stop. */
#include "csv.h"

static const char header[] =
    "t (s),phi (rad),omega (rad/s),x (m),v (m/s),p_pow (Pa),p_disp (Pa),Q1 (m^3/s),Q2 (m^3/s),"
    "drive_torque (N*m),motor_torque (N*m),u (1),mode\n";

void csv_write_header(FILE *f) { fputs(header, f); }

void csv_write_point(FILE *f, const series_point_t *p)
{
    /* t with 12 digits so that samples on the DT grid print as exact multiples. */
    fprintf(f, "%.12g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.6g,%d\n", p->t, p->phi,
            p->omega, p->x, p->v, p->p_pow, p->p_disp, p->q_delivery, p->q_supply, p->drive_torque,
            p->motor_torque, p->u, p->mode);
}
