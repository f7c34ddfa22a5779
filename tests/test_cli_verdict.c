/* The requirement columns a study row gets (cli/study_verdict.c), for the optimisation log and for
 * a sweep's rows: margins in order, empty where a requirement has no value, feasible only for a
 * design that ran cleanly and met everything. The test links the command line's objects. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "criterion.h"
#include "requirements.h"
#include "study_verdict.h"

static dose_cycle_t cycle(double v, double duration, double p_max, int flags)
{
    dose_cycle_t c;
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    c.v_delivered = v, c.duration = duration, c.p_disp_max = p_max, c.flags = flags;
    return c;
}

static char *cells(const requirements_t *r, const criterion_names_t *n, const dose_cycle_t *c, size_t nc, int ran,
                   int *feasible)
{
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    assert_non_null(f);
    *feasible = study_verdict_cells(f, r, n, c, nc, ran, 6e-6);
    fclose(f);
    return text;
}

static void test_margins_and_feasible(void **state)
{
    (void)state;
    criterion_names_t names;
    criterion_names_init(&names);
    requirements_t r = {NULL, 0, 0};
    assert_int_equal(requirements_add(&r, &names, "duration <= 1.5", "--subject-to", 1, 2), 0);
    assert_int_equal(requirements_add(&r, &names, "dose_error <= 0.01", "--subject-to", 1, 2), 0);
    assert_int_equal(requirements_add(&r, &names, "min(p_disp_max, 7e6) >= 6.5e6", "--subject-to", 1, 2), 0);

    char *header = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&header, &size);
    study_verdict_header(f, &r);
    fclose(f);
    assert_string_equal(header, ",duration <= 1.5,dose_error <= 0.01,\"min(p_disp_max, 7e6) >= 6.5e6\",feasible");
    free(header);

    int feasible;
    dose_cycle_t good[2] = {cycle(6.01e-6, 1.0, 6.6e6, 0), cycle(6.03e-6, 1.25, 6.8e6, 0)};
    char *text = cells(&r, &names, good, 2, 1, &feasible);
    assert_int_equal(feasible, 1);
    /* margins of the last cycle: 1.5 - 1.25, 0.01 - 0.005, 6.8e6 - 6.5e6 */
    double m1, m2, m3;
    int flag;
    assert_int_equal(sscanf(text, ",%lf,%lf,%lf,%d", &m1, &m2, &m3, &flag), 4);
    assert_close(m1, 0.25, 1e-15);
    assert_close(m2, 0.01 - 0.03e-6 / 6e-6, 1e-12);
    assert_close(m3, 0.3e6, 1e-12);
    assert_int_equal(flag, 1);
    free(text);

    dose_cycle_t cavitating[1] = {cycle(6.0e-6, 1.0, 6.6e6, DOSE_FLAG_CAVITATION)};
    free(cells(&r, &names, cavitating, 1, 1, &feasible));
    assert_int_equal(feasible, 0);  /* every requirement met, but it cavitates */

    dose_cycle_t slow[1] = {cycle(6.0e-6, 2.0, 6.6e6, 0)};
    free(cells(&r, &names, slow, 1, 1, &feasible));
    assert_int_equal(feasible, 0);

    text = cells(&r, &names, NULL, 0, 0, &feasible);  /* an invalid design: nothing ran */
    assert_string_equal(text, ",,,,0");
    assert_int_equal(feasible, 0);
    free(text);
    requirements_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_margins_and_feasible)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
