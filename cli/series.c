/* Growth doubles the capacity, so appending stays amortized O(1) for long runs; the size
 * computation is checked, so an absurd run fails with a clear message instead of wrapping. */
#include "series.h"

#include <stdint.h>
#include <stdlib.h>

void series_point_from_sample(const dose_sample_t *s, series_point_t *p)
{
    p->t = s->t, p->phi = s->phi, p->omega = s->omega, p->x = s->x, p->v = s->v;
    p->p_pow = s->p_pow, p->p_disp = s->p_disp;
    p->q_delivery = s->q_delivery, p->q_supply = s->q_supply;
    p->drive_torque = s->drive_torque, p->motor_torque = s->motor_torque;
    p->u = s->u;
    p->mode = s->mode;
    p->load_torque = s->load_torque, p->pressure_angle = s->pressure_angle;
}

int series_append(series_t *s, const series_point_t *p)
{
    if (s->count == s->capacity) {
        size_t capacity = s->capacity ? 2 * s->capacity : 4096;
        if (capacity < s->capacity || capacity > SIZE_MAX / sizeof *s->points) return -1;
        series_point_t *points = realloc(s->points, capacity * sizeof *points);
        if (points == NULL) return -1;
        s->points = points, s->capacity = capacity;
    }
    s->points[s->count++] = *p;
    return 0;
}

void series_free(series_t *s)
{
    free(s->points);
    s->points = NULL;
    s->count = s->capacity = 0;
}

size_t series_point_size(void) { return sizeof(series_point_t); }
