/* dosesim run: one design, N cycles. The table is printed a row per cycle as they end; the CSV
 * is written while the run goes (its rows are not kept in memory); the samples are kept only
 * when a figure is wanted. Whatever happens in the run, the outputs get what was computed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "csv.h"
#include "design.h"
#include "diag.h"
#include "drive.h"
#include "ini_write.h"
#include "json.h"
#include "outputs.h"
#include "requirements.h"
#include "simulate.h"
#include "table.h"
#include "warnings.h"

typedef struct run_sink {
    outfile_t *csv;     /* NULL: no CSV */
    int csv_failed;     /* a write to the CSV failed: the run stopped, outfile_commit says why */
    series_t *series;   /* NULL: no figure */
    FILE *table;        /* NULL: --json, no rows as we go */
    int drive;
} run_sink_t;

static int on_sample(const series_point_t *p, void *user, char *why, size_t why_size)
{
    run_sink_t *s = user;
    if (s->csv != NULL) {
        csv_write_point(s->csv->f, p);
        if (outfile_failed(s->csv)) {
            s->csv_failed = 1;
            snprintf(why, why_size, "cannot write '%s': %s", s->csv->path, strerror(s->csv->error));
            return 1;
        }
    }
    if (s->series != NULL && series_append(s->series, p) != 0) {
        snprintf(why, why_size, "out of memory keeping the time series for the figure (%zu samples, %.0f MiB); "
                 "use fewer --cycles or a larger --sample", s->series->count,
                 (double)(s->series->count * series_point_size()) / 1048576.0);
        return 1;
    }
    return 0;
}

static void on_cycle_end(size_t index, const dose_cycle_t *c, int failed, void *user)
{
    run_sink_t *s = user;
    if (s->table != NULL) table_cycles_row(s->table, s->drive, index, c, failed);
    diag_check_stdout();
}

/* "dosesim 1.0.0 · hydraulic drive · 3 cycles · examples/hydraulic.ini" above the table. */
static void print_title(const design_t *d, long cycles)
{
    printf("dosesim %s \xc2\xb7 %s drive \xc2\xb7 %ld cycle%s \xc2\xb7 %s\n\n", dose_version_string(), drive_name(d->drive),
           cycles, cycles == 1 ? "" : "s", d->config ? d->config : "built-in defaults");
}

/* --write-config: the complete effective design, every parameter, so the file alone reproduces it. */
static int write_config(outfile_t *f, const design_t *d)
{
    char comment[256];
    snprintf(comment, sizeof comment, "the complete design of 'dosesim run'%s%s (dosesim %s)", d->config ? " of " : "",
             d->config ? d->config : "", dose_version_string());
    ini_write_design(f->f, d->model, comment);
    law_tables_write(f->f, &d->tables);
    return outfile_commit(f) == 0 ? EXIT_DONE : EXIT_IO;
}

/* --require: the verdict of each requirement on the run (its last cycle, dose_spread over all). */
typedef struct verdict {
    double values[CRITERION_MAX_NAMES];
    const requirements_t *req;
    int met;
} verdict_t;

static void judge(const options_t *o, const criterion_names_t *names, const requirements_t *req,
                  const run_result_t *result, verdict_t *v)
{
    criterion_input_t in = {result->cycles, result->ncycles, result->status != DOSE_OK, o->target_dose};
    criterion_values(names, &in, v->values);
    v->req = req;
    v->met = result->status == DOSE_OK;
    for (size_t k = 0; k < req->count; k++) {
        double margin = constraint_margin(&req->items[k].constraint, v->values, NULL, NULL);
        if (!constraint_met(&req->items[k].constraint, margin)) v->met = 0;
    }
}

/* The verdict in the JSON: "requirements" (each with its value, limit, margin, met) and "met". */
static void verdict_json(FILE *f, void *user)
{
    const verdict_t *v = user;
    fputs(",\n  \"requirements\": ", f);
    requirements_json(f, v->req, v->values);
    fprintf(f, ",\n  \"requirements_met\": %s", v->met ? "true" : "false");
}

int command_run(const options_t *o)
{
    design_t design;
    int rc = design_build_checked(&design, o->nconfigs ? o->configs[0] : NULL, o->drive, o->overrides, o->noverrides,
                                  o->strict ? DESIGN_STRICT : 0);
    if (rc != EXIT_DONE) {
        design_free(&design);
        return rc;
    }
    criterion_names_t names;
    criterion_names_init(&names);
    requirements_t req = {NULL, 0, 0};
    if (o->require_path != NULL &&
        requirements_read(&req, &names, o->require_path, !isnan(o->target_dose), o->cycles) != 0) {
        requirements_free(&req);
        design_free(&design);
        return EXIT_USAGE;
    }
    outputs_t out;
    outfile_t config_out = {NULL, NULL, NULL, NULL, 0};
    if ((rc = outputs_open(&out, o)) == EXIT_DONE && o->write_config_path != NULL &&
        outfile_open(&config_out, o->write_config_path) != 0) {
        outputs_abort(&out);
        rc = EXIT_USAGE;
    }
    if (rc != EXIT_DONE) {
        requirements_free(&req);
        design_free(&design);
        return rc;
    }
    series_t series = {NULL, 0, 0, SERIES_FIGURE_LIMIT};
    run_sink_t sink = {out.want_csv ? &out.csv : NULL, 0, outputs_need_series(&out) ? &series : NULL,
                       o->json ? NULL : stdout, design.drive};
    if (sink.csv != NULL) csv_write_header(sink.csv->f);
    if (!o->json) {
        print_title(&design, o->cycles);
        table_cycles_header(stdout, design.drive);
    }
    sim_hooks_t hooks = {sink.csv != NULL || sink.series != NULL ? on_sample : NULL, NULL, on_cycle_end, &sink,
                         o->json || out.want_report};
    run_result_t result;
    int sim_rc = simulate(&design, o->cycles, o->sample_interval, &hooks, &result);

    warnings_t warnings;
    if (warnings_collect(&design, &result, &warnings) != 0) diag_error("out of memory collecting the warnings");
    verdict_t verdict;
    if (req.count > 0) judge(o, &names, &req, &result, &verdict);
    if (o->json) {
        json_run_with(stdout, &design, o->cycles, &result, &warnings, req.count > 0 ? verdict_json : NULL, &verdict);
    } else if (warnings.count > 0) {
        putchar('\n');
        table_warnings(stdout, &warnings, NULL);
    }
    if (req.count > 0 && !o->json) putchar('\n'), requirements_table(stdout, &req, verdict.values, NULL);
    int verdict_rc = req.count > 0 && !verdict.met ? EXIT_UNMET : EXIT_DONE;
    diag_flush_stdout();

    double *starts = malloc((result.ncycles ? result.ncycles : 1) * sizeof *starts);
    for (size_t i = 0; starts != NULL && i < result.ncycles; i++) starts[i] = result.cycles[i].t_start;
    char title[160];
    int named = design.config != NULL && strcmp(design.label, drive_name(design.drive)) != 0; /* the drive once */
    snprintf(title, sizeof title, "%s%s%s drive: %zu cycle%s%s", named ? design.label : "", named ? ", " : "",
             drive_name(design.drive), result.ncycles, result.ncycles == 1 ? "" : "s",
             result.status == DOSE_ESTALL ? ", the last one stalled" : result.status != DOSE_OK ? ", the last one failed" : "");
    plot_trace_t trace = {design.label, &series, 0, series.count, 0.0, design.drive, 1.0};
    plot_t plot = {title, "time t, s", &trace, 1, starts, starts ? result.ncycles : 0};
    report_t report = {&design, &result, &warnings, 1, 0, o->cycles, &plot};
    int io_rc = outputs_finish(&out, &plot, &report);
    if (o->write_config_path != NULL && write_config(&config_out, &design) != EXIT_DONE) io_rc = EXIT_IO;
    requirements_free(&req);

    /* A CSV that could not be written stopped the run: outputs_finish said why, exit status 1. */
    if (sink.csv_failed) sim_rc = EXIT_IO;
    else if (sim_rc != EXIT_DONE) diag_error("%s", result.error);
    size_t suspicious = warnings_suspicious(&warnings);
    if (sim_rc == EXIT_DONE && o->strict && suspicious > 0) {
        diag_error("--strict: %zu warning%s about results no real pump gives (above)", suspicious,
                   suspicious == 1 ? "" : "s");
        sim_rc = EXIT_SIMULATION;
    }
    free(starts);
    warnings_free(&warnings);
    run_result_free(&result);
    series_free(&series);
    design_free(&design);
    if (sim_rc != EXIT_DONE) return sim_rc;
    return io_rc != EXIT_DONE ? io_rc : verdict_rc;
}
