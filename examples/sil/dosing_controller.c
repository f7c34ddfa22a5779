/* dosing_controller.h */
#include "dosing_controller.h"

static double clamp(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

static double feed_forward(const dosing_controller_t *c)
{
    return c->setpoint / (c->cfg.plunger_area * c->cfg.stroke);
}

/* The rate of a correction, and whether it is within the limits. */
static double corrected_rate(const dosing_controller_t *c, double correction) { return feed_forward(c) * (1.0 + correction); }

void dosing_controller_init(dosing_controller_t *c, const dosing_controller_config_t *cfg, double setpoint)
{
    c->cfg = *cfg;
    c->setpoint = c->stroke_setpoint = setpoint;
    c->t = 0.0;
    c->phase = DOSING_WAIT;
    c->u = 0.0;
    c->integral = 0.0;
    c->rate = clamp(feed_forward(c), cfg->rate_min, cfg->rate_max);
    c->t_stroke_start = -1.0;
    c->x_bottom = c->x_start = c->x_top = 0.0;
    c->p_bottom = c->p_start = c->p_top = 0.0;
    c->late = 0;
    c->strokes = 0;
    c->dose = c->flow = c->period = 0.0;
}

/* The rate follows a new set point at once (its feed-forward); the waiting stroke is timed by it. */
void dosing_controller_set_flow(dosing_controller_t *c, double setpoint)
{
    c->setpoint = setpoint;
    c->rate = clamp(corrected_rate(c, c->integral), c->cfg.rate_min, c->cfg.rate_max);
}

/* The PI law once per stroke on the relative error of the stroke just finished. */
static void update_rate(dosing_controller_t *c)
{
    const dosing_controller_config_t *g = &c->cfg;
    double e = (c->stroke_setpoint - c->flow) / c->stroke_setpoint;
    double integral = c->integral + g->ki * e;
    double rate = corrected_rate(c, g->kp * e + integral);
    /* anti-windup: keep the new integral only if the rate it gives is reachable, and not while
     * the pump is already running flat out and the error asks for more */
    int saturated = rate > g->rate_max || rate < g->rate_min;
    if (!(saturated || (c->late && e > 0.0))) c->integral = integral;
    c->rate = clamp(corrected_rate(c, g->kp * e + c->integral), g->rate_min, g->rate_max);
}

static void finish_stroke(dosing_controller_t *c)
{
    const dosing_controller_config_t *g = &c->cfg;
    c->period = c->t - c->t_stroke_start;
    c->dose = g->plunger_area * (c->x_top - c->x_start) - g->head_compliance * (c->p_top - c->p_start);
    c->flow = c->dose / c->period;
    c->strokes++;
    update_rate(c);
}

int dosing_controller_tick(dosing_controller_t *c, const dosing_sensors_t *s)
{
    const dosing_controller_config_t *g = &c->cfg;
    int finished = 0;
    c->t += g->tick;
    switch (c->phase) {
    case DOSING_WAIT:
        /* resting on the bottom: the stroke starts from here */
        c->x_bottom = s->x, c->p_bottom = s->p_head;
        if (c->t_stroke_start < 0.0 || c->t - c->t_stroke_start >= 1.0 / c->rate - 0.5 * g->tick) {
            if (c->t_stroke_start >= 0.0) {
                finish_stroke(c);
                finished = 1;
            }
            c->t_stroke_start = c->t;
            c->stroke_setpoint = c->setpoint;
            c->x_start = c->x_top = s->x, c->p_start = c->p_top = s->p_head;
            c->phase = DOSING_FORWARD;
            c->u = 1.0;
        }
        break;
    case DOSING_FORWARD:
        if (s->x > c->x_top) c->x_top = s->x, c->p_top = s->p_head;
        if (s->x >= g->top_switch) {
            c->phase = DOSING_RETURN;
            c->u = 0.0;
        }
        break;
    default: /* DOSING_RETURN */
        if (s->x > c->x_top) c->x_top = s->x, c->p_top = s->p_head; /* coasting on after the switch */
        if (s->x <= g->bottom_switch) {
            /* back later than the stroke timer wanted: the pump is at its limit */
            c->late = c->t - c->t_stroke_start > 1.0 / c->rate;
            c->phase = DOSING_WAIT;
        }
        break;
    }
    return finished;
}
