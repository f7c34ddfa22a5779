/* One rule for dose_last_error (docs/api.md, "Errors"): every failed call on a model sets it, its
 * message naming the cause; a successful call that changes the model clears it; a successful
 * call that only reads (a const model) leaves it. A hook's failure keeps its own message through
 * the run that it stopped. And the codes' texts come from the one list in dose.h. */
#include <string.h>

#include "dose.h"
#include "test_util.h"

static void test_failures_set_it_changes_clear_it_reads_leave_it(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_HYDRAULIC);
    double v;
    assert_string_equal(dose_last_error(m), "");
    assert_int_equal(dose_get(m, "no.such", &v), DOSE_EUNKNOWN); /* a const call that fails */
    assert_non_null(strstr(dose_last_error(m), "no.such"));
    assert_int_equal(dose_get(m, "plunger.stroke", &v), DOSE_OK); /* a const call that succeeds */
    assert_non_null(strstr(dose_last_error(m), "no.such"));
    assert_int_equal(dose_set(m, "plunger.stroke", -1.0), DOSE_ERANGE);
    assert_non_null(strstr(dose_last_error(m), "plunger.stroke = -1"));
    assert_int_equal(dose_set_motor(m, NULL, NULL), DOSE_OK); /* changes the model: clears */
    assert_string_equal(dose_last_error(m), "");
    assert_int_equal(dose_set_observer(m, NULL, NULL, -1.0), DOSE_EINVAL);
    assert_non_null(strstr(dose_last_error(m), "observer interval"));
    assert_int_equal(dose_set_observer(m, NULL, NULL, 0.0), DOSE_OK);
    assert_string_equal(dose_last_error(m), "");
    dose_model_free(m);
}

static double failing_motor(double omega_motor, void *user)
{
    (void)omega_motor, (void)user;
    return (double)NAN;
}

static void test_a_hooks_message_survives_its_run(void **state)
{
    (void)state;
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    assert_int_equal(dose_set_motor(m, failing_motor, NULL), DOSE_OK);
    assert_int_equal(dose_step(m, 1e-3, 1.0), DOSE_ECALLBACK);
    assert_non_null(strstr(dose_last_error(m), "motor hook returned a non-finite torque"));
    dose_model_free(m);
}

#define CHECK_TEXT(name, value, text) assert_string_equal(dose_strerror(name), text);

static void test_codes_and_texts_from_one_list(void **state)
{
    (void)state;
    DOSE_STATUS_CODES(CHECK_TEXT)
    assert_int_equal(DOSE_ESINGULAR, -12);
    assert_string_equal(dose_strerror(-99), "unknown error code");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_failures_set_it_changes_clear_it_reads_leave_it),
        cmocka_unit_test(test_a_hooks_message_survives_its_run),
        cmocka_unit_test(test_codes_and_texts_from_one_list),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
