/*
 * snapshot.c - dose_snapshot_save / dose_snapshot_restore: the model's whole state as bytes.
 *
 * A dose_step that carries on goes on from the integrator's own step (run.c), so the state a
 * run goes on from is more than dose_get_state's: the integrator's point, its step past the
 * last tick's end and that step's interpolant, its controller's memory, the root functions'
 * reference signs, the segment the drive froze. A snapshot is the model's struct and the
 * integrator's block as they are (ode/snapshot.c), so that nothing is forgotten; what cannot be
 * bytes (pointers: the drive's table, the integrator's place, the caller's hooks, recorder and
 * law tables) is the
 * restored model's own, and the busy guard, the interrupt request and the last error belong to
 * the model restored into, not to the snapshot.
 */
#include <stddef.h>
#include <string.h>

#include "model/model_internal.h"
#include "ode/ode_carry.h"

#define SNAPSHOT_MAGIC "DOSESNAP"
#define SNAPSHOT_VERSION 1u
#define SNAPSHOT_ALIGN(n) (((n) + 15u) & ~(size_t)15u)

typedef struct snapshot_head {
    char magic[8];
    uint32_t version;
    int32_t drive;
    uint64_t size;        /* dose_snapshot_size() of the build that saved it */
    uint64_t model_bytes; /* sizeof(dose_model_t) there */
} snapshot_head_t;

#define SNAPSHOT_MODEL_AT SNAPSHOT_ALIGN(sizeof(snapshot_head_t))
#define SNAPSHOT_ODE_AT (SNAPSHOT_MODEL_AT + SNAPSHOT_ALIGN(sizeof(dose_model_t)))

size_t dose_snapshot_size(void) { return SNAPSHOT_ODE_AT + dose_ode_snapshot_size(DOSE_MODEL_MAX_STATES); }

/* From the recorder on, the model's members are all the caller's (its recorder, the recorder's
 * grid, envelope and suspended run, the law tables): left out of a snapshot and kept by a
 * restore without a copy on the stack (a firmware's). The checks say they are the last. */
#define OWN_FROM offsetof(dose_model_t, recorder)
#define SNAPSHOT_OWN(member) typedef char snapshot_own_##member[offsetof(dose_model_t, member) >= OWN_FROM ? 1 : -1]
SNAPSHOT_OWN(recorder_next_grid);
SNAPSHOT_OWN(recorder_seen);
SNAPSHOT_OWN(recorder_lo);
SNAPSHOT_OWN(recorder_hi);
SNAPSHOT_OWN(suspended);
SNAPSHOT_OWN(motor_table);
SNAPSHOT_OWN(cam_table);
#define CAM_TABLE_END (offsetof(dose_model_t, cam_table) + sizeof(dose_cam_table_t))
typedef char snapshot_cam_table_last[CAM_TABLE_END == sizeof(dose_model_t) ? 1 : -1];

/* The members that are addresses or the caller's, cleared in a snapshot so that two snapshots of
 * the same state are the same bytes. */
static void snapshot_clear_member(char *model, size_t offset, size_t size) { memset(model + offset, 0, size); }
#define SNAPSHOT_CLEAR(model, member) \
    snapshot_clear_member(model, offsetof(dose_model_t, member), sizeof(((dose_model_t *)0)->member))

int dose_snapshot_save(const dose_model_t *m, void *buf, size_t size)
{
    if (m == NULL) return DOSE_EINVAL;
    /* inside a hook or observer the run is mid-way (the model at a sample, the integrator at its
     * step's end): no point to go on from */
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (buf == NULL || size < dose_snapshot_size())
        return dose_model_fail(m, DOSE_EINVAL,
                               "dose_snapshot_save: the buffer must hold %zu bytes (dose_snapshot_size()), "
                               "not %zu%s",
                               dose_snapshot_size(), size, buf == NULL ? " at NULL" : "");
    char *out = buf;
    snapshot_head_t head;
    memset(&head, 0, sizeof head);
    memcpy(head.magic, SNAPSHOT_MAGIC, sizeof head.magic);
    head.version = SNAPSHOT_VERSION;
    head.drive = m->drive;
    head.size = dose_snapshot_size();
    head.model_bytes = sizeof(dose_model_t);
    memset(out, 0, dose_snapshot_size());
    memcpy(out, &head, sizeof head);

    char *model = out + SNAPSHOT_MODEL_AT;
    memcpy(model, m, sizeof *m);
    SNAPSHOT_CLEAR(model, ops), SNAPSHOT_CLEAR(model, owns_memory), SNAPSHOT_CLEAR(model, error),
        SNAPSHOT_CLEAR(model, error_storage);
    SNAPSHOT_CLEAR(model, ode), SNAPSHOT_CLEAR(model, guard), SNAPSHOT_CLEAR(model, guard_storage),
        SNAPSHOT_CLEAR(model, interrupt);
    SNAPSHOT_CLEAR(model, motor_hook), SNAPSHOT_CLEAR(model, motor_user), SNAPSHOT_CLEAR(model, cam_hook),
        SNAPSHOT_CLEAR(model, cam_user);
    SNAPSHOT_CLEAR(model, observer), SNAPSHOT_CLEAR(model, observer_user), SNAPSHOT_CLEAR(model, observer_interval);
    SNAPSHOT_CLEAR(model, progress), SNAPSHOT_CLEAR(model, progress_user), SNAPSHOT_CLEAR(model, progress_every);
    /* the caller's recorder with its grid, envelope and a run it suspended, and the caller's
     * tables: the restored model's own, as its hooks are (the model's last members, OWN_FROM) */
    memset(model + OWN_FROM, 0, sizeof(dose_model_t) - OWN_FROM);
    dose_ode_snapshot_save(m->ode, out + SNAPSHOT_ODE_AT);
    return DOSE_OK;
}

/* A snapshot this model can take: refused with the reason, or DOSE_OK. */
static int snapshot_check_head(dose_model_t *m, const void *buf, size_t size)
{
    snapshot_head_t head;
    if (buf == NULL || size != dose_snapshot_size())
        return dose_model_fail(m, DOSE_EINVAL,
                               "dose_snapshot_restore: %zu bytes%s: a snapshot of this build is %zu bytes", size,
                               buf == NULL ? " at NULL" : "", dose_snapshot_size());
    memcpy(&head, buf, sizeof head);
    if (memcmp(head.magic, SNAPSHOT_MAGIC, sizeof head.magic) != 0 || head.version != SNAPSHOT_VERSION ||
        head.size != dose_snapshot_size() || head.model_bytes != sizeof(dose_model_t))
        return dose_model_fail(m, DOSE_EINVAL,
                               "dose_snapshot_restore: the bytes are not a snapshot of this build and "
                               "version of the library");
    if (head.drive != m->drive)
        return dose_model_fail(m, DOSE_EINVAL,
                               "dose_snapshot_restore: a snapshot of drive %d, but the model's drive is %d",
                               (int)head.drive, m->drive);
    return DOSE_OK;
}

int dose_snapshot_restore(dose_model_t *m, const void *buf, size_t size)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    int rc = snapshot_check_head(m, buf, size);
    if (rc != DOSE_OK) return rc;
    const char *in = buf;
    if (dose_ode_snapshot_restore(m->ode, in + SNAPSHOT_ODE_AT) != DOSE_OK)
        return dose_model_fail(m, DOSE_EINVAL, "dose_snapshot_restore: the integrator's part is damaged");

    /* what is the model's own, not the snapshot's */
    const dose_drive_t *ops = m->ops;
    const int owns_memory = m->owns_memory;
    dose_ode_t *ode = m->ode;
    const model_guard_t guard = m->guard_storage;
    const int interrupt = (int)dose_interrupt_flag_load(&m->interrupt);
    const dose_motor_fn motor_hook = m->motor_hook;
    void *motor_user = m->motor_user;
    const dose_cam_fn cam_hook = m->cam_hook;
    void *cam_user = m->cam_user;
    const dose_observer_fn observer = m->observer;
    void *observer_user = m->observer_user;
    const double observer_interval = m->observer_interval;
    const dose_progress_fn progress = m->progress;
    void *progress_user = m->progress_user;
    const uint64_t progress_every = m->progress_every;

    memcpy(m, in + SNAPSHOT_MODEL_AT, OWN_FROM); /* the members from OWN_FROM on stay the model's */
    m->ops = ops, m->owns_memory = owns_memory, m->ode = ode;
    m->error = &m->error_storage, m->guard = &m->guard_storage, m->guard_storage = guard;
    dose_interrupt_flag_store(&m->interrupt, interrupt);
    m->motor_hook = motor_hook, m->motor_user = motor_user;
    m->cam_hook = cam_hook, m->cam_user = cam_user;
    m->observer = observer, m->observer_user = observer_user, m->observer_interval = observer_interval;
    m->progress = progress, m->progress_user = progress_user, m->progress_every = progress_every;
    /* a tick carries on without validating: only where the restored model is valid with its own
     * hooks and tables (a cam.law = table without a table is not); else the next tick restarts
     * and says why */
    if (m->carry && dose_model_validate(m) != DOSE_OK) m->carry = 0;
    m->error->code = DOSE_OK;
    m->error->text[0] = '\0';

    /* the Jacobian the restored method uses: the drive's (as the run configures it) */
    dose_ode_method_info_t caps = {sizeof caps, NULL, 0, 0, 0, 0, 0, 0};
    dose_ode_method_info((int)m->params.solver_method, &caps);
    dose_ode_set_jacobian(m->ode, caps.uses_jacobian ? m->ops->jacobian : NULL);
    return DOSE_OK;
}
