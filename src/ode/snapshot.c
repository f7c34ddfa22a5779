/*
 * snapshot.c - an integrator's run state as plain bytes (ode_carry.h): its whole block (the
 * struct, then every vector: the state, its derivative, the last step's interpolant, the stages,
 * the Jacobian and LU, the root functions' reference signs), copied as it is. What cannot be
 * bytes is taken again on restore: the vectors' addresses from the block they are restored into
 * (only which of y / ynew and f / fnew is which comes from the snapshot, acceptance swaps them),
 * the method from its number, the problem's functions and user pointer from the integrator
 * restored into.
 */
#include <stddef.h>
#include <string.h>

#include "ode/ode_carry.h"
#include "ode/ode_internal.h"

typedef struct ode_snapshot_head {
    uint64_t n;
    unsigned char y_swapped, f_swapped; /* y lies in ynew's place, f in fnew's */
} ode_snapshot_head_t;

/* The head, rounded up so that the block after it keeps a double's alignment. */
#define ODE_SNAPSHOT_HEAD_BYTES ((sizeof(ode_snapshot_head_t) + 15u) / 16u * 16u)

size_t dose_ode_snapshot_size(size_t n)
{
    size_t block = dose_ode_size(n);
    return block == 0 ? 0 : ODE_SNAPSHOT_HEAD_BYTES + block;
}

void dose_ode_snapshot_save(const dose_ode_t *ode, void *buf)
{
    ode_snapshot_head_t head;
    memset(&head, 0, sizeof head);
    head.n = ode->n;
    head.y_swapped = ode->y > ode->ynew;
    head.f_swapped = ode->f > ode->fnew;
    memset(buf, 0, ODE_SNAPSHOT_HEAD_BYTES);
    memcpy(buf, &head, sizeof head);
    char *block = (char *)buf + ODE_SNAPSHOT_HEAD_BYTES;
    memcpy(block, ode, dose_ode_size(ode->n));
    /* addresses mean nothing in a snapshot (restore takes them again): cleared, so that two
     * integrators at the same point save the same bytes */
#define ODE_SNAPSHOT_CLEAR(member) memset(block + offsetof(struct dose_ode, member), 0, sizeof ode->member)
    ODE_SNAPSHOT_CLEAR(rhs), ODE_SNAPSHOT_CLEAR(user), ODE_SNAPSHOT_CLEAR(g), ODE_SNAPSHOT_CLEAR(jac);
    ODE_SNAPSHOT_CLEAR(method), ODE_SNAPSHOT_CLEAR(owned), ODE_SNAPSHOT_CLEAR(mem_size);
    ODE_SNAPSHOT_CLEAR(y), ODE_SNAPSHOT_CLEAR(ynew), ODE_SNAPSHOT_CLEAR(f), ODE_SNAPSHOT_CLEAR(fnew);
    ODE_SNAPSHOT_CLEAR(atol), ODE_SNAPSHOT_CLEAR(yroot), ODE_SNAPSHOT_CLEAR(stage), ODE_SNAPSHOT_CLEAR(cont);
    ODE_SNAPSHOT_CLEAR(jacobian), ODE_SNAPSHOT_CLEAR(lu), ODE_SNAPSHOT_CLEAR(pivots), ODE_SNAPSHOT_CLEAR(active);
#undef ODE_SNAPSHOT_CLEAR
}

int dose_ode_snapshot_restore(dose_ode_t *ode, const void *buf)
{
    ode_snapshot_head_t head;
    int method_id;
    const char *block = (const char *)buf + ODE_SNAPSHOT_HEAD_BYTES;
    memcpy(&head, buf, sizeof head);
    memcpy(&method_id, block + offsetof(struct dose_ode, method_id), sizeof method_id);
    const ode_method_t *method = dose_ode_method_of(method_id);
    if (head.n != ode->n || method == NULL) return DOSE_EINVAL;

    const dose_rhs_fn rhs = ode->rhs;
    void *const user = ode->user;
    const dose_root_fn g = ode->g;
    const dose_jac_fn jac = ode->jac;
    const int owned = ode->owned;
    const size_t mem_size = ode->mem_size;
    memcpy(ode, block, dose_ode_size(ode->n));
    ode->method = method;
    ode->rhs = rhs, ode->user = user, ode->g = g, ode->jac = jac;
    ode->owned = owned, ode->mem_size = mem_size;
    dose_ode_place_vectors(ode);
    if (head.y_swapped) {
        double *swap = ode->y;
        ode->y = ode->ynew, ode->ynew = swap;
    }
    if (head.f_swapped) {
        double *swap = ode->f;
        ode->f = ode->fnew, ode->fnew = swap;
    }
    return DOSE_OK;
}
