/* sil_scenario.h: the plant side. Everything the controller gets from the model goes through
 * read_sensors(); the true flow is measured here for the verdict only. */
#include "dose.h"
#include "dosing_controller.h"
#include "sil_scenario.h"

static double get(const dose_model_t *m, const char *name)
{
    double v = 0.0;
    dose_get(m, name, &v);
    return v;
}

/* The pump's data sheet, as the firmware's configuration would hold it: the plunger's area and
 * stroke, and the pump head's compliance (dead volume plus swept volume, over the liquid's
 * bulk modulus with the barrel's give; docs/model.md, "Derived constants"). */
static dosing_controller_config_t controller_config(const dose_model_t *m)
{
    const double pi = 3.14159265358979323846;
    double bore = get(m, "dispenser.bore"), L = get(m, "plunger.stroke");
    double area = pi * bore * bore / 4.0;
    double E = get(m, "dispenser.liquid_modulus");
    double K = (1.0 + bore * E / (get(m, "dispenser.wall_thickness") * get(m, "dispenser.wall_modulus"))) / E;
    dosing_controller_config_t cfg;
    cfg.tick = SIL_TICK;
    cfg.plunger_area = area;
    cfg.stroke = L;
    cfg.head_compliance = K * (get(m, "dispenser.dead_volume") + area * L);
    cfg.top_switch = 0.998 * L;
    cfg.bottom_switch = 0.002 * L;
    cfg.rate_min = 1.0 / 60.0;
    cfg.rate_max = 1.0; /* above what the pump can do: the plant limits first */
    cfg.kp = 0.2;
    cfg.ki = 0.6;
    return cfg;
}

static void read_sensors(const dose_model_t *m, dosing_sensors_t *s)
{
    dose_state_t st;
    st.size = sizeof st;
    dose_get_state(m, &st);
    s->x = st.x;
    s->p_head = st.p_disp;
}

static double delivered(const dose_model_t *m)
{
    dose_state_t st;
    st.size = sizeof st;
    dose_get_state(m, &st);
    return st.v_out;
}

/* The settling check of one step: the strokes that start at or after it and end before the
 * next step; the last of them off the set point by more than SIL_SETTLE_ERROR ends the
 * settling time. */
typedef struct settle_window {
    const char *name;
    double t_from, t_to;    /* s */
    double settled_at;      /* end of the last stroke off the set point, s (t_from if none) */
    double worst_after;     /* largest |error| of the strokes after settled_at */
    unsigned long n_after;  /* strokes after settled_at */
} settle_window_t;

static void window_add(settle_window_t *w, double t_start, double t_end, double error)
{
    if (t_start < w->t_from || t_end >= w->t_to) return; /* a stroke the next step cut short is neither */
    double magnitude = error < 0.0 ? -error : error;
    if (!(magnitude <= SIL_SETTLE_ERROR)) { /* off (or NaN): settling starts over */
        w->settled_at = t_end;
        w->worst_after = 0.0;
        w->n_after = 0;
        return;
    }
    if (magnitude > w->worst_after) w->worst_after = magnitude;
    w->n_after++;
}

/* three strokes at least after settling, inside the stated time */
static int window_verdict(const settle_window_t *w)
{
    char line[160];
    int ok = w->settled_at - w->t_from <= SIL_SETTLE_TIME && w->n_after >= 3;
    sil_emit_text("# ");
    sil_emit_text(w->name);
    sil_emit_text(ok ? ": settled" : ": NOT settled");
    /* integer formatting here keeps the example free of stdio */
    unsigned long ms = (unsigned long)((w->settled_at - w->t_from) * 1000.0 + 0.5);
    unsigned long ppm = (unsigned long)(w->worst_after * 1e6 + 0.5);
    char *p = line;
    const char *parts[] = {" in ", " ms (bound ", " ms), then within ", " ppm of the set point (bound ",
                           " ppm) over ", " strokes\n"};
    unsigned long values[] = {ms, (unsigned long)(SIL_SETTLE_TIME * 1000.0), ppm,
                              (unsigned long)(SIL_SETTLE_ERROR * 1e6 + 0.5), w->n_after};
    for (int i = 0; i < 6; i++) {
        for (const char *q = parts[i]; *q;) *p++ = *q++;
        if (i < 5) {
            char digits[24], *d = digits + sizeof digits;
            unsigned long v = values[i];
            *--d = '\0';
            do *--d = (char)('0' + v % 10u), v /= 10u; while (v != 0);
            while (*d) *p++ = *d++;
        }
    }
    *p = '\0';
    sil_emit_text(line);
    return !ok;
}

int sil_scenarios(void *mem, size_t size)
{
    dose_model_t *m = dose_model_init_in(mem, size, DOSE_DRIVE_HYDRAULIC);
    if (m == NULL) {
        sil_emit_text("# SIL: cannot place the model in its memory\n");
        return 1;
    }
    dosing_controller_config_t cfg = controller_config(m);
    dosing_controller_t c;
    dosing_controller_init(&c, &cfg, SIL_FLOW_1);
    settle_window_t windows[3] = {
        {"start at 150 mL/min", 0.0, SIL_T_SETPOINT, 0.0, 0.0, 0},
        {"set point 150 -> 200 mL/min", SIL_T_SETPOINT, SIL_T_PRESSURE, SIL_T_SETPOINT, 0.0, 0},
        {"consumer pressure 6 -> 12 MPa", SIL_T_PRESSURE, SIL_T_END, SIL_T_PRESSURE, 0.0, 0},
    };
    sil_emit_text("# steps at t = 15 s (set point) and 35 s (consumer pressure)\n");
    sil_emit_text("t_s,setpoint_ml_min,flow_true_ml_min,flow_est_ml_min,rate_per_min,p_line_mpa\n");

    unsigned long n = (unsigned long)(SIL_T_END / SIL_TICK + 0.5);
    double u = 0.0, v_stroke_start = 0.0, t_stroke_start = -1.0, setpoint_of_stroke = SIL_FLOW_1;
    int setpoint_stepped = 0, pressure_stepped = 0;
    for (unsigned long k = 1; k <= n; k++) {
        double t = (double)k * SIL_TICK;
        if (!setpoint_stepped && t >= SIL_T_SETPOINT) {
            dosing_controller_set_flow(&c, SIL_FLOW_2);
            setpoint_stepped = 1;
        }
        if (!pressure_stepped && t >= SIL_T_PRESSURE) {
            if (dose_set(m, "line.delivery_pressure", SIL_PRESSURE_2) != DOSE_OK) break;
            pressure_stepped = 1;
        }
        if (dose_step(m, SIL_TICK, u) != DOSE_OK) {
            sil_emit_text("# SIL: the model failed: ");
            sil_emit_text(dose_last_error(m));
            sil_emit_text("\n");
            return 1;
        }
        dosing_sensors_t s;
        read_sensors(m, &s);
        int finished = dosing_controller_tick(&c, &s);
        u = c.u;
        if (c.t_stroke_start == t_stroke_start) continue;
        double v = delivered(m); /* a stroke began in this tick */
        if (finished) {
            sil_row_t row;
            row.t = t;
            row.setpoint = setpoint_of_stroke;
            row.flow_true = (v - v_stroke_start) / (t - t_stroke_start);
            row.flow_est = c.flow;
            row.rate = c.rate;
            row.p_line = get(m, "line.delivery_pressure");
            sil_emit_row(&row);
            for (int w = 0; w < 3; w++)
                window_add(&windows[w], t_stroke_start, t, (row.flow_true - row.setpoint) / row.setpoint);
        }
        v_stroke_start = v;
        t_stroke_start = c.t_stroke_start;
        setpoint_of_stroke = c.stroke_setpoint;
    }
    int failed = 0;
    for (int w = 0; w < 3; w++) failed += window_verdict(&windows[w]);
    return failed;
}
