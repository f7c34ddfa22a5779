/* A design whose run failed meets nothing, whatever its figures so far would say. */
#include "compare_verdict.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"

int compare_verdict_load(compare_verdict_t *v, const options_t *o)
{
    memset(v, 0, sizeof *v);
    criterion_names_init(&v->names);
    int have_target = !isnan(o->target_dose);
    if (o->minimize != NULL && o->require_path == NULL) {
        diag_error("compare: --minimize orders the designs that meet --require FILE; give the file too");
        return EXIT_USAGE;
    }
    if (o->require_path != NULL && o->json) {
        diag_error("--require prints a table: it does not go with --json");
        return EXIT_USAGE;
    }
    char err[2560];
    if (o->minimize != NULL &&
        (expr_parse(o->minimize, v->names.names, v->names.count, &v->criterion, err, sizeof err) != 0 ||
         criterion_check(&v->names, &v->criterion, have_target, o->cycles, err, sizeof err) != 0)) {
        diag_error("--minimize '%s': %s", o->minimize, err);
        return EXIT_USAGE;
    }
    if (o->require_path != NULL &&
        requirements_read(&v->req, &v->names, o->require_path, have_target, o->cycles) != 0)
        return EXIT_USAGE;
    return EXIT_DONE;
}

typedef struct ranked {
    size_t design;
    double criterion;
} ranked_t;

static int by_criterion(const void *a, const void *b)
{
    const ranked_t *x = a, *y = b;
    if (x->criterion != y->criterion) return x->criterion < y->criterion ? -1 : 1;
    return x->design < y->design ? -1 : x->design > y->design;
}

int compare_verdict_print(const compare_verdict_t *v, const options_t *o, const design_t *designs,
                          const run_result_t *results, size_t n)
{
    if (v->req.count == 0) return EXIT_DONE;
    ranked_t *meeting = calloc(n ? n : 1, sizeof *meeting);
    if (meeting == NULL) {
        diag_error("out of memory");
        return EXIT_IO;
    }
    size_t nmeet = 0;
    for (size_t k = 0; k < n; k++) {
        double values[CRITERION_MAX_NAMES];
        criterion_input_t in = {results[k].cycles, results[k].ncycles, results[k].status != DOSE_OK, o->target_dose};
        criterion_values(&v->names, &in, values);
        char label[128];
        snprintf(label, sizeof label, "\n%s%s:", designs[k].label, results[k].status != DOSE_OK ? " (the run failed)" : "");
        int met = requirements_table(stdout, &v->req, values, label) && results[k].status == DOSE_OK;
        if (met) {
            double c = v->criterion.nops ? expr_eval(&v->criterion, values) : (double)k;
            meeting[nmeet++] = (ranked_t){k, isnan(c) ? (double)INFINITY : c};
        }
    }
    qsort(meeting, nmeet, sizeof *meeting, by_criterion);
    if (nmeet == 0) {
        printf("\nno design meets every requirement\n");
    } else {
        printf("\nmeeting every requirement%s%s%s:", o->minimize ? ", best first by " : "", o->minimize ? o->minimize : "",
               "");
        for (size_t k = 0; k < nmeet; k++) {
            printf(" %s", designs[meeting[k].design].label);
            if (o->minimize) printf(" (%.6g)", meeting[k].criterion);
            if (k + 1 < nmeet) putchar(',');
        }
        putchar('\n');
    }
    free(meeting);
    return nmeet > 0 ? EXIT_DONE : EXIT_UNMET;
}

void compare_verdict_free(compare_verdict_t *v)
{
    requirements_free(&v->req);
    expr_free(&v->criterion);
}
