/* One protocol for every size-versioned struct of dose.h (docs/api.md, "Size-versioned
 * structs"): the library fills min(caller's size, its size) bytes, writes that size back and
 * leaves the caller's bytes beyond alone. Checked for a smaller, an equal and a larger caller
 * size on every struct and every function that fills one, through the public API only. */
#include <stddef.h>
#include <string.h>

#include "dose.h"
#include "test_util.h"

#define SPARE 24
#define POISON 0xab

typedef int (*fill_fn)(void *buf, void *context);

/* Fill with the caller's size `size` in a poisoned buffer; the size written back. */
static uint32_t fill_with_size(fill_fn fill, void *context, uint32_t size, unsigned char *buf, size_t buf_size)
{
    memset(buf, POISON, buf_size);
    memcpy(buf, &size, sizeof size);
    assert_int_equal(fill(buf, context), DOSE_OK);
    uint32_t written;
    memcpy(&written, buf, sizeof written);
    return written;
}

/* The three cases for a struct of library size `full` whose second member starts at `second`. */
static void check_protocol(fill_fn fill, void *context, size_t full, size_t second, const char *what)
{
    unsigned char equal[512], smaller[512], larger[512];
    assert_true(full + SPARE <= sizeof equal);
    /* equal: every byte the library's */
    assert_int_equal(fill_with_size(fill, context, (uint32_t)full, equal, full + SPARE), full);
    for (size_t k = full; k < full + SPARE; k++) assert_int_equal(equal[k], POISON);
    /* smaller (an older caller: the size member and the first member only): its prefix only */
    assert_int_equal(fill_with_size(fill, context, (uint32_t)second, smaller, full + SPARE), second);
    for (size_t k = second; k < full + SPARE; k++)
        if (smaller[k] != POISON) fail_msg("%s: byte %zu written beyond the caller's size %zu", what, k, second);
    /* larger (a newer caller): the library's size back, the caller's tail untouched */
    assert_int_equal(fill_with_size(fill, context, (uint32_t)(full + SPARE), larger, full + SPARE), full);
    assert_memory_equal(larger + sizeof(uint32_t), equal + sizeof(uint32_t), full - sizeof(uint32_t));
    for (size_t k = full; k < full + SPARE; k++)
        if (larger[k] != POISON) fail_msg("%s: byte %zu of a larger caller's tail written", what, k);
    /* unset size: refused, nothing written */
    memset(smaller, POISON, full);
    memset(smaller, 0, sizeof(uint32_t));
    assert_int_equal(fill(smaller, context), DOSE_EINVAL);
    for (size_t k = sizeof(uint32_t); k < full; k++) assert_int_equal(smaller[k], POISON);
}

static int fill_param_info(void *buf, void *context)
{
    (void)context;
    return dose_param_info(3, buf);
}
static int fill_drive_info(void *buf, void *context)
{
    (void)context;
    return dose_drive_info(DOSE_DRIVE_CAM, buf);
}
static int fill_method_info(void *buf, void *context)
{
    (void)context;
    return dose_ode_method_info(DOSE_METHOD_RODAS5P, buf);
}
static int fill_state(void *buf, void *context) { return dose_get_state(context, buf); }
static int fill_sample(void *buf, void *context) { return dose_get_sample(context, buf); }
static int fill_model_stats(void *buf, void *context) { return dose_get_stats(context, buf); }
static int fill_ode_stats(void *buf, void *context) { return dose_ode_get_stats(context, buf); }

/* A cycle from the same state each time, so that the three fills compare. */
static int fill_cycle(void *buf, void *context)
{
    dose_model_t *m = context;
    uint32_t size;
    memcpy(&size, buf, sizeof size);
    if (size < sizeof(uint32_t)) return dose_run_cycle(m, buf);
    dose_reset(m);
    return dose_run_cycle(m, buf);
}

static int rhs_decay(double t, const double *y, double *dydt, void *user)
{
    (void)t, (void)user;
    dydt[0] = -y[0];
    return 0;
}

static void test_library_wide_structs(void **state)
{
    (void)state;
    check_protocol(fill_param_info, NULL, sizeof(dose_param_info_t), offsetof(dose_param_info_t, drives), "param_info");
    check_protocol(fill_drive_info, NULL, sizeof(dose_drive_info_t), offsetof(dose_drive_info_t, description),
                   "drive_info");
    check_protocol(fill_method_info, NULL, sizeof(dose_ode_method_info_t), offsetof(dose_ode_method_info_t, order),
                   "method_info");
}

static void test_model_structs(void **state)
{
    (void)state;
    for (int drive = 0; drive < dose_drive_count(); drive++) {
        dose_model_t *m = dose_model_new(drive);
        assert_non_null(m);
        assert_int_equal(dose_set(m, "cycle.t_max", 0.05), DOSE_OK); /* short: a stalled cycle is filled too */
        assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_OK);
        check_protocol(fill_state, m, sizeof(dose_state_t), offsetof(dose_state_t, t), "state");
        check_protocol(fill_sample, m, sizeof(dose_sample_t), offsetof(dose_sample_t, t), "sample");
        check_protocol(fill_model_stats, m, sizeof(dose_ode_stats_t), offsetof(dose_ode_stats_t, nsteps),
                       "model stats");
        dose_cycle_t c;
        memset(&c, 0, sizeof c);
        c.size = sizeof c;
        int rc = dose_run_cycle(m, &c);
        assert_true(rc == DOSE_OK || rc == DOSE_ESTALL);
        dose_model_free(m);
    }
}

/* dose_run_cycle's figures, also when a cycle stalls (DOSE_ESTALL, figures filled as far as they got). */
static int fill_stalling_cycle(void *buf, void *context)
{
    int rc = fill_cycle(buf, context);
    return rc == DOSE_ESTALL ? DOSE_OK : rc;
}

static void test_cycle_struct(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    check_protocol(fill_cycle, m, sizeof(dose_cycle_t), offsetof(dose_cycle_t, t_start), "cycle");
    assert_int_equal(dose_set(m, "cycle.t_max", 0.01), DOSE_OK);
    check_protocol(fill_stalling_cycle, m, sizeof(dose_cycle_t), offsetof(dose_cycle_t, t_start), "stalled cycle");
    dose_model_free(m);
}

static void test_ode_stats_struct(void **state)
{
    (void)state;
    dose_ode_t *ode = dose_ode_new(1, rhs_decay, NULL);
    double y = 1.0, t;
    assert_int_equal(dose_ode_init(ode, 0.0, &y), DOSE_OK);
    assert_int_equal(dose_ode_advance(ode, 1.0, &t, &y), DOSE_OK);
    check_protocol(fill_ode_stats, ode, sizeof(dose_ode_stats_t), offsetof(dose_ode_stats_t, nsteps), "ode stats");
    dose_ode_free(ode);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_library_wide_structs),
        cmocka_unit_test(test_model_structs),
        cmocka_unit_test(test_cycle_struct),
        cmocka_unit_test(test_ode_stats_struct),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
