/* libFuzzer target: the public API as a sequence of calls with hostile values, decoded from the
 * input. Each operation is one byte, its arguments the bytes after it:
 *
 *   set NAME VALUE     dose_set of a parameter (picked by index) to a value from the hostile
 *                      table, a multiple of its default, or eight raw bytes as a double
 *   set_string NAME    dose_set_string with a label or a malformed number
 *   validate, reset
 *   run_cycle          dose_run_cycle (the step budget capped, so that an input runs quickly)
 *   step DT U          dose_step
 *   set_state          dose_set_state with hostile fields
 *   motor KIND         a motor hook: Kloss-like, NaN after k calls, huge, negative, none
 *   cam KIND           a cam hook: harmonic, failing after k calls, NaN, none
 *   observer KIND      an observer that stops after k samples, with a hostile interval
 *
 * Always checked (abort: a finding): no crash, no sanitizer report, a failed dose_set leaves the
 * parameter as it was, a failed call leaves a message, and dose_last_error is a string.
 * Also checked (abort: a finding): a call that returns success carries a finite state, finite
 * cycle figures and finite samples (issue 14, finding 5). DOSE_FUZZ_STRICT=log in the
 * environment says each kind of such finding once and goes on, a survey rather than a stop;
 * DOSE_FUZZ_STRICT=0 leaves this check out. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dose.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct input {
    const uint8_t *p;
    size_t n;
} input_t;

static unsigned byte(input_t *in)
{
    if (in->n == 0) return 0;
    in->n--;
    return *in->p++;
}

static const double hostile[] = {
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-3, 1e3, 1e-6, 1e6, 1e-12, 1e12, 1e-20, 1e20, 1e-300, 1e300,
    DBL_MIN, DBL_MIN / 4.0, 5e-324, 1e-310, DBL_MAX, -DBL_MAX, HUGE_VAL, -HUGE_VAL, ((double)NAN), 3.14159265358979,
    6.28318530717959, 1e7, 1e9, 1e12, 0.02, 1e-4, 0.999999, 1.000001, 100.0, -1e-9, 0.1, 10.0
};
enum { NHOSTILE = sizeof hostile / sizeof hostile[0] };

static double raw_double(input_t *in)
{
    uint64_t bits = 0;
    for (int k = 0; k < 8; k++) bits = bits << 8 | byte(in);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static double value(input_t *in, double scale)
{
    unsigned b = byte(in);
    if (b < 0x80) return hostile[b % NHOSTILE];
    if (b < 0xf0) return scale * hostile[b % NHOSTILE];
    return raw_double(in);
}

/* ---- what the run produced, for the strict checks ------------------------------------------ */

static int strict; /* 1: a finding aborts (the default); 2 (DOSE_FUZZ_STRICT=log): each kind said once; 0: off */

static void finding(const char *what, const char *name, double v)
{
    if (strict == 2) { /* a survey of today's findings: each kind once, and fuzzing goes on */
        static char seen[64][160];
        static int nseen;
        char key[160];
        snprintf(key, sizeof key, "%s (%s = %s)", what, name, isnan(v) ? "nan" : v > 0 ? "+inf" : "-inf");
        for (int k = 0; k < nseen; k++)
            if (strcmp(seen[k], key) == 0) return;
        if (nseen < 64) snprintf(seen[nseen++], sizeof seen[0], "%s", key);
        fprintf(stderr, "fuzz_api finding: %s\n", key);
        return;
    }
    fprintf(stderr, "fuzz_api finding: %s (%s = %g)\n", what, name, v);
    abort();
}

static void check_finite(const char *what, const char *name, double v)
{
    if (strict && !isfinite(v)) finding(what, name, v);
}

static void check_state(const dose_model_t *m)
{
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    if (dose_get_state(m, &s) != DOSE_OK) return;
    const double fields[] = {s.t, s.phi, s.omega, s.x, s.v, s.p_pow, s.p_disp, s.v_out, s.v_in, s.e_motor, s.u};
    const char *names[] = {"t", "phi", "omega", "x", "v", "p_pow", "p_disp", "v_out", "v_in", "e_motor", "u"};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++)
        check_finite("a success with a non-finite state", names[k], fields[k]);
}

static void check_cycle(const dose_cycle_t *c)
{
    const double fields[] = {c->t_start, c->duration, c->forward_duration, c->v_delivered, c->v_intake,
                             c->v_geometric, c->volumetric_efficiency, c->p_disp_max, c->p_disp_min, c->p_pow_max,
                             c->omega_min, c->omega_max, c->motor_torque_max, c->e_motor, c->mean_power,
                             c->pressure_angle_max};
    const char *names[] = {"t_start", "duration", "forward_duration", "v_delivered", "v_intake", "v_geometric",
                           "volumetric_efficiency", "p_disp_max", "p_disp_min", "p_pow_max", "omega_min",
                           "omega_max", "motor_torque_max", "e_motor", "mean_power", "pressure_angle_max"};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++)
        check_finite("a successful cycle with a non-finite figure", names[k], fields[k]);
}

/* ---- hooks --------------------------------------------------------------------------------- */

typedef struct hooks {
    int motor_kind, cam_kind, observer_kind;
    unsigned long motor_calls, cam_calls, samples;
    unsigned long motor_fail_at, cam_fail_at, observer_stop_at;
    int bad_sample; /* a non-finite sample was seen during the current call */
} hooks_t;

static double motor(double omega_motor, void *user)
{
    hooks_t *h = user;
    h->motor_calls++;
    switch (h->motor_kind) {
    case 0: return 2.0 * (160.0 - omega_motor) / (1.0 + 0.01 * (160.0 - omega_motor) * (160.0 - omega_motor));
    case 1: return h->motor_calls >= h->motor_fail_at ? ((double)NAN) : 1.0;
    case 2: return 1e6;
    case 3: return -50.0;
    default: return h->motor_calls >= h->motor_fail_at ? HUGE_VAL : 0.5;
    }
}

static int cam(double phi, double s[3], void *user)
{
    hooks_t *h = user;
    h->cam_calls++;
    const double stroke = 0.01;
    s[0] = 0.5 * stroke * (1.0 - cos(phi));
    s[1] = 0.5 * stroke * sin(phi);
    s[2] = 0.5 * stroke * cos(phi);
    switch (h->cam_kind) {
    case 0: return 0;
    case 1: return h->cam_calls >= h->cam_fail_at;
    case 2:
        if (h->cam_calls >= h->cam_fail_at) s[1] = ((double)NAN);
        return 0;
    default: s[0] = 1e3 * s[0]; return 0; /* a lift far beyond the stroke */
    }
}

enum { MAX_SAMPLES = 200000 }; /* an input's samples at the most (observer below) */

static int observer(const dose_sample_t *s, void *user)
{
    hooks_t *h = user;
    h->samples++;
    const double fields[] = {s->t, s->phi, s->omega, s->x, s->v, s->p_pow, s->p_disp, s->q_delivery, s->q_supply,
                             s->motor_torque, s->drive_torque, s->load_torque};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++)
        if (!isfinite(fields[k])) h->bad_sample = 1;
    /* a grid of 1 s over a dose_step of 1e12 s asks for 1e12 samples, which the library gives:
     * the harness's observer stops such a run itself (a stop is a path worth fuzzing too), so
     * that libFuzzer's time limit never stands for a finding */
    if (h->samples >= MAX_SAMPLES) return 1;
    return h->observer_kind == 1 && h->samples >= h->observer_stop_at;
}

/* ---- the operations ------------------------------------------------------------------------ */

static int param_index(input_t *in) { return (int)(byte(in) % (unsigned)dose_param_count()); }

static void op_set(dose_model_t *m, input_t *in)
{
    dose_param_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    if (dose_param_info(param_index(in), &info) != DOSE_OK) abort();
    double before = 0.0, after = 0.0;
    dose_get(m, info.name, &before);
    double v = value(in, dose_model_drive(m) == DOSE_DRIVE_CAM ? info.default_cam : info.default_hydraulic);
    int rc = dose_set(m, info.name, v);
    dose_get(m, info.name, &after);
    if (rc != DOSE_OK && memcmp(&before, &after, sizeof before) != 0) {
        fprintf(stderr, "fuzz_api finding: a refused dose_set(%s, %g) changed the value from %g to %g\n", info.name,
                v, before, after);
        abort();
    }
    if (rc != DOSE_OK && dose_last_error(m)[0] == '\0') {
        fprintf(stderr, "fuzz_api finding: dose_set(%s, %g) failed (%d) without a message\n", info.name, v, rc);
        abort();
    }
}

static void op_set_string(dose_model_t *m, input_t *in)
{
    static const char *const texts[] = {"poly7", "user", "gear", "vane", "rodas5p", "dopri5", "", " ", "1e999",
                                        "-nan", "inf", "0x1p-1074", "1e-310", "  0.02  ", "0.02x", "3", "-1"};
    dose_param_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    dose_param_info(param_index(in), &info);
    dose_set_string(m, info.name, texts[byte(in) % (sizeof texts / sizeof texts[0])]);
}

/* Whatever the parameters say, a run of the fuzzer's takes at most this many steps. */
static void cap_budget(dose_model_t *m)
{
    double steps = 0.0;
    if (dose_get(m, "solver.max_steps", &steps) == DOSE_OK && steps > 2000.0) dose_set(m, "solver.max_steps", 2000.0);
    /* (a dose_step's own budget, since 1.2) */
    if (dose_get(m, "solver.max_steps_per_tick", &steps) == DOSE_OK && steps > 2000.0)
        dose_set(m, "solver.max_steps_per_tick", 2000.0);
}

static void op_run_cycle(dose_model_t *m, hooks_t *h)
{
    cap_budget(m);
    dose_cycle_t c;
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    h->bad_sample = 0;
    if (dose_run_cycle(m, &c) == DOSE_OK) {
        check_cycle(&c);
        check_state(m);
        if (strict && h->bad_sample) finding("a successful cycle observed a non-finite sample", "sample", ((double)NAN));
    } else if (dose_last_error(m)[0] == '\0' && strict) {
        finding("dose_run_cycle failed without a message", "rc", 0.0);
    }
}

static void op_step(dose_model_t *m, input_t *in, hooks_t *h)
{
    cap_budget(m);
    double dt = value(in, 1e-3), u = value(in, 1.0);
    h->bad_sample = 0;
    if (dose_step(m, dt, u) == DOSE_OK) {
        check_state(m);
        if (strict && h->bad_sample) finding("a successful step observed a non-finite sample", "dt", dt);
    }
}

static void op_set_state(dose_model_t *m, input_t *in)
{
    dose_state_t s;
    memset(&s, 0, sizeof s);
    s.size = sizeof s;
    if (dose_get_state(m, &s) != DOSE_OK) return;
    unsigned which = byte(in);
    double v = value(in, 1.0);
    switch (which % 8) {
    case 0: s.t = v; break;
    case 1: s.phi = v; break;
    case 2: s.omega = v; break;
    case 3: s.x = v; break;
    case 4: s.v = v; break;
    case 5: s.p_disp = v; break;
    case 6: s.p_pow = v; break;
    default: s.mode = (int)(byte(in) % 7) - 1; break;
    }
    dose_set_state(m, &s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *env = getenv("DOSE_FUZZ_STRICT");
    strict = env == NULL || strcmp(env, "0") != 0;
    if (env != NULL && strcmp(env, "log") == 0) strict = 2;
    input_t in = {data, size};
    dose_model_t *m = dose_model_new(byte(&in) & 1 ? DOSE_DRIVE_HYDRAULIC : DOSE_DRIVE_CAM);
    if (m == NULL) abort();
    hooks_t h;
    memset(&h, 0, sizeof h);
    int runs = 0;
    for (int ops = 0; in.n > 0 && ops < 64; ops++) {
        unsigned op = byte(&in);
        switch (op % 10) {
        case 0: op_set(m, &in); break;
        case 1: op_set_string(m, &in); break;
        case 2: dose_validate(m); break;
        case 3: dose_reset(m); break;
        case 4:
            if (runs++ < 2) op_run_cycle(m, &h);
            break;
        case 5:
            if (runs++ < 2) op_step(m, &in, &h);
            break;
        case 6: op_set_state(m, &in); break;
        case 7:
            h.motor_kind = (int)(byte(&in) % 6), h.motor_calls = 0, h.motor_fail_at = byte(&in) * 97u;
            dose_set_motor(m, h.motor_kind == 5 ? NULL : motor, &h);
            break;
        case 8:
            h.cam_kind = (int)(byte(&in) % 5), h.cam_calls = 0, h.cam_fail_at = byte(&in) * 31u;
            dose_set_cam(m, h.cam_kind == 4 ? NULL : cam, &h);
            break;
        default: {
            h.observer_kind = (int)(byte(&in) % 3), h.samples = 0, h.observer_stop_at = byte(&in) * 13u;
            /* hostile, but not millions of samples a cycle: the library gives every sample asked
             * for (a 1e-300 s grid over a 10 s stall), and the fuzzer's time limit is not the
             * finding; 0 (every step), negative and non-finite intervals are passed as they are */
            double interval = value(&in, 1e-3);
            if (interval > 0.0 && interval < 1e-5) interval = 1e-5;
            dose_set_observer(m, h.observer_kind == 2 ? NULL : observer, &h, interval);
            break;
        }
        }
        if (strlen(dose_last_error(m)) > 4096) abort();
    }
    dose_model_free(m);
    return 0;
}
