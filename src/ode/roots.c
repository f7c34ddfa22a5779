/*
 * roots.c - roots of g(t, y(t)) on the interpolant of the last accepted step.
 *
 * A searched interval [ta, tb] is cut into root_samples + 1 equal pieces. On each piece, in
 * order, every active g_i is checked for
 *   - a sign change between the piece's ends, or
 *   - a dip: no sign change, but |g_i| decreasing at the left end and increasing at the right
 *     end (signs of one-sided differences), i.e. a local minimum of |g_i| inside; a minimizer
 *     (Brent's localmin) looks for a point where g_i has changed sign, which catches two
 *     crossings far closer together than the sample spacing.
 * With more than one piece, the dip test is left out for a g_i whose three samples around the
 * piece (its ends and the next sample, or the one before for the last piece) lie clear of zero:
 * bend = 2 |g_mid - (g_first + g_last) / 2| bounds how far the parabola through them leaves
 * their range (by bend / 2), and the test is skipped when the lowest |g_i| of the three exceeds
 * twice that (the interpolant of an accepted step is a low-degree polynomial, as the extremes'
 * test in src/model/tracker.c argues). In a dosing cycle no dip of such a g_i was found to cross
 * (bench/README.md), while its probes were half of the root functions' evaluations.
 * The first piece with a crossing in an allowed direction holds the earliest root: every such
 * crossing there is located (Illinois, safeguarded by bisection) to a few ulps of
 * max(|t|, |h|); the earliest wins, and all located within that tolerance of it are reported
 * together. The reported time is on the far side of every reported crossing (g_i has already
 * changed sign or is exactly 0 there), so restarting there does not find them again.
 *
 * A g_i exactly 0 where watching (re)starts (dose_ode_init, dose_ode_set_roots, or the time of
 * a root reported for other functions) takes its reference sign just after that point, as
 * CVODE does: the next search evaluates g on the interpolant at t + delta, with CVODE's
 * delta = 100 uround (|t| + |h|) after a root, ten times farther while g_i is still exactly 0,
 * up to the first sample. Its first piece then starts there, so a second crossing soon after a
 * restart is found; a g_i still 0 at the first sample is inactive until a sample shows it
 * nonzero. A g_i that lands exactly on 0 during the run (at its root, or at a sample in an
 * unwatched direction) counts as crossed: its reference sign becomes the one it was heading for.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "minmax.h"
#include "ode/ode_internal.h"

#define PROBE_FRACTION 1e-8     /* one-sided difference step, relative to the sample spacing */
#define LOCATE_MAX_ITER 300
#define LOCALMIN_MAX_ITER 100
#define WAKE_DELTA (100.0 * DBL_EPSILON) /* CVODE's ttol / (|t| + |h|) (cvRcheck2) */

static int sgn(double x) { return (x > 0.0) - (x < 0.0); }

static int allowed(const struct dose_ode *ode, size_t i, int dir)
{
    return ode->rootdir[i] == 0 || ode->rootdir[i] == dir;
}

/* The location tolerance: a few ulps of max(|t|, |h|). */
static double time_tol(const struct dose_ode *ode, double t)
{
    return 4.0 * DBL_EPSILON * dose_larger(fabs(t), fabs(ode->h_done));
}

static int eval_g(struct dose_ode *ode, double t, double *g)
{
    dose_ode_state_at(ode, t, ode->yroot);
    return dose_ode_call_roots(ode, t, ode->yroot, g);
}

static void forget_woken(struct ode_roots *r)
{
    if (r->any_woken)
        memset(r->woken, 0, sizeof r->woken);
    r->any_woken = 0;
}

int dose_ode_roots_baseline(struct dose_ode *ode)
{
    struct ode_roots *r = &ode->roots;
    size_t i;
    int rc = eval_g(ode, ode->t_user, r->g_left);
    if (rc != 0)
        return rc;
    r->wake_pending = 0;
    for (i = 0; i < ode->ng; i++) {
        r->s_left[i] = (signed char)sgn(r->g_left[i]);
        r->wake_pending |= r->s_left[i] == 0;
    }
    forget_woken(r);
    r->dg_left_known = 0;
    r->need_baseline = 0;
    return 0;
}

/* The g_i exactly 0 at ta take the sign they have just after it, at ta + delta on the interpolant,
 * delta growing tenfold while some are still 0 and short of the first sample b. */
static int wake_zeros(struct dose_ode *ode, double ta, double b)
{
    struct ode_roots *r = &ode->roots;
    double delta = WAKE_DELTA * (fabs(ta) + fabs(ode->h_done));
    size_t i;
    int rc, pending = 1;

    r->wake_pending = 0;
    if (b < ta)
        delta = -delta;
    for (; pending && fabs(delta) < fabs(b - ta); delta *= 10.0) {
        const double tw = ta + delta;
        if ((rc = eval_g(ode, tw, r->g_probe)) != 0)
            return rc;
        pending = 0;
        for (i = 0; i < ode->ng; i++) {
            if (r->s_left[i] != 0 || r->woken[i])
                continue;
            if (r->g_probe[i] == 0.0) {
                pending = 1;
                continue;
            }
            r->s_left[i] = (signed char)sgn(r->g_probe[i]);
            r->g_left[i] = r->g_probe[i];
            r->woken[i] = 1;
            r->any_woken = 1;
            r->wake_t = tw; /* the latest: a piece starting there holds every woken crossing */
        }
    }
    return 0;
}

/* Signs of dg_i/dt (in the integration direction) at t, where g(t) = g_t, by a difference over
 * a step delta (signed: the integration direction) forward, or backward when backward != 0. */
static int probe(struct dose_ode *ode, double t, double delta, int backward, const double *g_t,
                 signed char *dg)
{
    struct ode_roots *r = &ode->roots;
    const double tp = backward ? t - delta : t + delta;
    size_t i;
    int rc;
    if (tp == t) { /* the piece is too short to tell: assume no dip */
        for (i = 0; i < ode->ng; i++)
            dg[i] = 0;
        return 0;
    }
    if ((rc = eval_g(ode, tp, r->g_probe)) != 0)
        return rc;
    for (i = 0; i < ode->ng; i++)
        dg[i] = (signed char)sgn(backward ? g_t[i] - r->g_probe[i] : r->g_probe[i] - g_t[i]);
    return 0;
}

/* The parabola through (0, f0), (x, fx), (1, f1), all > 0: is its minimum over [0, 1] above
 * half the smallest of the three? */
static int shallow_dip(double f0, double x, double fx, double f1)
{
    /* p(u) = f0 + b u + c u^2 through the three points */
    const double c = ((f1 - f0) * x - (fx - f0)) / (x * (1.0 - x));
    const double b = f1 - f0 - c;
    double low = dose_smaller(dose_smaller(f0, f1), fx), bottom = low;
    if (!(f0 > 0.0 && f1 > 0.0 && fx > 0.0))
        return 0;
    if (c > 0.0) {
        const double u = -b / (2.0 * c);
        if (u > 0.0 && u < 1.0)
            bottom = f0 + u * (b + c * u);
    }
    return bottom > 0.5 * low;
}

/*
 * Brent's localmin (Algorithms for Minimization without Derivatives, 1973) for
 * phi(u) = sg * g_i(ta + u (tb - ta)) on u in (0, 1), stopped as soon as phi <= 0 (phi < 0 when
 * strict). *found = 1 and *tneg, *gneg (g_i there) when such a point exists.
 *
 * ends, when given, holds phi(0) and phi(1) (> 0): after the first point the parabola through
 * the three values predicts the dip's bottom, and a bottom above half the lowest of them ends
 * the search (no crossing). Most dips are of that kind - a pressure's trough megapascals away
 * from the valve's threshold - and would otherwise cost a minimization to full precision; a
 * crossing pair, however close, has a predicted bottom near or below 0.
 */
static int seek_sign(struct dose_ode *ode, size_t i, int sg, double ta, double tb, int strict,
                     const double *ends, int *found, double *tneg, double *gneg)
{
    double *g = ode->roots.g_work;
    const double c = 0.5 * (3.0 - sqrt(5.0));
    const double eps = sqrt(DBL_EPSILON), tabs = 4.0 * DBL_EPSILON;
    double a = 0.0, b = 1.0, d = 0.0, e = 0.0;
    double x, w, v, fx, fw, fv, u, fu, tt;
    int iter, rc;

    *found = 0;
    x = w = v = c;
    tt = ta + x * (tb - ta);
    if ((rc = eval_g(ode, tt, g)) != 0)
        return rc;
    fx = fw = fv = sg * g[i];
    if (fx < 0.0 || (fx == 0.0 && !strict)) {
        *found = 1, *tneg = tt, *gneg = g[i];
        return 0;
    }
    if (ends != NULL && shallow_dip(ends[0], x, fx, ends[1]))
        return 0;
    for (iter = 0; iter < LOCALMIN_MAX_ITER; iter++) {
        const double m = 0.5 * (a + b), tol = eps * fabs(x) + tabs, t2 = 2.0 * tol;
        double p = 0.0, q = 0.0, rr = 0.0;
        if (fabs(x - m) <= t2 - 0.5 * (b - a))
            break;
        if (fabs(e) > tol) { /* try a parabola through x, w, v */
            rr = (x - w) * (fx - fv);
            q = (x - v) * (fx - fw);
            p = (x - v) * q - (x - w) * rr;
            q = 2.0 * (q - rr);
            if (q > 0.0)
                p = -p;
            else
                q = -q;
            rr = e;
            e = d;
        }
        if (fabs(p) < fabs(0.5 * q * rr) && p > q * (a - x) && p < q * (b - x)) {
            d = p / q;
            u = x + d;
            if (u - a < t2 || b - u < t2)
                d = x < m ? tol : -tol;
        } else { /* golden section */
            e = x < m ? b - x : a - x;
            d = c * e;
        }
        u = x + (fabs(d) >= tol ? d : (d > 0.0 ? tol : -tol));
        tt = ta + u * (tb - ta);
        if ((rc = eval_g(ode, tt, g)) != 0)
            return rc;
        fu = sg * g[i];
        if (fu < 0.0 || (fu == 0.0 && !strict)) {
            *found = 1, *tneg = tt, *gneg = g[i];
            return 0;
        }
        if (fu <= fx) {
            if (u < x)
                b = x;
            else
                a = x;
            v = w, fv = fw;
            w = x, fw = fx;
            x = u, fx = fu;
        } else {
            if (u < x)
                a = u;
            else
                b = u;
            if (fu <= fw || w == x) {
                v = w, fv = fw;
                w = u, fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u, fv = fu;
            }
        }
    }
    return 0;
}

/* Illinois on c(t) = sg * g_i(t) over [lo, hi] with c(lo) > 0 >= c(hi). Each trial point keeps
 * at least tol/2 from both ends; a bisection step follows when three trials have not halved the
 * bracket. The result is the final hi: the crossing has happened there. */
static int locate(struct dose_ode *ode, struct ode_root_candidate *k)
{
    double *g = ode->roots.g_work;
    double lo = k->lo, hi = k->hi, clo = k->clo, chi = k->chi;
    const double tol = time_tol(ode, hi);
    double width_mark;
    int side = 0, bisect = 0, iter, rc;

    if (!(clo > 0.0)) {
        /* g_i sat exactly on 0 at lo (it landed there at its last root): the way back starts
         * where it is strictly on the sign c > 0; if it never got there it only touched 0 */
        int found;
        double tpos, gpos;
        if ((rc = seek_sign(ode, k->i, -k->sg, lo, hi, 1, NULL, &found, &tpos, &gpos)) != 0)
            return rc;
        if (!found) { /* just past lo, never past the bracket (nor the step) */
            k->root = fabs(hi - lo) > tol ? lo + (hi > lo ? tol : -tol) : hi;
            return 0;
        }
        lo = tpos;
        clo = k->sg * gpos;
    }
    width_mark = fabs(hi - lo);

    for (iter = 0; iter < LOCATE_MAX_ITER && fabs(hi - lo) > tol; iter++) {
        const double half = hi > lo ? 0.5 * tol : -0.5 * tol;
        double x, cx;
        if (bisect)
            x = lo + 0.5 * (hi - lo);
        else
            x = lo + (hi - lo) * (clo / (clo - chi));
        if ((x - (lo + half)) * half < 0.0)
            x = lo + half;
        if ((x - (hi - half)) * half > 0.0)
            x = hi - half;
        if ((rc = eval_g(ode, x, g)) != 0)
            return rc;
        cx = k->sg * g[k->i];
        if (cx <= 0.0) {
            hi = x, chi = cx;
            if (side == -1)
                clo *= 0.5; /* Illinois: the end kept twice gets half its weight */
            side = -1;
        } else {
            lo = x, clo = cx;
            if (side == 1)
                chi *= 0.5;
            side = 1;
        }
        bisect = 0;
        if (iter % 3 == 2) {
            bisect = fabs(hi - lo) > 0.5 * width_mark;
            width_mark = fabs(hi - lo);
        }
    }
    k->root = hi;
    return 0;
}

/* Do the samples g0, g1, g2 (equally spaced, the same sign s) lie so far from zero that the
 * interpolant cannot dip to it between them? */
static int clear_of_zero(int s, double g0, double g1, double g2)
{
    const double bend = 2.0 * fabs(g1 - 0.5 * (g0 + g2));
    const double low = dose_smaller(dose_smaller(s * g0, s * g2), s * g1);
    return low > bend;
}

/* Candidates of the piece [a, b]: sign changes and dips of the active g_i. window, when given,
 * holds the two samples that make three with the piece's ends, in time order with them. */
static int piece_candidates(struct dose_ode *ode, double a, double b, int b_is_end, double delta,
                            const double *const *window, size_t *ncand)
{
    struct ode_roots *r = &ode->roots;
    int dg_right_known = 0, rc;
    size_t i;

    *ncand = 0;
    for (i = 0; i < ode->ng; i++) {
        const int s = r->s_left[i];
        const double gb = r->g_right[i];
        struct ode_root_candidate *k = &r->cand[*ncand];
        int found;
        double tneg, gneg;

        if (s == 0)
            continue; /* inactive: wakes up at the first nonzero sample */
        if (s * gb <= 0.0) { /* crossed (or landed on 0) */
            if (gb == 0.0 && r->g_left[i] == 0.0)
                continue; /* still exactly on the 0 it landed on at its root: no new crossing */
            if (allowed(ode, i, -s)) {
                k->i = i, k->lo = r->woken[i] ? r->wake_t : a, k->hi = b, k->clo = s * r->g_left[i];
                k->chi = s * gb, k->sg = s, k->dir = -s;
                ++*ncand;
            }
            continue;
        }
        /* the same sign at both ends, the common case first: samples clear of zero */
        if (window != NULL && clear_of_zero(s, window[0][i], window[1][i], window[2][i]))
            continue;
        if (r->woken[i])
            continue; /* a dip right after its zero at the start is not told from that zero */
        if (!allowed(ode, i, -s) && !allowed(ode, i, s))
            continue;
        /* a dip between them? */
        if (!r->dg_left_known) {
            if ((rc = probe(ode, a, delta, 0, r->g_left, r->dg_left)) != 0)
                return rc;
            r->dg_left_known = 1;
        }
        if (s * r->dg_left[i] >= 0)
            continue;
        if (!dg_right_known) {
            if ((rc = probe(ode, b, delta, b_is_end, r->g_right, r->dg_right)) != 0)
                return rc;
            dg_right_known = 1;
        }
        if (s * r->dg_right[i] <= 0)
            continue;
        {
            const double ends[2] = {s * r->g_left[i], s * gb};
            if ((rc = seek_sign(ode, i, s, a, b, 0, ends, &found, &tneg, &gneg)) != 0)
                return rc;
        }
        if (!found)
            continue;
        if (allowed(ode, i, -s)) { /* the first crossing, away from the sign s */
            k->i = i, k->lo = a, k->hi = tneg, k->clo = s * r->g_left[i], k->chi = s * gneg;
            k->sg = s, k->dir = -s;
            ++*ncand;
        } else if (gneg != 0.0) { /* only the way back is wanted */
            k->i = i, k->lo = tneg, k->hi = b, k->clo = -s * gneg, k->chi = -s * gb;
            k->sg = -s, k->dir = s;
            ++*ncand;
        }
    }
    /* the right end's derivative signs serve as the next piece's left ones */
    if (dg_right_known) {
        for (i = 0; i < ode->ng; i++)
            r->dg_left[i] = r->dg_right[i];
    }
    r->dg_left_known = dg_right_known;
    return 0;
}

/* Locate every candidate, report the earliest root and those at the same time. */
static int report(struct dose_ode *ode, size_t ncand, double *troot)
{
    struct ode_roots *r = &ode->roots;
    const double dir = ode->dir;
    double first, last, tol;
    size_t j, i;
    int rc;

    for (j = 0; j < ncand; j++)
        if ((rc = locate(ode, &r->cand[j])) != 0)
            return rc;
    first = r->cand[0].root;
    for (j = 1; j < ncand; j++)
        if ((r->cand[j].root - first) * dir < 0.0)
            first = r->cand[j].root;
    tol = time_tol(ode, first);
    last = first;
    for (j = 0; j < ncand; j++)
        if ((r->cand[j].root - first) * dir <= tol && (r->cand[j].root - last) * dir > 0.0)
            last = r->cand[j].root;

    /* the new reference signs: g at the reported time */
    if ((rc = eval_g(ode, last, r->g_left)) != 0)
        return rc;
    for (i = 0; i < ode->ng; i++) {
        r->info[i] = 0;
        r->s_left[i] = (signed char)sgn(r->g_left[i]);
    }
    forget_woken(r);
    for (j = 0; j < ncand; j++)
        if ((r->cand[j].root - first) * dir <= tol) {
            r->info[r->cand[j].i] = r->cand[j].dir;
            /* exactly 0 at its root: it is on its way to the sign it crossed to */
            r->s_left[r->cand[j].i] = (signed char)r->cand[j].dir;
        }
    /* others exactly 0 at the reported time take their sign just after it */
    r->wake_pending = 0;
    for (i = 0; i < ode->ng; i++)
        r->wake_pending |= r->s_left[i] == 0;
    r->dg_left_known = 0;
    *troot = last;
    return DOSE_ROOT;
}

static double sample_time(double ta, double tb, unsigned j, unsigned pieces)
{
    return j == pieces ? tb : ta + (tb - ta) * ((double)j / (double)pieces);
}

int dose_ode_roots_search(struct dose_ode *ode, double ta, double tb, double *troot)
{
    struct ode_roots *r = &ode->roots;
    const unsigned pieces = ode->root_samples + 1u;
    const double delta = PROBE_FRACTION * (tb - ta) / pieces;
    double a = ta, *g_before = r->g_window[0], *g_next = r->g_window[1];
    int have_next = 0;
    unsigned j;
    size_t i, ncand;
    int rc;

    if (ta == tb)
        return 0;
    for (j = 1; j <= pieces; j++) {
        const double b = sample_time(ta, tb, j, pieces);
        const double *window[3] = {NULL, NULL, NULL};
        if (j == 1 && r->wake_pending && (rc = wake_zeros(ode, ta, b)) != 0)
            return rc;
        if (have_next)
            memcpy(r->g_right, g_next, ode->ng * sizeof *g_next);
        else if ((rc = eval_g(ode, b, r->g_right)) != 0)
            return rc;
        have_next = 0;
        if (j < pieces) {
            /* the next sample already: three samples around the piece (should it fail, it is
             * evaluated again as the next piece's end and fails there) */
            have_next = eval_g(ode, sample_time(ta, tb, j + 1, pieces), g_next) == 0;
            if (have_next)
                window[0] = r->g_left, window[1] = r->g_right, window[2] = g_next;
        } else if (pieces > 1) {
            window[0] = g_before, window[1] = r->g_left, window[2] = r->g_right;
        }
        if ((rc = piece_candidates(ode, a, b, j == pieces, delta, window[0] != NULL ? window : NULL,
                                   &ncand)) != 0)
            return rc;
        if (ncand > 0)
            return report(ode, ncand, troot);
        memcpy(g_before, r->g_left, ode->ng * sizeof *g_before);
        /* no root here: b becomes the left end; new signs (crossings not asked for, zeros,
         * functions waking up) are taken as they are */
        forget_woken(r);
        for (i = 0; i < ode->ng; i++) {
            r->g_left[i] = r->g_right[i];
            if (r->g_right[i] != 0.0)
                r->s_left[i] = (signed char)sgn(r->g_right[i]);
            else if (r->s_left[i] != 0) /* landed on 0 going the unwatched way: crossed */
                r->s_left[i] = (signed char)-r->s_left[i];
        }
        a = b;
    }
    return 0;
}
