/* The C side of the binding's tests: built by tests/python/support.py with cc against the
 * public header and the static library, it runs the model through the C API alone so that the
 * Python binding's figures can be compared with the library's own.
 *
 *   reference layout                     sizeof and offsetof of every member of every API struct
 *   reference cycles DRIVE N [NAME=VALUE]...
 *                                        N cycles of DRIVE (0 cam, 1 hydraulic); one line per cycle:
 *                                        "cycle RC name=value ..." (%.17g, so exact)
 */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dose.h"

#define MEMBER(type, field) \
    printf("member %s %s %zu %zu\n", #type, #field, offsetof(type, field), sizeof(((type *)0)->field))
#define SIZE(type) printf("sizeof %s %zu\n", #type, sizeof(type))

static void layout(void)
{
    SIZE(dose_ode_stats_t);
    MEMBER(dose_ode_stats_t, size); MEMBER(dose_ode_stats_t, nfev); MEMBER(dose_ode_stats_t, nsteps);
    MEMBER(dose_ode_stats_t, naccept); MEMBER(dose_ode_stats_t, nreject); MEMBER(dose_ode_stats_t, nroots);
    MEMBER(dose_ode_stats_t, stiff); MEMBER(dose_ode_stats_t, h_last); MEMBER(dose_ode_stats_t, njac);
    MEMBER(dose_ode_stats_t, ndecomp);

    SIZE(dose_param_info_t);
    MEMBER(dose_param_info_t, size); MEMBER(dose_param_info_t, flags); MEMBER(dose_param_info_t, drives);
    MEMBER(dose_param_info_t, nlabels); MEMBER(dose_param_info_t, name); MEMBER(dose_param_info_t, unit);
    MEMBER(dose_param_info_t, doc); MEMBER(dose_param_info_t, labels);
    MEMBER(dose_param_info_t, default_cam); MEMBER(dose_param_info_t, default_hydraulic);
    MEMBER(dose_param_info_t, min); MEMBER(dose_param_info_t, max);

    SIZE(dose_state_t);
    MEMBER(dose_state_t, size); MEMBER(dose_state_t, mode); MEMBER(dose_state_t, t);
    MEMBER(dose_state_t, phi); MEMBER(dose_state_t, omega); MEMBER(dose_state_t, x);
    MEMBER(dose_state_t, v); MEMBER(dose_state_t, p_pow); MEMBER(dose_state_t, p_disp);
    MEMBER(dose_state_t, p7); MEMBER(dose_state_t, p8); MEMBER(dose_state_t, v_out);
    MEMBER(dose_state_t, v_in); MEMBER(dose_state_t, e_motor); MEMBER(dose_state_t, u);

    SIZE(dose_sample_t);
    MEMBER(dose_sample_t, size); MEMBER(dose_sample_t, mode); MEMBER(dose_sample_t, t);
    MEMBER(dose_sample_t, phi); MEMBER(dose_sample_t, omega); MEMBER(dose_sample_t, x);
    MEMBER(dose_sample_t, v); MEMBER(dose_sample_t, p_pow); MEMBER(dose_sample_t, p_disp);
    MEMBER(dose_sample_t, p7); MEMBER(dose_sample_t, p8); MEMBER(dose_sample_t, v_out);
    MEMBER(dose_sample_t, v_in); MEMBER(dose_sample_t, e_motor); MEMBER(dose_sample_t, u);
    MEMBER(dose_sample_t, q_delivery); MEMBER(dose_sample_t, q_supply); MEMBER(dose_sample_t, q_unload);
    MEMBER(dose_sample_t, motor_torque); MEMBER(dose_sample_t, drive_torque);
    MEMBER(dose_sample_t, load_torque); MEMBER(dose_sample_t, pressure_angle); MEMBER(dose_sample_t, q_relief);

    SIZE(dose_cycle_t);
    MEMBER(dose_cycle_t, size); MEMBER(dose_cycle_t, flags); MEMBER(dose_cycle_t, t_start);
    MEMBER(dose_cycle_t, duration); MEMBER(dose_cycle_t, forward_duration);
    MEMBER(dose_cycle_t, v_delivered); MEMBER(dose_cycle_t, v_intake); MEMBER(dose_cycle_t, v_geometric);
    MEMBER(dose_cycle_t, volumetric_efficiency); MEMBER(dose_cycle_t, p_disp_max);
    MEMBER(dose_cycle_t, p_disp_min); MEMBER(dose_cycle_t, p_pow_max); MEMBER(dose_cycle_t, omega_min);
    MEMBER(dose_cycle_t, omega_max); MEMBER(dose_cycle_t, motor_torque_max); MEMBER(dose_cycle_t, e_motor);
    MEMBER(dose_cycle_t, mean_power); MEMBER(dose_cycle_t, pressure_angle_max);
    MEMBER(dose_cycle_t, nsteps); MEMBER(dose_cycle_t, nrejected); MEMBER(dose_cycle_t, nfev);
    MEMBER(dose_cycle_t, nevents); MEMBER(dose_cycle_t, njac); MEMBER(dose_cycle_t, ndecomp);

    SIZE(dose_ode_method_info_t);
    MEMBER(dose_ode_method_info_t, size); MEMBER(dose_ode_method_info_t, name);
    MEMBER(dose_ode_method_info_t, order); MEMBER(dose_ode_method_info_t, error_order);
    MEMBER(dose_ode_method_info_t, dense_order); MEMBER(dose_ode_method_info_t, uses_jacobian);
    MEMBER(dose_ode_method_info_t, fixed_step); MEMBER(dose_ode_method_info_t, long_steps);

    SIZE(dose_drive_info_t);
    MEMBER(dose_drive_info_t, size); MEMBER(dose_drive_info_t, name);
    MEMBER(dose_drive_info_t, description); MEMBER(dose_drive_info_t, reports);

    SIZE(dose_cycle_run_t);
    MEMBER(dose_cycle_run_t, size); MEMBER(dose_cycle_run_t, kept);

    SIZE(dose_recorder_t);
    MEMBER(dose_recorder_t, size); MEMBER(dose_recorder_t, sample_size); MEMBER(dose_recorder_t, interval);
    MEMBER(dose_recorder_t, samples); MEMBER(dose_recorder_t, lo); MEMBER(dose_recorder_t, hi);
    MEMBER(dose_recorder_t, capacity); MEMBER(dose_recorder_t, count); MEMBER(dose_recorder_t, total);
}

#define F(field) printf(" %s=%.17g", #field, (double)c.field)
#define U(field) printf(" %s=%llu", #field, (unsigned long long)c.field)

static int cycles(int drive, int n, int nsets, char **sets)
{
    dose_model_t *m = dose_model_new(drive);
    if (m == NULL) {
        fprintf(stderr, "dose_model_new(%d) failed\n", drive);
        return 1;
    }
    for (int i = 0; i < nsets; i++) {
        char *eq = strchr(sets[i], '=');
        if (eq == NULL) {
            fprintf(stderr, "%s: expected NAME=VALUE\n", sets[i]);
            return 1;
        }
        *eq = '\0';
        if (dose_set_string(m, sets[i], eq + 1) != DOSE_OK) {
            fprintf(stderr, "%s\n", dose_last_error(m));
            return 1;
        }
    }
    for (int k = 0; k < n; k++) {
        dose_cycle_t c;
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        int rc = dose_run_cycle(m, &c);
        printf("cycle %d", rc);
        printf(" flags=%d", c.flags);
        F(t_start); F(duration); F(forward_duration); F(v_delivered); F(v_intake); F(v_geometric);
        F(volumetric_efficiency); F(p_disp_max); F(p_disp_min); F(p_pow_max); F(omega_min);
        F(omega_max); F(motor_torque_max); F(e_motor); F(mean_power); F(pressure_angle_max);
        U(nsteps); U(nrejected); U(nfev); U(nevents); U(njac); U(ndecomp);
        printf("\n");
        if (rc < 0) break;
    }
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    dose_get_state(m, &s);
    printf("state mode=%d t=%.17g phi=%.17g omega=%.17g x=%.17g v=%.17g p_pow=%.17g p_disp=%.17g "
           "v_out=%.17g v_in=%.17g e_motor=%.17g u=%.17g\n",
           s.mode, s.t, s.phi, s.omega, s.x, s.v, s.p_pow, s.p_disp, s.v_out, s.v_in, s.e_motor, s.u);
    dose_model_free(m);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "layout") == 0) {
        layout();
        return 0;
    }
    if (argc >= 4 && strcmp(argv[1], "cycles") == 0)
        return cycles(atoi(argv[2]), atoi(argv[3]), argc - 4, argv + 4);
    fprintf(stderr, "usage: reference layout | reference cycles DRIVE N [NAME=VALUE]...\n");
    return 2;
}
