/* sil_scenario.h: the plant side. Everything the controllers get from the model goes through
 * read_sensors(); the true flow is measured here, for the verdict only. */
#include "cam_controller.h"
#include "dose.h"
#include "dosing_controller.h"
#include "sil_scenario.h"

static double get(const dose_model_t *m, const char *name)
{
    double v = 0.0;
    dose_get(m, name, &v);
    return v;
}

/* What a data sheet gives the firmware: the plunger's area and stroke, and the pump head's
 * compliance (dead volume plus swept volume, over the liquid's bulk modulus with the barrel's
 * give; docs/model.md, "Derived constants"). */
typedef struct pump_data {
    double area, stroke, compliance;
} pump_data_t;

static pump_data_t pump_data(const dose_model_t *m)
{
    const double pi = 3.14159265358979323846;
    double bore = get(m, "dispenser.bore"), E = get(m, "dispenser.liquid_modulus");
    double K = (1.0 + bore * E / (get(m, "dispenser.wall_thickness") * get(m, "dispenser.wall_modulus"))) / E;
    pump_data_t d;
    d.area = pi * bore * bore / 4.0;
    d.stroke = get(m, "plunger.stroke");
    d.compliance = K * (get(m, "dispenser.dead_volume") + d.area * d.stroke);
    return d;
}

typedef struct plant_reading {
    double x, p_disp, v_out;
} plant_reading_t;

static plant_reading_t read_plant(const dose_model_t *m)
{
    dose_state_t st;
    st.size = sizeof st;
    dose_get_state(m, &st);
    plant_reading_t r = {st.x, st.p_disp, st.v_out};
    return r;
}

/* ---- the verdict ---------------------------------------------------------------------------- */

/* The settling check of one step: the strokes that start at or after it and end before the
 * next step; the last of them off the set point by more than the bound ends the settling. */
typedef struct settle_window {
    const char *name;
    double t_from, t_to;    /* s */
    double settled_at;      /* end of the last stroke off the set point, s (t_from if none) */
    double worst_after;     /* largest |error| of the strokes after settled_at */
    unsigned long n_after;  /* strokes after settled_at */
} settle_window_t;

static void window_add(settle_window_t *w, double bound, double t_start, double t_end, double error)
{
    if (t_start < w->t_from || t_end >= w->t_to) return; /* a stroke a step cut short is neither */
    double magnitude = error < 0.0 ? -error : error;
    if (!(magnitude <= bound)) { /* off (or NaN): settling starts over */
        w->settled_at = t_end;
        w->worst_after = 0.0;
        w->n_after = 0;
        return;
    }
    if (magnitude > w->worst_after) w->worst_after = magnitude;
    w->n_after++;
}

static char *append_text(char *p, const char *text)
{
    while (*text) *p++ = *text++;
    return p;
}

static char *append_uint(char *p, unsigned long v)
{
    char digits[24], *d = digits + sizeof digits;
    *--d = '\0';
    do *--d = (char)('0' + v % 10u), v /= 10u; while (v != 0);
    return append_text(p, d);
}

/* three strokes at least after settling, inside the stated time; the line formatted here
 * keeps the example free of stdio */
static int window_verdict(const settle_window_t *w, double settle_time, double bound)
{
    int ok = w->settled_at - w->t_from <= settle_time && w->n_after >= 3;
    char line[200], *p = line;
    p = append_text(p, "# ");
    p = append_text(p, w->name);
    p = append_text(p, ok ? ": settled in " : ": NOT settled in ");
    p = append_uint(p, (unsigned long)((w->settled_at - w->t_from) * 1000.0 + 0.5));
    p = append_text(p, " ms (bound ");
    p = append_uint(p, (unsigned long)(settle_time * 1000.0 + 0.5));
    p = append_text(p, " ms), then within ");
    p = append_uint(p, (unsigned long)(w->worst_after * 1e6 + 0.5));
    p = append_text(p, " ppm of the set point (bound ");
    p = append_uint(p, (unsigned long)(bound * 1e6 + 0.5));
    p = append_text(p, " ppm) over ");
    p = append_uint(p, w->n_after);
    p = append_text(p, " strokes\n");
    *p = '\0';
    sil_emit_text(line);
    return !ok;
}

static int report(settle_window_t *w, double settle_time, double bound)
{
    int failed = 0;
    for (int k = 0; k < 3; k++) failed += window_verdict(&w[k], settle_time, bound);
    return failed;
}

static void emit(settle_window_t *w, double bound, const sil_row_t *row, double t_start)
{
    sil_emit_row(row);
    for (int k = 0; k < 3; k++) window_add(&w[k], bound, t_start, row->t, (row->flow_true - row->setpoint) / row->setpoint);
}

static int model_failed(const dose_model_t *m)
{
    sil_emit_text("# SIL: the model failed: ");
    sil_emit_text(dose_last_error(m));
    sil_emit_text("\n");
    return 1;
}

/* ---- hydraulic drive: stroke rate and limit switches ------------------------------------------ */

static int hydraulic_scenario(void *mem, size_t size)
{
    dose_model_t *m = dose_model_init_in(mem, size, DOSE_DRIVE_HYDRAULIC);
    if (m == NULL) return 1;
    pump_data_t d = pump_data(m);
    dosing_controller_config_t cfg;
    cfg.tick = SIL_TICK;
    cfg.plunger_area = d.area, cfg.stroke = d.stroke, cfg.head_compliance = d.compliance;
    cfg.top_switch = 0.998 * d.stroke;
    cfg.bottom_switch = 0.002 * d.stroke;
    cfg.rate_min = 1.0 / 60.0;
    cfg.rate_max = 1.0; /* above what the pump can do: the plant limits first */
    cfg.kp = 0.2, cfg.ki = 0.6;
    dosing_controller_t c;
    dosing_controller_init(&c, &cfg, SIL_HYD_FLOW_1);
    settle_window_t w[3] = {
        {"hydraulic: start at 150 mL/min", 0.0, SIL_HYD_T_SETPOINT, 0.0, 0.0, 0},
        {"hydraulic: set point 150 -> 200 mL/min", SIL_HYD_T_SETPOINT, SIL_HYD_T_PRESSURE, SIL_HYD_T_SETPOINT, 0.0, 0},
        {"hydraulic: consumer pressure 6 -> 12 MPa", SIL_HYD_T_PRESSURE, SIL_HYD_T_END, SIL_HYD_T_PRESSURE, 0.0, 0},
    };
    sil_emit_text("# hydraulic: steps at t = 15 s (set point) and 35 s (consumer pressure); command: strokes/min\n");

    unsigned long n = (unsigned long)(SIL_HYD_T_END / SIL_TICK + 0.5);
    double v_stroke_start = 0.0, t_stroke_start = -1.0, setpoint_of_stroke = SIL_HYD_FLOW_1;
    for (unsigned long k = 1; k <= n; k++) {
        double t = (double)k * SIL_TICK;
        if (t >= SIL_HYD_T_SETPOINT && c.setpoint != SIL_HYD_FLOW_2) dosing_controller_set_flow(&c, SIL_HYD_FLOW_2);
        if (t >= SIL_HYD_T_PRESSURE && get(m, "line.delivery_pressure") != SIL_HYD_PRESSURE_2 &&
            dose_set(m, "line.delivery_pressure", SIL_HYD_PRESSURE_2) != DOSE_OK)
            return model_failed(m);
        if (dose_step(m, SIL_TICK, c.u) != DOSE_OK) return model_failed(m);
        plant_reading_t r = read_plant(m);
        dosing_sensors_t s = {r.x, r.p_disp};
        int finished = dosing_controller_tick(&c, &s);
        if (c.t_stroke_start == t_stroke_start) continue;
        if (finished) { /* a stroke ended and the next began in this tick */
            sil_row_t row = {DOSE_DRIVE_HYDRAULIC, t, setpoint_of_stroke, (r.v_out - v_stroke_start) / (t - t_stroke_start),
                             c.flow, c.rate, get(m, "line.delivery_pressure")};
            emit(w, SIL_HYD_SETTLE_ERROR, &row, t_stroke_start);
        }
        v_stroke_start = r.v_out;
        t_stroke_start = c.t_stroke_start;
        setpoint_of_stroke = c.stroke_setpoint;
    }
    return report(w, SIL_HYD_SETTLE_TIME, SIL_HYD_SETTLE_ERROR);
}

/* ---- cam drive: shaft speed -------------------------------------------------------------------- */

static int cam_scenario(void *mem, size_t size)
{
    dose_model_t *m = dose_model_init_in(mem, size, DOSE_DRIVE_CAM);
    if (m == NULL) return 1;
    pump_data_t d = pump_data(m);
    cam_controller_config_t cfg;
    cfg.tick = SIL_TICK;
    cfg.plunger_area = d.area, cfg.stroke = d.stroke, cfg.head_compliance = d.compliance;
    cfg.u_min = 0.5; /* at 8 MPa the motor stalls near u = 0.3, at 10 MPa near 0.5 (docs/firmware.md) */
    cfg.u_max = 1.0;
    cfg.u_start = 0.8;
    cfg.kp = 4.0, cfg.ki = 8.0;
    cam_controller_t c;
    cam_controller_init(&c, &cfg, SIL_CAM_FLOW_1);
    settle_window_t w[3] = {
        {"cam: start at 612 mL/min", 0.0, SIL_CAM_T_SETPOINT, 0.0, 0.0, 0},
        {"cam: set point 612 -> 606 mL/min", SIL_CAM_T_SETPOINT, SIL_CAM_T_PRESSURE, SIL_CAM_T_SETPOINT, 0.0, 0},
        {"cam: consumer pressure 6 -> 8 MPa", SIL_CAM_T_PRESSURE, SIL_CAM_T_END, SIL_CAM_T_PRESSURE, 0.0, 0},
    };
    sil_emit_text("# cam: steps at t = 10 s (set point) and 20 s (consumer pressure); command: u\n");

    /* the true revolution marks: the plunger through mid-stroke, interpolated as the
     * controller does, with V_out interpolated alike */
    unsigned long n = (unsigned long)(SIL_CAM_T_END / SIL_TICK + 0.5);
    plant_reading_t prev = read_plant(m);
    double t_mark = -1.0, v_mark = 0.0, setpoint_of_stroke = SIL_CAM_FLOW_1, mid = 0.5 * d.stroke;
    for (unsigned long k = 1; k <= n; k++) {
        double t = (double)k * SIL_TICK;
        if (t >= SIL_CAM_T_SETPOINT && c.setpoint != SIL_CAM_FLOW_2) cam_controller_set_flow(&c, SIL_CAM_FLOW_2);
        if (t >= SIL_CAM_T_PRESSURE && get(m, "line.delivery_pressure") != SIL_CAM_PRESSURE_2 &&
            dose_set(m, "line.delivery_pressure", SIL_CAM_PRESSURE_2) != DOSE_OK)
            return model_failed(m);
        if (dose_step(m, SIL_TICK, c.u) != DOSE_OK) return model_failed(m);
        plant_reading_t r = read_plant(m);
        cam_sensors_t s = {r.x, r.p_disp};
        int finished = cam_controller_tick(&c, &s);
        if (prev.x < mid && r.x >= mid) {
            double f = (mid - prev.x) / (r.x - prev.x);
            double t_cross = t - SIL_TICK + f * SIL_TICK, v_cross = prev.v_out + f * (r.v_out - prev.v_out);
            if (t_mark >= 0.0 && finished) {
                sil_row_t row = {DOSE_DRIVE_CAM, t_cross, setpoint_of_stroke, (v_cross - v_mark) / (t_cross - t_mark),
                                 c.flow, c.u, get(m, "line.delivery_pressure")};
                emit(w, SIL_CAM_SETTLE_ERROR, &row, t_mark);
            }
            t_mark = t_cross, v_mark = v_cross, setpoint_of_stroke = c.setpoint;
        }
        prev = r;
    }
    return report(w, SIL_CAM_SETTLE_TIME, SIL_CAM_SETTLE_ERROR);
}

int sil_scenarios(void *mem, size_t size)
{
    sil_emit_text("drive,t_s,setpoint_ml_min,flow_true_ml_min,flow_est_ml_min,command,p_line_mpa\n");
    int failed = hydraulic_scenario(mem, size);
    failed += cam_scenario(mem, size);
    return failed;
}
