/*
 * recorder.c - dose_set_recorder: the run loop's samples (run.c, the very ones an observer with
 * the same interval is given) copied into the caller's arrays, each with the envelope of the
 * points the integrator gave since the sample before it, and the run a full recorder suspends.
 *
 * The envelope makes a thinned record honest: a grid of samples shows the solution only at its
 * points, and a pulse that rises and falls between two of them would vanish from a figure drawn
 * through them, or alias into a trend over identical cycles. The extremes over every accepted
 * step's end, event and sample lie between the samples as the integrator saw them, so a figure
 * that draws the envelope keeps every peak a record of every step (interval 0) shows, and shows
 * none that is not there.
 */
#include <string.h>

#include "model/recorder.h"

/* The members of dose_sample_t whose extremes the envelope keeps: all but size. */
#define SAMPLE_REALS(X)                                                                                          \
    X(t)                                                                                                         \
    X(phi)                                                                                                       \
    X(omega) X(x) X(v) X(p_pow) X(p_disp) X(p7) X(p8) X(v_out) X(v_in) X(e_motor) X(u) X(q_delivery) X(q_supply) \
        X(q_unload) X(motor_torque) X(drive_torque) X(load_torque) X(pressure_angle) X(q_relief)

/* Comparisons rather than fmin/fmax: a NaN leaves the extremes as they were (as tracker.c). */
static void envelope_add(dose_model_t *m, const dose_sample_t *s)
{
    dose_sample_t *lo = &m->recorder_lo, *hi = &m->recorder_hi;
    if (!m->recorder_seen) {
        *lo = *s, *hi = *s;
        m->recorder_seen = 1;
        return;
    }
    if (s->mode < lo->mode) lo->mode = s->mode;
    if (s->mode > hi->mode) hi->mode = s->mode;
#define ENVELOPE_FIELD_(f)          \
    if (s->f < lo->f) lo->f = s->f; \
    if (s->f > hi->f) hi->f = s->f;
    SAMPLE_REALS(ENVELOPE_FIELD_)
#undef ENVELOPE_FIELD_
}

size_t dose_recorder_room(const dose_model_t *m)
{
    const dose_recorder_t *r = m->recorder;
    return r == NULL || r->count >= r->capacity ? 0 : r->capacity - r->count;
}

int dose_recorder_wants_points(const dose_model_t *m) { return m->recorder != NULL && m->recorder->lo != NULL; }

/* The caller's copy of sample k of an array of stride sample_size (its first sample_size bytes,
 * size set to them: the protocol of every size-versioned struct, struct_copy.c). */
static void copy_to(const dose_recorder_t *r, dose_sample_t *array, size_t k, const dose_sample_t *s)
{
    char *dst = (char *)array + k * r->sample_size;
    const uint32_t size = r->sample_size < sizeof *s ? r->sample_size : (uint32_t)sizeof *s;
    memcpy(dst, s, size);
    memcpy(dst, &size, sizeof size);
}

dose_sample_t *dose_recorder_slot(const dose_model_t *m)
{
    const dose_recorder_t *r = m->recorder;
    if (r == NULL || r->count >= r->capacity || r->sample_size != sizeof(dose_sample_t)) return NULL;
    return r->samples + r->count;
}

void dose_recorder_put(dose_model_t *m, const dose_sample_t *s)
{
    dose_recorder_t *r = m->recorder;
    if (r == NULL || r->count >= r->capacity) return; /* (the run loop made room first) */
    if (s != dose_recorder_slot(m)) copy_to(r, r->samples, r->count, s);
    if (r->lo != NULL) {
        envelope_add(m, s);
        copy_to(r, r->lo, r->count, &m->recorder_lo);
        copy_to(r, r->hi, r->count, &m->recorder_hi);
        m->recorder_seen = 0;
    }
    r->count++, r->total++;
}

void dose_recorder_see(dose_model_t *m, const dose_sample_t *s)
{
    if (dose_recorder_wants_points(m)) envelope_add(m, s);
}

/* The smallest struct a caller of 1.2 passes: every member up to total. */
#define RECORDER_SIZE_1_2 (offsetof(dose_recorder_t, total) + sizeof(uint64_t))
#define SAMPLE_SIZE_MIN (offsetof(dose_sample_t, q_relief))

static int recorder_refused(dose_model_t *m, const dose_recorder_t *r)
{
    if (r->size < RECORDER_SIZE_1_2)
        return dose_model_fail(m, DOSE_EINVAL, "recorder: size = %u: set it to sizeof(dose_recorder_t) = %u",
                               (unsigned)r->size, (unsigned)sizeof(dose_recorder_t));
    if (r->sample_size < SAMPLE_SIZE_MIN || r->sample_size % sizeof(double) != 0)
        return dose_model_fail(m, DOSE_EINVAL, "recorder: sample_size = %u: set it to sizeof(dose_sample_t) = %u",
                               (unsigned)r->sample_size, (unsigned)sizeof(dose_sample_t));
    if (!(r->interval >= 0.0) || !(r->interval <= 1e300))
        return dose_model_fail(m, DOSE_EINVAL, "recorder: interval = %g: must be a finite number >= 0", r->interval);
    if (r->samples == NULL || (r->lo == NULL) != (r->hi == NULL))
        return dose_model_fail(m, DOSE_EINVAL, "recorder: %s",
                               r->samples == NULL ? "samples is NULL"
                                                  : "lo and hi go together: both arrays or neither");
    if (r->capacity < 2 || r->capacity > SIZE_MAX / r->sample_size)
        return dose_model_fail(m, DOSE_EINVAL,
                               "recorder: capacity = %zu: must be at least 2 samples (an event "
                               "writes two at once)",
                               r->capacity);
    if (r->count > r->capacity)
        return dose_model_fail(m, DOSE_EINVAL, "recorder: count = %zu is more than capacity = %zu", r->count,
                               r->capacity);
    return DOSE_OK;
}

int dose_recorder_check(dose_model_t *m) { return m->recorder == NULL ? DOSE_OK : recorder_refused(m, m->recorder); }

int dose_set_recorder(dose_model_t *m, dose_recorder_t *rec)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (rec != NULL && recorder_refused(m, rec) != DOSE_OK) return m->error->code;
    if (rec != NULL) rec->total = 0;
    m->recorder = rec;
    m->recorder_seen = 0;
    memset(m->suspended, 0, sizeof m->suspended); /* a suspended run goes on only into its recorder */
    return DOSE_OK;
}

/* ---- the suspended run ------------------------------------------------------------------------ */

static run_suspension_t *suspension(dose_model_t *m) { return (run_suspension_t *)(void *)m->suspended; }

/* FNV-1a over the bytes of an object, going on from h. */
static uint64_t hash_bytes(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 1099511628211u;
    return h;
}

#define HASH_OF(h, member) hash_bytes((h), &(member), sizeof(member))

/* A hash of what a suspended run needs unchanged: the state, the clock, the parameters, the
 * drive's data and the run's, the hooks and the recorder (a change to any of them, whatever
 * call made it, abandons the run; 2^-64 is the chance that one goes unseen). */
static uint64_t fingerprint(const dose_model_t *m)
{
    uint64_t h = 14695981039346656037u;
    h = HASH_OF(h, m->t), h = HASH_OF(h, m->u), h = HASH_OF(h, m->clock_hi), h = HASH_OF(h, m->clock_lo);
    h = HASH_OF(h, m->mode), h = HASH_OF(h, m->follows_defaults);
    h = HASH_OF(h, m->plant), h = HASH_OF(h, m->origin), h = HASH_OF(h, m->params);
    h = HASH_OF(h, m->drive_params), h = HASH_OF(h, m->drive_data), h = HASH_OF(h, m->run);
    h = HASH_OF(h, m->quiet_sign), h = HASH_OF(h, m->motor_hook), h = HASH_OF(h, m->cam_hook);
    h = HASH_OF(h, m->motor_user), h = HASH_OF(h, m->cam_user), h = HASH_OF(h, m->recorder);
    return h;
}

void dose_suspend_run(dose_model_t *m, suspended_kind_t kind, double dt, double u, const run_loop_t *loop,
                      const cycle_tracker_t *tracker)
{
    run_suspension_t *s = suspension(m);
    s->kind = kind, s->dt = dt, s->u = u;
    s->loop = *loop;
    s->tracker = *tracker;
    s->fingerprint = fingerprint(m);
}

suspended_kind_t dose_suspended_kind(const dose_model_t *m)
{
    return ((const run_suspension_t *)(const void *)m->suspended)->kind;
}

int dose_resume_run(dose_model_t *m, suspended_kind_t kind, double dt, double u, run_loop_t *loop,
                    cycle_tracker_t *tracker)
{
    run_suspension_t *s = suspension(m);
    if (s->kind == SUSPENDED_NONE) return 0;
    const int same =
        s->kind == kind && (kind != SUSPENDED_STEP || (s->dt == dt && s->u == u)) && fingerprint(m) == s->fingerprint;
    if (same) *loop = s->loop, *tracker = s->tracker;
    s->kind = SUSPENDED_NONE;
    return same;
}
