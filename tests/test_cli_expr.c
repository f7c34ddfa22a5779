/* The expression reader of the command line (cli/expr.c), on the cases of tests/expr_cases.txt
 * that the Python reader is tested on too. The reader is a part of dosesim, not of the library:
 * its source is compiled into this test. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "../cli/edit_distance.c"
#include "../cli/expr.c"

static const char *const names[] = {"a", "b", "c", "v_delivered", "duration", "p_disp_max", "dose_error",
                                    "first.v_delivered"};
static const double values[] = {2.0, 3.0, -4.0, 6e-6, 0.5, 12e6, 0.01, 5e-6};
enum { NNAMES = sizeof names / sizeof names[0] };

static const char *cases_path(void)
{
    const char *p = getenv("DOSE_EXPR_CASES");
    return p != NULL ? p : "tests/expr_cases.txt";
}

/* Split a line at tabs into at most 4 fields (the line is changed). */
static int split(char *line, char **field)
{
    int n = 0;
    line[strcspn(line, "\n")] = '\0';
    field[n++] = line;
    for (char *p = line; *p != '\0' && n < 4; p++)
        if (*p == '\t') *p = '\0', field[n++] = p + 1;
    return n;
}

static double expected_number(const char *text)
{
    if (strcmp(text, "inf") == 0) return (double)INFINITY;
    return strtod(text, NULL);
}

static void check_value(const char *text, const char *expect, int line)
{
    expr_t e;
    char err[512];
    if (expr_parse(text, names, NNAMES, &e, err, sizeof err) != 0) fail_msg("line %d: '%s': %s", line, text, err);
    double got = expr_eval(&e, values), want = expected_number(expect);
    if (isinf(want)) {
        if (got != want) fail_msg("line %d: '%s' = %g, expected %g", line, text, got, want);
    } else {
        assert_close_at(got, want, 1e-15, 1e-300, text, cases_path(), line);
    }
    expr_free(&e);
}

static void check_error(const char *text, const char *column, const char *part, int line, int as_constraint)
{
    char err[2048], prefix[32];
    int rc;
    if (as_constraint) {
        constraint_t c;
        rc = constraint_parse(text, names, NNAMES, &c, err, sizeof err);
        if (rc == 0) constraint_free(&c);
    } else {
        expr_t e;
        rc = expr_parse(text, names, NNAMES, &e, err, sizeof err);
        if (rc == 0) expr_free(&e);
    }
    if (rc == 0) fail_msg("line %d: '%s' was read without an error", line, text);
    snprintf(prefix, sizeof prefix, "column %s: ", column);
    if (strncmp(err, prefix, strlen(prefix)) != 0 || strstr(err, part) == NULL)
        fail_msg("line %d: '%s': got \"%s\", expected \"%s%s...\"", line, text, err, prefix, part);
}

static void check_constraint(const char *text, const char *margin, const char *met, int line)
{
    constraint_t c;
    char err[512];
    if (constraint_parse(text, names, NNAMES, &c, err, sizeof err) != 0)
        fail_msg("line %d: '%s': %s", line, text, err);
    double m = constraint_margin(&c, values, NULL, NULL);
    assert_close_at(m, strtod(margin, NULL), 1e-15, 1e-300, text, cases_path(), line);
    assert_int_equal(constraint_met(&c, m), atoi(met));
    constraint_free(&c);
}

static void test_shared_cases(void **state)
{
    (void)state;
    FILE *f = fopen(cases_path(), "r");
    if (f == NULL) fail_msg("cannot read %s (run from the source tree or set DOSE_EXPR_CASES)", cases_path());
    char buf[1024];
    int line = 0, checked = 0;
    while (fgets(buf, sizeof buf, f) != NULL) {
        line++;
        if (buf[0] == '#' || buf[0] == '\n') continue;
        char *field[4] = {NULL, NULL, NULL, NULL};
        int n = split(buf, field);
        if (strcmp(field[0], "value") == 0 && n == 3) check_value(field[1], field[2], line);
        else if (strcmp(field[0], "error") == 0 && n == 4) check_error(field[1], field[2], field[3], line, 0);
        else if (strcmp(field[0], "cerror") == 0 && n == 4) check_error(field[1], field[2], field[3], line, 1);
        else if (strcmp(field[0], "met") == 0 && n == 4) check_constraint(field[1], field[2], field[3], line);
        else fail_msg("%s:%d: not a case line", cases_path(), line);
        checked++;
    }
    fclose(f);
    assert_true(checked > 50);
}

static void test_uses_name_its_first_column(void **state)
{
    (void)state;
    expr_t e;
    char err[256];
    assert_int_equal(expr_parse("1 + b*a + a", names, NNAMES, &e, err, sizeof err), 0);
    assert_int_equal(expr_uses(&e, 0), 7);
    assert_int_equal(expr_uses(&e, 1), 5);
    assert_int_equal(expr_uses(&e, 2), 0);
    expr_free(&e);
}

static void test_nan_propagates_through_min_and_max(void **state)
{
    (void)state;
    expr_t e;
    char err[256];
    double v[NNAMES];
    memcpy(v, values, sizeof v);
    v[0] = (double)NAN;
    assert_int_equal(expr_parse("min(b, a)", names, NNAMES, &e, err, sizeof err), 0);
    assert_true(isnan(expr_eval(&e, v)));
    expr_free(&e);
    constraint_t c;
    assert_int_equal(constraint_parse("a <= 1e300", names, NNAMES, &c, err, sizeof err), 0);
    assert_false(constraint_met(&c, constraint_margin(&c, v, NULL, NULL)));
    constraint_free(&c);
}

static void test_deep_nesting_is_refused(void **state)
{
    (void)state;
    char text[400];
    size_t n = 0;
    for (int k = 0; k < 100; k++) text[n++] = '(';
    text[n++] = 'a';
    for (int k = 0; k < 100; k++) text[n++] = ')';
    text[n] = '\0';
    expr_t e;
    char err[256];
    assert_int_equal(expr_parse(text, names, NNAMES, &e, err, sizeof err), -1);
    assert_non_null(strstr(err, "nests more than"));
    /* a long flat sum needs no depth */
    n = 0;
    for (int k = 0; k < 120; k++) text[n++] = 'a', text[n++] = '+';
    text[n++] = 'b';
    text[n] = '\0';
    assert_int_equal(expr_parse(text, names, NNAMES, &e, err, sizeof err), 0);
    assert_close(expr_eval(&e, values), 243.0, 1e-15);
    expr_free(&e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shared_cases),
        cmocka_unit_test(test_uses_name_its_first_column),
        cmocka_unit_test(test_nan_propagates_through_min_and_max),
        cmocka_unit_test(test_deep_nesting_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
