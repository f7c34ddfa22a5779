/* The cycle loop on dose_run_cycle, with the library's recorder (dose_set_recorder) writing the
 * samples and their envelopes into arrays drained into series points. The library samples on its
 * grid, at every event that changes the state or mode, and at the start of each run;
 * consecutive samples that are the very same point (an event right at a cycle's end is also the
 * next cycle's start) are passed on once. The envelope of each sample (what the integrator gave
 * since the sample before) lets the figure draw every peak at any sampling interval.
 *
 * The flows' peaks of each cycle are taken from every accepted step, never from the samples:
 * the samples of a grid miss the top of a pulse that falls between two of its points. */
#include "simulate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "diag.h"
#include "evaluate.h"

typedef struct observer_context {
    const sim_hooks_t *hooks; /* NULL: only the peaks are wanted */
    int track_peaks;          /* this observer sees every accepted step: it keeps the peaks */
    cycle_peaks_t current;    /* the peaks of the cycle that runs */
    series_point_t last;
    int have_last;
    char why[sizeof ((run_result_t *)0)->reason];
} observer_context_t;

static int same_point(const series_point_t *a, const series_point_t *b)
{
    return a->t == b->t && a->mode == b->mode && a->u == b->u && a->x == b->x && a->v == b->v &&
           a->omega == b->omega && a->p_disp == b->p_disp && a->p_pow == b->p_pow;
}

static void peaks_start(cycle_peaks_t *p) { p->q_delivery_max = p->q_supply_max = -HUGE_VAL; }

static void peaks_see(cycle_peaks_t *p, const dose_sample_t *s)
{
    if (s->q_delivery > p->q_delivery_max) p->q_delivery_max = s->q_delivery;
    if (s->q_supply > p->q_supply_max) p->q_supply_max = s->q_supply;
}

/* The peaks seen, NaN where nothing was (or nothing was asked). */
static cycle_peaks_t peaks_seen(const cycle_peaks_t *p)
{
    cycle_peaks_t out = *p;
    if (!(out.q_delivery_max > -HUGE_VAL)) out.q_delivery_max = (double)NAN;
    if (!(out.q_supply_max > -HUGE_VAL)) out.q_supply_max = (double)NAN;
    return out;
}

/* The observer of every step that keeps the peaks (of the twin, or of a run without samples). */
static int observe_peaks(const dose_sample_t *sample, void *user)
{
    observer_context_t *ctx = user;
    peaks_see(&ctx->current, sample);
    return 0;
}

/* A recorded sample and its envelope (the library's recorder), as a series point to the consumer. */
static int take_recorded(observer_context_t *ctx, const dose_sample_t *s, const dose_sample_t *lo,
                         const dose_sample_t *hi)
{
    if (ctx->track_peaks) peaks_see(&ctx->current, s);
    series_point_t p;
    series_point_from_recorded(s, lo, hi, &p);
    if (ctx->have_last && same_point(&p, &ctx->last)) return 0;
    ctx->last = p;
    ctx->have_last = 1;
    return ctx->hooks->on_sample(&p, ctx->hooks->user, ctx->why, sizeof ctx->why);
}

/* The samples of the run, written by the library into these arrays (dose_set_recorder) with the
 * envelope of every interval, so that the figure keeps every peak; drained whenever full. */
enum { RECORDING_CAPACITY = 4096 };
typedef struct recording {
    dose_recorder_t rec;
    dose_sample_t samples[RECORDING_CAPACITY], lo[RECORDING_CAPACITY], hi[RECORDING_CAPACITY];
} recording_t;

static recording_t *recording_new(double interval)
{
    recording_t *r = malloc(sizeof *r);
    if (r == NULL) return NULL;
    dose_recorder_t rec = {sizeof rec, sizeof(dose_sample_t), interval, r->samples, r->lo, r->hi,
                           RECORDING_CAPACITY, 0, 0};
    r->rec = rec;
    return r;
}

/* Pass the recorded samples on and empty the arrays; nonzero when the consumer refused one. */
static int recording_drain(recording_t *r, observer_context_t *ctx)
{
    int failed = 0;
    for (size_t i = 0; i < r->rec.count && !failed; i++)
        failed = take_recorded(ctx, &r->samples[i], &r->lo[i], &r->hi[i]) != 0;
    r->rec.count = 0;
    return failed;
}

/* One cycle, going on after every drain of a full recorder (DOSE_FULL) where it stopped. */
static int run_recorded_cycle(dose_model_t *m, recording_t *r, observer_context_t *ctx, dose_cycle_t *c)
{
    int rc;
    do {
        rc = dose_run_cycle(m, c);
        if (r != NULL && recording_drain(r, ctx)) rc = DOSE_ECALLBACK; /* ctx->why says why */
    } while (rc == DOSE_FULL);
    return rc;
}

static int keep_cycle(run_result_t *r, const dose_cycle_t *c, const cycle_peaks_t *peaks)
{
    if (r->ncycles == r->capacity) {
        size_t capacity = r->capacity ? 2 * r->capacity : 16;
        dose_cycle_t *cycles = realloc(r->cycles, capacity * sizeof *cycles);
        if (cycles == NULL) return -1;
        r->cycles = cycles;
        cycle_peaks_t *kept = realloc(r->peaks, capacity * sizeof *kept);
        if (kept == NULL) return -1;
        r->peaks = kept, r->capacity = capacity;
    }
    r->peaks[r->ncycles] = *peaks;
    r->cycles[r->ncycles++] = *c;
    return 0;
}

/* The twin of d for the peaks when the run samples a grid: the same settings, so the same steps
 * (cli/evaluate.h), observed at every step. NULL when not needed or not possible (no memory):
 * the peaks are then NaN and the run goes on. */
static dose_model_t *peaks_twin(const design_t *d, const sim_hooks_t *hooks, double sample_interval,
                                observer_context_t *twin_ctx)
{
    if (!hooks->want_peaks || hooks->on_sample == NULL || sample_interval <= 0.0) return NULL;
    char err[256];
    dose_model_t *twin = evaluate_model(d, NULL, NULL, 0, err, sizeof err);
    if (twin == NULL) return NULL;
    memset(twin_ctx, 0, sizeof *twin_ctx);
    twin_ctx->track_peaks = 1;
    if (dose_set_observer(twin, observe_peaks, twin_ctx, 0.0) != DOSE_OK) {
        evaluate_model_free(twin);
        return NULL;
    }
    return twin;
}

/* On a terminal only: a line that says which cycle runs, erased before the cycle's row of the
 * table is printed (stdout may be the same terminal). */
static void progress_show(int on, const design_t *d, size_t index, long ncycles)
{
    if (!on) return;
    fprintf(stderr, "\rdosesim: %s: cycle %zu of %ld ", d->label, index + 1, ncycles);
    fflush(stderr);
}

static void progress_erase(int on)
{
    if (!on) return;
    fputs("\r\033[K", stderr);
    fflush(stderr);
}

int simulate(design_t *d, long ncycles, double sample_interval, const sim_hooks_t *hooks, run_result_t *r)
{
    memset(r, 0, sizeof *r);
    observer_context_t ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.hooks = hooks;
    observer_context_t twin_ctx;
    dose_model_t *twin = peaks_twin(d, hooks, sample_interval, &twin_ctx);
    /* Without a grid to sample the samples are every step's: they give the peaks themselves. */
    ctx.track_peaks = hooks->want_peaks && twin == NULL && (hooks->on_sample == NULL || sample_interval <= 0.0);
    /* the samples come from the library's recorder; the peaks alone from an observer of every step */
    recording_t *recording = hooks->on_sample != NULL ? recording_new(sample_interval) : NULL;
    int refused = hooks->on_sample != NULL && (recording == NULL || dose_set_recorder(d->model, &recording->rec) != DOSE_OK);
    if (!refused && hooks->on_sample == NULL && ctx.track_peaks)
        refused = dose_set_observer(d->model, observe_peaks, &ctx, 0.0) != DOSE_OK;
    if (refused) {
        r->status = recording == NULL && hooks->on_sample != NULL ? DOSE_ENOMEM : DOSE_EINVAL;
        snprintf(r->error, sizeof r->error, "%s",
                 r->status == DOSE_ENOMEM ? "out of memory for the recorder's arrays" : dose_last_error(d->model));
        free(recording);
        if (twin != NULL) evaluate_model_free(twin);
        return EXIT_SIMULATION;
    }
    int show_progress = isatty(STDERR_FILENO);
    for (size_t i = 0; i < (size_t)ncycles; i++) {
        if (hooks->on_cycle_start != NULL) hooks->on_cycle_start(i, hooks->user);
        progress_show(show_progress, d, i, ncycles);
        dose_cycle_t c;
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        peaks_start(&ctx.current);
        int rc = run_recorded_cycle(d->model, recording, &ctx, &c);
        cycle_peaks_t peaks = peaks_seen(&ctx.current);
        if (twin != NULL) {
            peaks_start(&twin_ctx.current);
            dose_run_cycle(twin, NULL); /* it stops where d stopped: the same steps */
            peaks = peaks_seen(&twin_ctx.current);
        }
        progress_erase(show_progress);
        if (keep_cycle(r, &c, &peaks) != 0) {
            rc = DOSE_ENOMEM;
            snprintf(ctx.why, sizeof ctx.why, "out of memory keeping the figures of %zu cycles", i + 1);
        }
        if (rc < 0) {
            r->status = rc;
            /* The observer's own reason is the better one when it stopped the run. */
            const char *why = ctx.why[0] != '\0' ? ctx.why : dose_last_error(d->model);
            snprintf(r->reason, sizeof r->reason, "%s", why[0] ? why : dose_strerror(rc));
            snprintf(r->error, sizeof r->error, "cycle %zu: %s", i + 1, r->reason);
        }
        if (hooks->on_cycle_end != NULL && r->ncycles > i) hooks->on_cycle_end(i, &c, rc < 0, hooks->user);
        if (rc < 0) break;
    }
    dose_set_observer(d->model, NULL, NULL, 0.0);
    dose_set_recorder(d->model, NULL); /* (a run stopped while suspended is abandoned) */
    free(recording);
    if (twin != NULL) evaluate_model_free(twin);
    return r->status == DOSE_OK ? EXIT_DONE : EXIT_SIMULATION;
}

const dose_cycle_t *run_result_last(const run_result_t *r)
{
    return r->ncycles > 0 ? &r->cycles[r->ncycles - 1] : NULL;
}

int run_result_failed_at(const run_result_t *r, size_t index)
{
    return r->status != DOSE_OK && index + 1 == r->ncycles;
}

void run_result_free(run_result_t *r)
{
    free(r->cycles);
    free(r->peaks);
    r->cycles = NULL;
    r->peaks = NULL;
    r->ncycles = r->capacity = 0;
}
