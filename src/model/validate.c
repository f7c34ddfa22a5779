/* Rules that tie parameters together. They are checked when a run starts and by dose_validate,
 * not by dose_set, so that parameters can be set in any order. Every broken rule is reported,
 * naming each parameter involved. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "constants.h"
#include "model/model_internal.h"


typedef struct rule_report {
    char *buf;
    size_t size, used;
    int broken;
} rule_report_t;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void broken(rule_report_t *r, const char *fmt, ...)
{
    if (r->used + 2 < r->size) {
        if (r->broken) r->used += (size_t)snprintf(r->buf + r->used, r->size - r->used, "; ");
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(r->buf + r->used, r->size - r->used, fmt, ap);
        va_end(ap);
        if (n > 0) r->used += (size_t)n;
        if (r->used >= r->size) r->used = r->size - 1;
    }
    r->broken++;
}

static void check_cylinder(rule_report_t *r, const char *name, const cylinder_params_t *c)
{
    if (!(c->rod < c->bore))
        broken(r, "%s.rod = %g: must be smaller than %s.bore (%g)", name, c->rod, name, c->bore);
}

int dose_model_validate(dose_model_t *m)
{
    const model_params_t *p = &m->params;
    rule_report_t r = {m->error, MODEL_ERROR_SIZE, 0, 0};
    m->error[0] = '\0';

    check_cylinder(&r, "dispenser", &p->dispenser);
    if (!(m->derived.inertia > 0.0))
        broken(&r, "motor.inertia = %g, gear.ratio = %g, shaft.inertia = %g: the total inertia "
                   "motor.inertia*gear.ratio^2 + shaft.inertia must be > 0",
               p->motor_inertia, p->gear_ratio, p->shaft_inertia);
    if (m->drive == DOSE_DRIVE_HYDRAULIC) {
        check_cylinder(&r, "power", &p->power);
    } else {
        double sum = p->cam_rise + p->cam_dwell_top + p->cam_return + p->cam_dwell_bottom;
        if (fabs(sum - DOSE_TWO_PI) > 1e-9 * DOSE_TWO_PI)
            broken(&r, "cam.rise + cam.dwell_top + cam.return + cam.dwell_bottom = %.12g: must be 2*pi "
                       "(%g + %g + %g + %g)",
                   sum, p->cam_rise, p->cam_dwell_top, p->cam_return, p->cam_dwell_bottom);
        if (!(fabs(p->cam_eccentricity) < p->cam_base_radius))
            broken(&r, "cam.eccentricity = %g: its magnitude must be smaller than cam.base_radius (%g)",
                   p->cam_eccentricity, p->cam_base_radius);
        if ((int)p->cam_law == CAM_USER && m->cam_hook == NULL)
            broken(&r, "cam.law = user: needs a cam hook (dose_set_cam)");
    }
    return r.broken ? DOSE_EINCONSISTENT : DOSE_OK;
}
