/* cam_controller.h */
#include "cam_controller.h"

static double clamp(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

void cam_controller_init(cam_controller_t *c, const cam_controller_config_t *cfg, double setpoint)
{
    c->cfg = *cfg;
    c->setpoint = setpoint;
    c->t = 0.0;
    c->u = clamp(cfg->u_start, cfg->u_min, cfg->u_max);
    c->integral = c->u;
    c->x_prev = 0.0;
    c->t_mark = -1.0;
    c->x_top = c->x_bottom = 0.0;
    c->p_top = c->p_bottom = 0.0;
    c->revolutions = 0;
    c->dose = c->flow = c->period = 0.0;
}

void cam_controller_set_flow(cam_controller_t *c, double setpoint) { c->setpoint = setpoint; }

/* The PI law once per revolution. Anti-windup by clamping: the integral alone never leaves
 * the command's limits, so that it comes off a limit as soon as the error turns. */
static void update_command(cam_controller_t *c)
{
    const cam_controller_config_t *g = &c->cfg;
    double e = (c->setpoint - c->flow) / c->setpoint;
    c->integral = clamp(c->integral + g->ki * e, g->u_min, g->u_max);
    c->u = clamp(c->integral + g->kp * e, g->u_min, g->u_max);
}

int cam_controller_tick(cam_controller_t *c, const cam_sensors_t *s)
{
    const cam_controller_config_t *g = &c->cfg;
    double mid = 0.5 * g->stroke;
    int finished = 0;
    c->t += g->tick;
    if (s->x > c->x_top) c->x_top = s->x, c->p_top = s->p_head;
    if (s->x < c->x_bottom) c->x_bottom = s->x, c->p_bottom = s->p_head;
    if (c->x_prev < mid && s->x >= mid) {
        double t_cross = c->t - g->tick + g->tick * (mid - c->x_prev) / (s->x - c->x_prev);
        if (c->t_mark >= 0.0) {
            c->period = t_cross - c->t_mark;
            c->dose = g->plunger_area * (c->x_top - c->x_bottom) - g->head_compliance * (c->p_top - c->p_bottom);
            c->flow = c->dose / c->period;
            c->revolutions++;
            update_command(c);
            finished = 1;
        }
        c->t_mark = t_cross;
        c->x_top = c->x_bottom = s->x;
        c->p_top = c->p_bottom = s->p_head;
    }
    c->x_prev = s->x;
    return finished;
}
