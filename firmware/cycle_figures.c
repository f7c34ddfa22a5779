/* cycle_figures.h */
#include "cycle_figures.h"

const char *const cycle_figure_names[CYCLE_NFIGURES] = {
    "duration", "forward_duration", "v_delivered", "v_intake", "v_geometric",
    "volumetric_efficiency", "p_disp_max", "p_disp_min", "p_pow_max", "omega_min",
    "omega_max", "motor_torque_max", "e_motor", "mean_power", "pressure_angle_max",
};

void cycle_figures(const dose_cycle_t *c, double f[CYCLE_NFIGURES])
{
    f[0] = c->duration, f[1] = c->forward_duration, f[2] = c->v_delivered, f[3] = c->v_intake;
    f[4] = c->v_geometric, f[5] = c->volumetric_efficiency, f[6] = c->p_disp_max;
    f[7] = c->p_disp_min, f[8] = c->p_pow_max, f[9] = c->omega_min, f[10] = c->omega_max;
    f[11] = c->motor_torque_max, f[12] = c->e_motor, f[13] = c->mean_power;
    f[14] = c->pressure_angle_max;
}

const cycle_case_t cycle_cases[CYCLE_NCASES] = {{1e-8, 1e-5}, {0.0, 1e-4}};

dose_model_t *cycle_model(void *mem, size_t size, int drive, const cycle_case_t *c)
{
    dose_model_t *m = dose_model_init_in(mem, size, drive);
    if (m != NULL && c->rtol > 0.0 && dose_set(m, "solver.rtol", c->rtol) != DOSE_OK) return NULL;
    return m;
}
