/* The library as a program linked against the shared object sees it: version, error strings,
 * and no symbol but the public dose_* ones. */
#include <dlfcn.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "dose.h"

#define DOSE_STR2(x) #x
#define DOSE_STR(x) DOSE_STR2(x)
#define DOSE_STRINGIFY_MAJOR DOSE_STR(DOSE_VERSION_MAJOR)

static void test_version_matches_header(void **state)
{
    (void)state;
    char expected[32];
    snprintf(expected, sizeof expected, "%d.%d.%d", DOSE_VERSION_MAJOR, DOSE_VERSION_MINOR, DOSE_VERSION_PATCH);
    assert_int_equal(dose_version(), DOSE_VERSION_MAJOR * 10000 + DOSE_VERSION_MINOR * 100 + DOSE_VERSION_PATCH);
    assert_int_equal(dose_version(), DOSE_VERSION_NUMBER);
    assert_string_equal(dose_version_string(), expected);
}

static void test_error_strings_are_distinct(void **state)
{
    (void)state;
    const int codes[] = {DOSE_OK, DOSE_ROOT, DOSE_EINVAL, DOSE_ENOMEM, DOSE_ESTEP, DOSE_EMAXSTEPS,
                         DOSE_ECALLBACK, DOSE_ENONFINITE, DOSE_EUNKNOWN, DOSE_ERANGE,
                         DOSE_EINCONSISTENT, DOSE_ESTALL, DOSE_ESTATE, DOSE_ESINGULAR, DOSE_EMISUSE,
                         DOSE_EINTERRUPTED};
    const size_t n = sizeof codes / sizeof codes[0];
    const char *unknown = dose_strerror(-1000);
    assert_non_null(unknown);
    for (size_t i = 0; i < n; i++) {
        const char *text = dose_strerror(codes[i]);
        assert_non_null(text);
        assert_true(strlen(text) > 3);
        assert_string_not_equal(text, unknown);
        for (size_t j = 0; j < i; j++) assert_string_not_equal(text, dose_strerror(codes[j]));
    }
}

/* The shared object resolves public names and hides internal ones (built with
 * -fvisibility=hidden and a version script). */
static void test_internal_symbols_are_hidden(void **state)
{
    (void)state;
    void *lib = dlopen("libdose.so." DOSE_STRINGIFY_MAJOR, RTLD_NOW | RTLD_LOCAL);
    assert_non_null(lib);
    assert_non_null(dlsym(lib, "dose_version"));
    assert_non_null(dlsym(lib, "dose_run_cycle"));
    assert_non_null(dlsym(lib, "dose_ode_advance"));
    const char *internal[] = {"dose_params_find", "dose_model_derive", "dose_motor_kloss", "dose_valve_flow",
                              "dose_cam_lift", "dose_model_validate", "dose_drive_hydraulic", "dose_drive_cam"};
    for (size_t i = 0; i < sizeof internal / sizeof internal[0]; i++) {
        if (dlsym(lib, internal[i]) != NULL) fail_msg("internal symbol %s is exported", internal[i]);
    }
    dlclose(lib);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_version_matches_header),
        cmocka_unit_test(test_error_strings_are_distinct),
        cmocka_unit_test(test_internal_symbols_are_hidden),
    };
    return cmocka_run_group_tests_name("abi", tests, NULL, NULL);
}
