/* A metering-pump flow controller as firmware would have it (examples/sil, docs/firmware.md):
 * tick-driven, no allocation, no library calls, plain C99. It holds the delivered flow
 * (strokes per minute x dose per stroke) at a set point on a hydraulic-drive dosing pump by
 * the stroke rate, and does the limit-switch logic itself: motor on (u = 1) from the start of
 * a stroke until the plunger reaches the top switch, off (u = 0) until it is back on the bottom
 * switch, then waiting there until the stroke timer starts the next stroke.
 *
 * It sees the pump only through two sensors sampled every tick: the plunger position (a stroke
 * sensor) and the pump-head pressure at the delivery port. The dose of each stroke is
 * estimated from them as swept volume minus what the liquid's compression takes:
 *     dose = A (x_top - x_bottom) - C (p_top - p_bottom)
 * with the plunger area A and the pump head's compliance C from the pump's data sheet. The
 * stroke rate is the feed-forward set point / (A L) times (1 + a correction), and a PI law on
 * the relative flow error of each finished stroke, against the set point that stroke was timed
 * for, sets the correction: a set-point step moves the rate at once, and the PI learns the
 * pump's deficit (compression, valve losses) without a kick. Anti-windup: the integral stops
 * while the rate is at a limit, or while the plunger was not back in time for the stroke timer
 * (the pump runs as fast as it can). */
#ifndef DOSING_CONTROLLER_H
#define DOSING_CONTROLLER_H

typedef struct dosing_controller_config {
    double tick;            /* s */
    double plunger_area;    /* A, m^2 */
    double stroke;          /* L, m: nominal stroke (the feed-forward dose is A L) */
    double head_compliance; /* C, m^3/Pa: dead volume plus swept volume over the bulk modulus */
    double top_switch;      /* m: motor off at x >= top_switch */
    double bottom_switch;   /* m: back at the bottom at x <= bottom_switch */
    double rate_min, rate_max; /* strokes/s */
    double kp, ki;          /* PI gains on the relative flow error (per stroke) */
} dosing_controller_config_t;

typedef struct dosing_sensors {
    double x;      /* plunger position, m */
    double p_head; /* pump-head pressure, Pa */
} dosing_sensors_t;

enum { DOSING_WAIT = 0, DOSING_FORWARD = 1, DOSING_RETURN = 2 };

typedef struct dosing_controller {
    dosing_controller_config_t cfg;
    double setpoint;       /* m^3/s */
    double stroke_setpoint; /* the set point the current stroke was timed for */
    double t;              /* controller time, s */
    int phase;             /* DOSING_* */
    double u;              /* motor command of the last tick */
    double rate;           /* stroke-rate command, strokes/s */
    double integral;       /* the PI's integral part of the correction */
    double t_stroke_start; /* s; < 0 before the first stroke */
    double x_bottom, p_bottom; /* the last sample on the bottom */
    double x_start, p_start, x_top, p_top; /* the current stroke's start and top */
    int late;              /* the last stroke started after its timer: the pump at its limit */
    unsigned long strokes; /* finished strokes */
    double dose;           /* estimated dose of the last finished stroke, m^3 */
    double flow;           /* estimated flow of the last finished stroke, m^3/s */
    double period;         /* its period, s */
} dosing_controller_t;

void dosing_controller_init(dosing_controller_t *c, const dosing_controller_config_t *cfg, double setpoint);
void dosing_controller_set_flow(dosing_controller_t *c, double setpoint);
/* One tick: the sensors of this tick in, the motor command u (0 or 1) for the next tick out.
 * Returns 1 in the tick that finished a stroke (c->flow, c->dose, c->period are then new). */
int dosing_controller_tick(dosing_controller_t *c, const dosing_sensors_t *s);

#endif
