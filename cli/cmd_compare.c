/* dosesim compare: several designs side by side, the paper's comparison of the drives. Each
 * design runs its cycles; the table and the figure show its last cycle (the first ones carry
 * the start-up), so only that cycle's samples are kept. A design that fails does not stop the
 * others: its column shows how far it got, and the exit status says that something failed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "compare_verdict.h"
#include "design.h"
#include "diag.h"
#include "drive.h"
#include "json.h"
#include "outputs.h"
#include "simulate.h"
#include "table.h"
#include "warnings.h"

typedef struct compare_sink {
    series_t *series;
} compare_sink_t;

static int on_sample(const series_point_t *p, void *user, char *why, size_t why_size)
{
    compare_sink_t *s = user;
    if (series_append(s->series, p) != 0) {
        snprintf(why, why_size, "out of memory keeping the last cycle's time series (%zu samples); use a larger "
                 "--sample", s->series->count);
        return 1;
    }
    return 0;
}

/* Only the last cycle is shown: forget the one before, but keep its last point, which is the new
 * cycle's first (a repeated sample is passed on once, see simulate.c). */
static void on_cycle_start(size_t index, void *user)
{
    compare_sink_t *s = user;
    series_t *series = s->series;
    (void)index;
    if (series->count > 0) series->points[0] = series->points[series->count - 1];
    series->count = series->count > 0 ? 1 : 0;
}

/* Two files of one name in different directories: "pump" and "pump (2)" tell the columns apart. */
static void number_equal_labels(design_t *designs, size_t n)
{
    for (size_t j = 1; j < n; j++)
        for (size_t i = 0; i < j; i++)
            if (strcmp(designs[i].label, designs[j].label) == 0) {
                char numbered[sizeof designs[j].label];
                snprintf(numbered, sizeof numbered, "%.40s (%zu)", designs[j].label, j + 1);
                memcpy(designs[j].label, numbered, sizeof numbered);
                break;
            }
}

int command_compare(const options_t *o)
{
    size_t n = o->nconfigs ? o->nconfigs : (size_t)drive_count();
    design_t *designs = calloc(n, sizeof *designs);
    run_result_t *results = calloc(n, sizeof *results);
    warnings_t *warnings = calloc(n, sizeof *warnings);
    series_t *series = calloc(n, sizeof *series);
    plot_trace_t *traces = calloc(n, sizeof *traces);
    if (designs == NULL || results == NULL || warnings == NULL || series == NULL || traces == NULL) {
        diag_error("out of memory");
        free(designs), free(results), free(warnings), free(series), free(traces);
        return EXIT_IO;
    }
    /* Every design is built before anything runs: a configuration error stops all with nothing written. */
    int rc = EXIT_DONE;
    size_t built = 0;
    for (; built < n && rc == EXIT_DONE; built++) {
        int drive = o->nconfigs ? -1 : drive_listed((int)built);
        rc = design_build_checked(&designs[built], o->nconfigs ? o->configs[built] : NULL, drive, o->overrides,
                                  o->noverrides, DESIGN_SHARED_OVERRIDES | (o->strict ? DESIGN_STRICT : 0));
    }
    if (rc == EXIT_DONE)
        rc = design_check_shared_overrides(designs, n, o->overrides, o->noverrides, o->strict ? DESIGN_STRICT : 0);
    number_equal_labels(designs, built);
    compare_verdict_t verdict;
    if (rc == EXIT_DONE) rc = compare_verdict_load(&verdict, o);
    else memset(&verdict, 0, sizeof verdict);
    outputs_t out;
    memset(&out, 0, sizeof out);
    if (rc == EXIT_DONE) rc = outputs_open(&out, o);
    if (rc != EXIT_DONE) {
        compare_verdict_free(&verdict);
        for (size_t k = 0; k < built; k++) design_free(&designs[k]);
        free(designs), free(results), free(warnings), free(series), free(traces);
        return rc;
    }

    int sim_rc = EXIT_DONE;
    for (size_t k = 0; k < n; k++) {
        series[k].limit = SERIES_FIGURE_LIMIT;
        compare_sink_t sink = {&series[k]};
        int keep = outputs_need_series(&out);
        sim_hooks_t hooks = {keep ? on_sample : NULL, keep ? on_cycle_start : NULL, NULL, &sink,
                             o->json || o->report_path != NULL};
        if (simulate(&designs[k], o->cycles, o->sample_interval, &hooks, &results[k]) != EXIT_DONE) {
            sim_rc = EXIT_SIMULATION;
            diag_error("%s: %s", designs[k].label, results[k].error);
        }
        if (warnings_collect(&designs[k], &results[k], &warnings[k]) != 0) diag_error("out of memory");
        const dose_cycle_t *last = run_result_last(&results[k]);
        double ratio = 1.0;
        dose_get(designs[k].model, "gear.ratio", &ratio);
        traces[k] = (plot_trace_t){designs[k].label, &series[k], 0, series[k].count, last ? last->t_start : 0.0,
                                   designs[k].drive, ratio};
    }

    if (o->json) {
        json_compare(stdout, designs, results, warnings, n, o->cycles);
    } else {
        printf("dosesim %s \xc2\xb7 compare \xc2\xb7 last of %ld cycle%s per design\n\n", dose_version_string(),
               o->cycles, o->cycles == 1 ? "" : "s");
        table_compare(stdout, designs, results, n);
        size_t nwarn = 0;
        for (size_t k = 0; k < n; k++) nwarn += warnings[k].count;
        if (nwarn) putchar('\n');
        for (size_t k = 0; k < n; k++) table_warnings(stdout, &warnings[k], designs[k].label);
    }
    int verdict_rc = compare_verdict_print(&verdict, o, designs, results, n);
    compare_verdict_free(&verdict);
    diag_flush_stdout();

    plot_t plot = {"Comparison: the last cycle of each design", "time from the start of the cycle, s", traces, n,
                   NULL, 0};
    report_t report = {designs, results, warnings, n, 1, o->cycles, &plot};
    int io_rc = outputs_finish(&out, &plot, &report);

    for (size_t k = 0; sim_rc == EXIT_DONE && o->strict && k < n; k++)
        if (warnings_suspicious(&warnings[k]) > 0) {
            diag_error("--strict: %s: warnings about results no real pump gives (above)", designs[k].label);
            sim_rc = EXIT_SIMULATION;
        }
    for (size_t k = 0; k < n; k++) {
        warnings_free(&warnings[k]);
        run_result_free(&results[k]);
        series_free(&series[k]);
        design_free(&designs[k]);
    }
    free(designs), free(results), free(warnings), free(series), free(traces);
    if (sim_rc != EXIT_DONE) return sim_rc;
    return io_rc != EXIT_DONE ? io_rc : verdict_rc;
}
