/*
 * ode_internal.h - the integrator object and the interface every method implements.
 *
 * The split (after GSL odeiv2): advance.c is the driver (step sequence, tout, failures, roots
 * glue) and knows no tableau; a method (dopri5.c, rk4.c, later rosenbrock.c) knows how to take
 * one step, how to judge its error and choose the next size, and how to interpolate inside the
 * last accepted step; roots.c finds sign changes of g on that interpolant. Nothing here is
 * public: the layout may change freely.
 */
#ifndef DOSE_ODE_INTERNAL_H
#define DOSE_ODE_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "dose.h"

/* Internal outcomes of one callback or one step attempt. Negative values are DOSE_E* codes and
 * end the integration; these positive ones make the driver retry with a smaller step. */
enum {
    ODE_RECOVER = 1,   /* the right-hand side returned > 0: it asks for a smaller step */
    ODE_NONFINITE = 2  /* the right-hand side produced NaN or infinity */
};

/* Work vectors of length n shared by the methods (DOPRI5 uses 6, RK4 3, the Rosenbrock
 * methods 8 + 3). */
#define ODE_NSTAGE 11
/* Dense-output coefficient vectors of length n (DOPRI5 needs 5, RK4's Hermite cubic 4). */
#define ODE_NCONT 5

/* Per-method run state; a new method adds its member (reset by its reset()). */
struct ode_dopri5_state {
    double facold;  /* previous accepted error, for the PI ("Lund") controller */
    double hlamb;   /* last stiffness estimate h*|lambda| */
    int iasti;      /* stiffness test: positive results so far */
    int nonsti;     /* stiffness test: negative results in a row */
};

struct ode_rk4_state {
    double h;       /* the fixed step (magnitude), chosen on the first advance after init */
};

struct ode_rosenbrock_state {
    int jac_valid;  /* jacobian and df/dt hold those of (t, y) */
    size_t nactive; /* columns of the Jacobian not identically zero (rosenbrock.c) */
    int nsing;      /* singular iteration matrices in a row */
    uint64_t naccpt; /* accepted steps since the reset (predictive controller) */
    double hacc;    /* last accepted step (Gustafsson) */
    double erracc_root;  /* its error, at least 1e-2, to the power 1 / order */
    double erracc_floor; /* 1e-2 to that power */
};

struct dose_ode;

/*
 * One integration method. The driver guarantees on every call: ode->f holds f(t, y) at the
 * step's start (ode->t, ode->y), the step does not pass the caller's tout, and the stages and
 * dense coefficients may be overwritten.
 */
typedef struct ode_method {
    const char *name;
    /* Forget the step history (init, method switch). */
    void (*reset)(struct dose_ode *ode);
    /* Size of the first step towards tout (signed), |h| <= hmax; may evaluate f (counted). */
    int (*initial_step)(struct dose_ode *ode, double tout, double hmax, double *h);
    /* Attempt one step of size h: write ynew, fnew = f(t + h, ynew) and the error norm *err
     * (accepted when <= 1). Returns 0, ODE_RECOVER, ODE_NONFINITE or a DOSE_E* code. */
    int (*attempt)(struct dose_ode *ode, double h, double *err);
    /* The next step size (signed) after an attempt of size h with error err; updates the
     * controller's memory. The driver then applies hmax and "no growth after a rejection". */
    double (*control)(struct dose_ode *ode, double h, double err);
    /* The attempt of size h is accepted: build the dense coefficients (cont) from the stages,
     * run any per-step diagnostics. Called before ynew/fnew become y/f. */
    void (*accepted)(struct dose_ode *ode, double h);
    /* The interpolant of the last accepted step [t_old, t_old + h_done] at time t. */
    void (*dense)(const struct dose_ode *ode, double t, double *y);
    /* Coefficients, for methods that share one implementation (the Rosenbrock methods). */
    const void *tableau;
    /* What it can do (dose_ode_method_info): order, error_order, dense_order, uses_jacobian,
     * fixed_step, long_steps. */
    struct ode_method_caps {
        int order, error_order, dense_order, uses_jacobian, fixed_step, long_steps;
    } caps;
} ode_method_t;

extern const ode_method_t dose_ode_method_dopri5;
extern const ode_method_t dose_ode_method_rk4;
extern const ode_method_t dose_ode_method_rodas4;
extern const ode_method_t dose_ode_method_rodas5p;

/* A sign change of one g_i between lo and hi, in the direction the caller asked for. */
struct ode_root_candidate {
    size_t i;        /* which g */
    double lo, hi;   /* bracket: c(lo) > 0 >= c(hi), c = sg * g_i */
    double clo, chi;
    int sg;          /* +1 / -1 */
    int dir;         /* +1 rising, -1 falling: what root_info reports */
    double root;     /* located time (the side of hi: the crossing has happened) */
};

/* Root-finding state: g at the left end of the part of the current step not yet searched. */
struct ode_roots {
    int need_baseline;                       /* g at (t_user, y) not evaluated yet */
    int wake_pending;                        /* some g_i is 0 where watching (re)started: the
                                                next search takes its sign just after there */
    int any_woken;                           /* some woken[i] set */
    int dg_left_known;                       /* dg_left valid */
    double wake_t;                           /* where the woken g_i got their sign */
    double g_left[DOSE_ODE_MAX_ROOTS];
    signed char s_left[DOSE_ODE_MAX_ROOTS];  /* sign of g_i there; 0 = inactive (g_i == 0) */
    signed char dg_left[DOSE_ODE_MAX_ROOTS]; /* sign of dg_i/dt (integration direction) there */
    signed char woken[DOSE_ODE_MAX_ROOTS];   /* sign taken at wake_t: its left end in the piece */
    int info[DOSE_ODE_MAX_ROOTS];            /* the last DOSE_ROOT's report */
    /* scratch of one search, part of the object so that nothing is allocated */
    double g_right[DOSE_ODE_MAX_ROOTS];
    double g_window[2][DOSE_ODE_MAX_ROOTS];  /* the samples either side of a piece (roots.c) */
    double g_probe[DOSE_ODE_MAX_ROOTS];
    double g_work[DOSE_ODE_MAX_ROOTS];
    signed char dg_right[DOSE_ODE_MAX_ROOTS];
    struct ode_root_candidate cand[DOSE_ODE_MAX_ROOTS];
};

struct dose_ode {
    /* the problem */
    size_t n;
    dose_rhs_fn rhs;
    void *user;
    dose_root_fn g;
    size_t ng;
    int rootdir[DOSE_ODE_MAX_ROOTS];
    dose_jac_fn jac;            /* stored for the stiff method */
    int autonomous;             /* f does not depend on t: the stiff methods skip df/dt */

    /* options (dose.h documents the defaults) */
    const ode_method_t *method;
    int method_id;
    double rtol;
    double hmax;
    double h0;
    uint64_t max_steps;
    unsigned root_samples;
    int pass_tout;              /* steps may pass tout, which is answered from the interpolant
                                   (dose_ode_set_pass_tout) */
    uint64_t stiff_interval;    /* DOPRI5's stiffness test every this many accepted steps
                                   (Hairer's NSTIFF, 1000; no public setter yet) */

    /* where the object lives */
    int owned;                  /* allocated by dose_ode_new: dose_ode_free releases it */
    size_t mem_size;

    /* run state */
    int initialized;            /* dose_ode_init has been called */
    int dir;                    /* +1 / -1, 0 until the first advance after init */
    /* Time: the fields below hold internal times, the caller's time minus epoch (t0 of
     * dose_ode_init), so that step control never sees a large |t|; the caller and the
     * callbacks see epoch + the internal time (ode.c, dose_ode_public_time). */
    double epoch;
    double tout_public;         /* the caller's last tout, reported exactly when reached */
    double tout_internal;       /* its internal time */
    double t;                   /* end of the last accepted step: the integrator's point */
    double t_user;              /* the caller's point: t, or inside the last step after a root */
    double t_old;               /* start of the last accepted step */
    double h_done;              /* size of the last accepted step (signed) */
    int have_step;              /* [t_old, t] holds a valid interpolant */
    int have_f;                 /* f holds f(t, y) */
    double h;                   /* next step size (signed); 0: not chosen yet */
    int rejected;               /* the last attempt failed: the next accepted step may not grow */
    unsigned nonfinite_run;     /* attempts in a row that produced NaN/inf */
    int last_fail_nonfinite;    /* the most recent failed attempt was a NaN/inf one */

    /* vectors of length n, all inside this object's memory block */
    double *y, *ynew;           /* state at t, candidate state at t + h */
    double *f, *fnew;           /* their derivatives (swapped with y/ynew on acceptance) */
    double *atol;               /* per-component absolute tolerance */
    double *yroot;              /* interpolated state for root functions */
    double *stage[ODE_NSTAGE];
    double *cont[ODE_NCONT];
    double *jacobian;           /* n x n, reserved for the stiff method */
    double *lu;                 /* n x n, reserved for the stiff method */
    int *pivots;                /* n, reserved for the stiff method */
    int *active;                /* n: the states f depends on, then the others (stiff method) */

    struct ode_roots roots;
    dose_ode_stats_t stats;
    uint64_t nfail;             /* attempts retried after f failed (> 0) or gave NaN/inf; the
                                   public stats show them as nsteps - naccept - nreject */
    union {
        struct ode_dopri5_state dopri5;
        struct ode_rk4_state rk4;
        struct ode_rosenbrock_state rosenbrock;
    } method_state;
};

/* Unit roundoff of the step-underflow test (Hairer's UROUND). */
#define ODE_UROUND 2.3e-16

/* x^2, for the error norms. */
static inline double dose_ode_square(double x) { return x * x; }

/* hinit.c: Hairer's first step size for a method of the given order */
int dose_ode_initial_step(struct dose_ode *ode, double tout, double hmax, double order, double *hout);

/* callbacks.c: the callback contract in one place */
int dose_ode_call_rhs(struct dose_ode *ode, double t, const double *y, double *dydt);
int dose_ode_call_roots(struct dose_ode *ode, double t, const double *y, double *g);

/* roots.c */
/* Evaluate g at the caller's point (t_user): the reference signs; exact zeros are inactive. */
int dose_ode_roots_baseline(struct dose_ode *ode);
/* Search [ta, tb] (ta == t_user, inside the last accepted step) for the earliest root.
 * 0: none, the baseline moved to tb; DOSE_ROOT: *troot set, root info filled, baseline moved
 * there; < 0: a root-function failure. */
int dose_ode_roots_search(struct dose_ode *ode, double ta, double tb, double *troot);

/* advance.c: dose_ode_advance (one_step = 0) and dose_ode_step (one_step = 1) */
int dose_ode_integrate(struct dose_ode *ode, double tout, int one_step, double *t, double *y);

/* ode.c */
/* The state at time t inside the last accepted step (exactly y at its end). */
void dose_ode_state_at(const struct dose_ode *ode, double t, double *y);
/* The caller's time of an internal time: epoch + t, rounded once, as exact as a double allows;
 * the caller's tout itself when t is its internal time, so that *t == tout on arrival whatever
 * the rounding. (Inline: every callback goes through it.) */
static inline double dose_ode_public_time(const struct dose_ode *ode, double t)
{
    return t == ode->tout_internal ? ode->tout_public : ode->epoch + t;
}
/* And back (a time the caller was given maps back to the internal time it came from). */
double dose_ode_internal_time(const struct dose_ode *ode, double t);
/* Point the vectors into the object's block, in their order from its start (y first, ynew
 * second, f third, fnew fourth: acceptance swaps them, a restored snapshot puts them back). */
void dose_ode_place_vectors(struct dose_ode *ode);
/* The method of a DOSE_METHOD_* number, or NULL. */
const ode_method_t *dose_ode_method_of(int method);

#endif /* DOSE_ODE_INTERNAL_H */
