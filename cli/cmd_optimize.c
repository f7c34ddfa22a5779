/* dosesim optimize: the best design for a criterion under requirements (docs/dosesim.md,
 * "Optimisation"). Everything the user named is checked before the first evaluation; the search
 * (cli/search.c) sees only the unit cube, this file maps it to the parameters and judges each
 * design: feasible means it ran every cycle, without cavitation or a stall, met every
 * requirement and has a finite criterion. Only a feasible design can be the result. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "commands.h"
#include "criterion.h"
#include "design.h"
#include "diag.h"
#include "drive.h"
#include "evaluate.h"
#include "ini_write.h"
#include "outfile.h"
#include "requirements.h"
#include "search.h"
#include "study_log.h"
#include "study_report.h"
#include "table.h"
#include "vary_range.h"

/* A bound is "hit" within this fraction of the range (the local method's steps are far finer). */
#define ON_BOUND 1e-6
/* The local method converges onto the boundary of an active requirement, where rounding puts
 * half of its points outside: it is steered to stay this far inside (relative to the limit). */
#define STEER_INSIDE 1e-4

typedef struct problem {
    const options_t *o;
    design_t base;
    vary_range_t *ranges;
    const char **range_names;
    size_t dim;
    criterion_names_t names;
    int p_disp_min;          /* index of p_disp_min among the names */
    double vapor_pressure;   /* liquid.vapor_pressure of the base design */
    expr_t criterion;
    requirements_t req;
    /* per evaluation, by index */
    evaluation_t *evals;
    double *values;   /* budget x names.count */
    double *params;   /* budget x dim */
    double *margins;  /* budget x req.count */
} problem_t;

static double *row(double *base, size_t width, long index) { return base + (size_t)index * width; }

static void evaluate(long index, const double *u, search_point_t *out, void *user)
{
    problem_t *p = user;
    double *x = row(p->params, p->dim, index);
    for (size_t j = 0; j < p->dim; j++) x[j] = vary_range_at(&p->ranges[j], u[j]);
    evaluation_t *e = &p->evals[index];
    evaluate_design(&p->base, p->range_names, x, p->dim, p->o->cycles, e);
    double *v = row(p->values, p->names.count, index);
    criterion_input_t in = {e->cycles, e->ncycles, e->status != EVAL_OK, p->o->target_dose};
    criterion_values(&p->names, &in, v);
    double *m = row(p->margins, p->req.count ? p->req.count : 1, index);
    int met = requirements_margins(&p->req, v, m);
    int ran = e->status == EVAL_OK;
    int clean = ran && v[p->names.cavitation] == 0.0 && v[p->names.stalled] == 0.0;
    out->criterion = ran ? expr_eval(&p->criterion, v) : (double)NAN;
    out->feasible = clean && met && isfinite(out->criterion);
    /* The steering values: each requirement's margin relative to its limit (a pressure in Pa
     * and a time in s then weigh alike), and one for the built-in ones. */
    double violation = ran ? 0.0 : (double)INFINITY; /* a design that ran is nearer than one that did not */
    for (size_t k = 0; k < p->req.count; k++) {
        double limit;
        constraint_margin(&p->req.items[k].constraint, v, NULL, &limit);
        double scale = isfinite(limit) && limit != 0.0 ? fabs(limit) : 1.0;
        out->cons[k] = ran && isfinite(m[k]) ? -m[k] / scale + STEER_INSIDE : 1.0;
        if (out->cons[k] > 0.0) violation += out->cons[k];
    }
    /* No cavitation steers by how far p_disp_min stays above the vapour pressure, per bar (the
     * flag itself says only yes or no); a stall or a failure by +1. */
    double vapor = p->vapor_pressure;
    for (size_t j = 0; j < p->dim; j++)
        if (strcmp(p->range_names[j], "liquid.vapor_pressure") == 0) vapor = x[j];
    double cavitation = ran ? (vapor - v[p->p_disp_min]) / 1e5 + 10.0 * STEER_INSIDE : 1.0;
    if (ran && v[p->names.cavitation] != 0.0 && !(cavitation > 0.0)) cavitation = 1e-3;
    out->cons[p->req.count] = ran && v[p->names.stalled] == 0.0 ? cavitation : 1.0;
    if (!clean) violation += 1.0 + (cavitation > 0.0 ? cavitation : 0.0);
    out->violation = violation;
}

static void problem_free(problem_t *p, long budget)
{
    for (long i = 0; p->evals != NULL && i < budget; i++) evaluation_free(&p->evals[i]);
    free(p->evals), free(p->values), free(p->params), free(p->margins);
    free(p->ranges), free((void *)p->range_names);
    expr_free(&p->criterion);
    requirements_free(&p->req);
    design_free(&p->base);
}

/* Everything from the command line, checked; nothing run. */
static int problem_setup(problem_t *p, const options_t *o)
{
    memset(p, 0, sizeof *p);
    p->o = o;
    int rc = design_build(&p->base, o->nconfigs ? o->configs[0] : NULL, o->drive, o->overrides, o->noverrides);
    if (rc != EXIT_DONE) return rc;
    if (o->nvaries == 0) {
        diag_error("optimize needs --vary NAME=LO:HI for each parameter to search (e.g. --vary dispenser.bore=0.015:0.03)");
        return EXIT_USAGE;
    }
    if (o->minimize == NULL) {
        diag_error("optimize needs --minimize EXPR (e.g. --minimize dose_error --target-dose 6e-6)");
        return EXIT_USAGE;
    }
    p->dim = o->nvaries;
    p->ranges = calloc(p->dim, sizeof *p->ranges);
    p->range_names = calloc(p->dim, sizeof *p->range_names);
    if (p->ranges == NULL || p->range_names == NULL) {
        diag_error("out of memory");
        return EXIT_IO;
    }
    for (size_t j = 0; j < p->dim; j++) {
        if (vary_range_parse(o->varies[j], p->base.drive, &p->ranges[j]) != 0) return EXIT_USAGE;
        p->range_names[j] = p->ranges[j].name;
        for (size_t i = 0; i < j; i++)
            if (strcmp(p->ranges[i].name, p->ranges[j].name) == 0) {
                diag_error("--vary %s given twice", p->ranges[j].name);
                return EXIT_USAGE;
            }
    }
    criterion_names_init(&p->names);
    for (size_t k = 0; k < p->names.count; k++)
        if (strcmp(p->names.names[k], "p_disp_min") == 0) p->p_disp_min = (int)k;
    dose_get(p->base.model, "liquid.vapor_pressure", &p->vapor_pressure);
    char err[2560];
    int have_target = !isnan(o->target_dose);
    if (expr_parse(o->minimize, p->names.names, p->names.count, &p->criterion, err, sizeof err) != 0 ||
        criterion_check(&p->names, &p->criterion, have_target, o->cycles, err, sizeof err) != 0) {
        diag_error("--minimize '%s': %s", o->minimize, err);
        return EXIT_USAGE;
    }
    for (size_t k = 0; k < o->nsubject_to; k++)
        if (requirements_add(&p->req, &p->names, o->subject_to[k], "--subject-to", have_target, o->cycles) != 0)
            return EXIT_USAGE;
    if (o->require_path != NULL && requirements_read(&p->req, &p->names, o->require_path, have_target, o->cycles) != 0)
        return EXIT_USAGE;
    return EXIT_DONE;
}

static int problem_alloc(problem_t *p, long budget)
{
    size_t n = (size_t)budget;
    p->evals = calloc(n, sizeof *p->evals);
    p->values = calloc(n * p->names.count, sizeof *p->values);
    p->params = calloc(n * p->dim, sizeof *p->params);
    p->margins = calloc(n * (p->req.count ? p->req.count : 1), sizeof *p->margins);
    if (p->evals == NULL || p->values == NULL || p->params == NULL || p->margins == NULL) return -1;
    for (long i = 0; i < budget; i++)
        if (evaluation_init(&p->evals[i], p->o->cycles) != 0) return -1;
    return 0;
}

static void print_design(const problem_t *p, long index, const search_result_t *r)
{
    const double *x = row(p->params, p->dim, index);
    printf("design %ld (%s):\n", index, r->phase[index] == 0 ? "from the sample" : "from a local search");
    size_t width = 0;
    for (size_t j = 0; j < p->dim; j++)
        if (strlen(p->ranges[j].name) > width) width = strlen(p->ranges[j].name);
    for (size_t j = 0; j < p->dim; j++) {
        const vary_range_t *v = &p->ranges[j];
        printf("  %-*s = %.17g   (searched in %g .. %g%s)\n", (int)width, v->name, x[j], v->lo, v->hi,
               v->log ? ", log scale" : "");
    }
    const evaluation_t *e = &p->evals[index];
    printf("\n");
    table_cycles_header(stdout, p->base.drive);
    for (size_t i = 0; i < e->ncycles; i++)
        table_cycles_row(stdout, p->base.drive, i, &e->cycles[i], e->status != EVAL_OK && i + 1 == e->ncycles);
    if (e->status != EVAL_OK) printf("%s: %s\n", eval_status_word(e->status), e->error);
}

/* The parameters that sit on a bound of their range: the optimum may lie beyond it. */
static void report_bounds(const problem_t *p, const search_result_t *r, long best)
{
    const double *u = &r->u[(size_t)best * p->dim];
    for (size_t j = 0; j < p->dim; j++) {
        const vary_range_t *v = &p->ranges[j];
        if (u[j] <= ON_BOUND || u[j] >= 1.0 - ON_BOUND)
            printf("note: %s sits on the %s bound of its range (%g): the optimum may lie beyond it; "
                   "widen --vary %s if the parameter may go further\n", v->name, u[j] <= ON_BOUND ? "lower" : "upper",
                   u[j] <= ON_BOUND ? v->lo : v->hi, v->name);
    }
}

static void report_infeasible(const problem_t *p, const search_result_t *r)
{
    printf("no feasible design in %ld evaluations.\n", r->nevals);
    long k = r->least_infeasible;
    if (k < 0) return;
    printf("The nearest to feasible was ");
    print_design(p, k, r);
    const double *v = row(p->values, p->names.count, k);
    const evaluation_t *e = &p->evals[k];
    if (e->status == EVAL_OK && v[p->names.cavitation] != 0.0) printf("it cavitates (p_disp fell below the vapour pressure)\n");
    if (e->status == EVAL_OK && v[p->names.stalled] != 0.0) printf("it stalls\n");
    if (p->req.count > 0) putchar('\n'), requirements_table(stdout, &p->req, v, NULL);
}

static void write_log(FILE *f, const problem_t *p, const search_result_t *r)
{
    study_columns_t c = {p->range_names, p->dim, &p->names, 1, 1, 1, &p->req};
    study_log_header(f, &c);
    for (long i = 0; i < r->budget; i++)
        if (r->used[i])
            study_log_row(f, &c, i, r->phase[i], row(p->params, p->dim, i), &p->evals[i],
                          row(p->values, p->names.count, i), r->points[i].criterion,
                          row(p->margins, p->req.count ? p->req.count : 1, i), r->points[i].feasible);
}

static int write_best(outfile_t *f, const problem_t *p, long best)
{
    char err[640];
    dose_model_t *m = evaluate_model(&p->base, p->range_names, row(p->params, p->dim, best), p->dim, err, sizeof err);
    if (m == NULL) {
        diag_error("--best: %s", err);
        outfile_abort(f);
        return EXIT_IO;
    }
    char comment[1024];
    snprintf(comment, sizeof comment, "the best design of 'dosesim optimize' (evaluation %ld), criterion %s\n"
             "reproduce its figures with: dosesim run --config FILE --cycles %ld", best, p->o->minimize, p->o->cycles);
    ini_write_design(f->f, m, comment);
    law_tables_write(f->f, &p->base.tables);
    evaluate_model_free(m);
    return outfile_commit(f) == 0 ? EXIT_DONE : EXIT_IO;
}

static void study_of(const problem_t *p, const search_result_t *r, study_table_t *s)
{
    memset(s, 0, sizeof *s);
    s->params = p->range_names;
    s->nparams = p->dim;
    s->names = &p->names;
    s->nrows = 0;
    s->rows = calloc((size_t)r->budget, sizeof *s->rows);
    for (long i = 0; s->rows != NULL && i < r->budget; i++) {
        if (!r->used[i]) continue;
        study_table_row_t *q = &s->rows[s->nrows++];
        q->index = i;
        q->params = row(p->params, p->dim, i);
        q->values = row(p->values, p->names.count, i);
        q->ok = p->evals[i].status == EVAL_OK;
        q->feasible = r->points[i].feasible;
        q->criterion = r->points[i].criterion;
    }
    s->have_criterion = 1;
    s->is_grid = 0;
}

static long processors(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? n : 1;
}

static int open_outputs(const options_t *o, outfile_t *log, outfile_t *best, outfile_t *report)
{
    if (o->log_path != NULL && outfile_open(log, o->log_path) != 0) return -1;
    if (o->best_path != NULL && outfile_open(best, o->best_path) != 0) return outfile_abort(log), -1;
    if (o->report_path != NULL && outfile_open(report, o->report_path) != 0)
        return outfile_abort(log), outfile_abort(best), -1;
    return 0;
}

int command_optimize(const options_t *o)
{
    if (!search_available()) {
        diag_error("this dosesim was built without NLopt: optimize is not available (install libnlopt-dev, "
                   "then rebuild with make)");
        return EXIT_USAGE;
    }
    problem_t p;
    int rc = problem_setup(&p, o);
    outfile_t log = {NULL, NULL, NULL, NULL, 0}, best_file = {NULL, NULL, NULL, NULL, 0}, report = {NULL, NULL, NULL, NULL, 0};
    if (rc == EXIT_DONE && open_outputs(o, &log, &best_file, &report) != 0) rc = EXIT_USAGE;
    if (rc == EXIT_DONE && problem_alloc(&p, o->budget) != 0) {
        diag_error("out of memory for %ld evaluations", o->budget);
        rc = EXIT_IO;
    }
    if (rc != EXIT_DONE) {
        outfile_abort(&log), outfile_abort(&best_file), outfile_abort(&report);
        problem_free(&p, o->budget);
        return rc;
    }
    long jobs = o->jobs > 0 ? o->jobs : processors();
    search_config_t config = {p.dim, p.req.count + 1, o->budget, (unsigned long)o->seed, jobs, evaluate, &p};
    search_result_t r;
    char err[256];
    printf("dosesim %s \xc2\xb7 optimize \xc2\xb7 %s drive \xc2\xb7 %zu parameter%s \xc2\xb7 budget %ld \xc2\xb7 seed %llu\n",
           dose_version_string(), drive_name(p.base.drive), p.dim, p.dim == 1 ? "" : "s", o->budget, o->seed);
    printf("minimize %s", o->minimize);
    for (size_t k = 0; k < p.req.count; k++) printf("%s%s", k ? ", " : " subject to ", p.req.items[k].text);
    printf("%sno cavitation, no stall\n", p.req.count ? ", " : " subject to ");
    fflush(stdout);
    if (search_run(&config, &r, err, sizeof err) != 0) {
        diag_error("%s", err);
        outfile_abort(&log), outfile_abort(&best_file), outfile_abort(&report);
        problem_free(&p, o->budget);
        return EXIT_IO;
    }
    long nfeasible = 0;
    for (long i = 0; i < r.budget; i++) nfeasible += r.used[i] && r.points[i].feasible;
    printf("%ld evaluations: a Latin-hypercube sample of %ld, then %d local searches (COBYLA) from its best points; %ld feasible\n\n",
           r.nevals, r.sample_size, r.nstarts, nfeasible);
    int result_rc = EXIT_DONE;
    if (r.best >= 0) {
        printf("best: criterion %.17g, ", r.points[r.best].criterion);
        print_design(&p, r.best, &r);
        if (p.req.count > 0) putchar('\n'), requirements_table(stdout, &p.req, row(p.values, p.names.count, r.best), NULL);
        report_bounds(&p, &r, r.best);
    } else {
        report_infeasible(&p, &r);
        result_rc = EXIT_UNMET;
    }
    fflush(stdout);

    int io_rc = EXIT_DONE;
    if (o->log_path != NULL) {
        write_log(log.f, &p, &r);
        if (outfile_commit(&log) != 0) io_rc = EXIT_IO;
    }
    if (o->best_path != NULL) {
        if (r.best >= 0) {
            if (write_best(&best_file, &p, r.best) != EXIT_DONE) io_rc = EXIT_IO;
        } else {
            outfile_abort(&best_file);
            diag_error("--best %s not written: no feasible design", o->best_path);
        }
    }
    if (o->report_path != NULL) {
        study_table_t s;
        study_of(&p, &r, &s);
        if (s.rows == NULL) {
            diag_error("out of memory for the report");
            outfile_abort(&report);
            io_rc = EXIT_IO;
        } else {
            char title[256];
            snprintf(title, sizeof title, "dosesim optimize: minimize %s", o->minimize);
            study_report_write(report.f, &s, title);
            if (outfile_commit(&report) != 0) io_rc = EXIT_IO;
        }
        free(s.rows);
    }
    search_result_free(&r);
    problem_free(&p, o->budget);
    if (ferror(stdout)) return EXIT_IO;
    return io_rc != EXIT_DONE ? io_rc : result_rc;
}
