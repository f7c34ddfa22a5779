/* Every allocation failure path of the constructors (the SQLite habit): dose_model_new and
 * dose_ode_new run with the k-th allocation failing, for every k until creation succeeds; each
 * failure returns NULL with errno ENOMEM and leaves nothing allocated. A created model or
 * integrator then allocates nothing while it runs.
 *
 * The allocator is interposed at link time (Makefile: -Wl,--wrap=malloc and its kin), so the
 * library's own calls reach the wrappers below while the C library and cmocka keep theirs;
 * under check-sanitize, LeakSanitizer checks the same from outside. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "model_fixtures.h"
#include "test_util.h"

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void __real_free(void *p);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);
void __wrap_free(void *p);

/* The interposer's books (one thread only: this program starts none). */
static unsigned long fail_at;   /* the allocation that fails, counted from arming; 0: none */
static unsigned long attempts;  /* allocations asked for since arming */
static long live;               /* blocks handed out and not yet freed */

static int should_fail(void)
{
    attempts++;
    if (fail_at != 0 && attempts >= fail_at) {
        errno = ENOMEM;
        return 1;
    }
    return 0;
}

void *__wrap_malloc(size_t size)
{
    if (should_fail()) return NULL;
    void *p = __real_malloc(size);
    if (p != NULL) live++;
    return p;
}

void *__wrap_calloc(size_t n, size_t size)
{
    if (should_fail()) return NULL;
    void *p = __real_calloc(n, size);
    if (p != NULL) live++;
    return p;
}

void *__wrap_realloc(void *p, size_t size)
{
    if (should_fail()) return NULL;
    void *q = __real_realloc(p, size);
    if (q != NULL && p == NULL) live++;
    return q;
}

void __wrap_free(void *p)
{
    if (p != NULL) live--;
    __real_free(p);
}

/* fail_at = k: the k-th allocation from now fails, and every one after it. */
static void arm(unsigned long k)
{
    fail_at = k;
    attempts = 0;
}

static void disarm(void) { fail_at = 0; }

static void test_model_new_under_every_allocation_failure(void **state)
{
    (void)state;
    const int drives[] = {DOSE_DRIVE_CAM, DOSE_DRIVE_HYDRAULIC};
    for (size_t d = 0; d < 2; d++) {
        unsigned long k = 1;
        for (;; k++) {
            long live_before = live;
            arm(k);
            errno = 0;
            dose_model_t *m = dose_model_new(drives[d]);
            unsigned long asked = attempts;
            disarm();
            if (m != NULL) {
                assert_true(asked < k); /* it succeeded because the k-th was never asked for */
                dose_model_free(m);
                assert_int_equal(live, live_before);
                break;
            }
            assert_int_equal(errno, ENOMEM);
            assert_int_equal(live, live_before); /* nothing kept from the attempts before */
            assert_true(k < 1000);               /* a constructor with no end of allocations */
        }
        assert_true(k >= 2); /* at least one allocation was failed and survived */
    }
}

static void test_a_created_model_allocates_nothing_while_it_runs(void **state)
{
    (void)state;
    const int drives[] = {DOSE_DRIVE_CAM, DOSE_DRIVE_HYDRAULIC};
    for (size_t d = 0; d < 2; d++) {
        dose_model_t *m = dose_model_new(drives[d]);
        assert_non_null(m);
        arm(1); /* any allocation from here on fails the call that makes it */
        dose_cycle_t c = new_cycle();
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        assert_int_equal(dose_set_string(m, "solver.method", "rodas5p"), DOSE_OK);
        assert_int_equal(dose_run_cycle(m, &c), DOSE_OK);
        for (int i = 0; i < 10; i++) assert_int_equal(dose_step(m, 1e-3, i % 2), DOSE_OK);
        assert_int_equal(dose_reset(m), DOSE_OK);
        assert_int_equal(dose_validate(m), DOSE_OK);
        unsigned long asked = attempts;
        disarm();
        assert_int_equal(asked, 0);
        dose_model_free(m);
    }
}

static int decay(double t, const double *y, double *dydt, void *user)
{
    (void)t, (void)user;
    dydt[0] = -y[0];
    return 0;
}

static void test_ode_new_under_every_allocation_failure(void **state)
{
    (void)state;
    const size_t sizes[] = {1, 3, 64, 65, 500};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        unsigned long k = 1;
        for (;; k++) {
            long live_before = live;
            arm(k);
            errno = 0;
            dose_ode_t *ode = dose_ode_new(sizes[s], decay, NULL);
            unsigned long asked = attempts;
            disarm();
            if (ode != NULL) {
                assert_true(asked < k);
                dose_ode_free(ode);
                assert_int_equal(live, live_before);
                break;
            }
            assert_int_equal(errno, ENOMEM);
            assert_int_equal(live, live_before);
            assert_true(k < 1000);
        }
        assert_true(k >= 2);
    }
}

static void test_a_created_integrator_allocates_nothing_while_it_runs(void **state)
{
    (void)state;
    const int methods[] = {DOSE_METHOD_DOPRI5, DOSE_METHOD_RK4, DOSE_METHOD_RODAS4, DOSE_METHOD_RODAS5P};
    for (size_t i = 0; i < sizeof methods / sizeof methods[0]; i++) {
        dose_ode_t *ode = dose_ode_new(1, decay, NULL);
        assert_non_null(ode);
        arm(1);
        assert_int_equal(dose_ode_set_method(ode, methods[i]), DOSE_OK);
        double t = 0.0, y[1] = {1.0};
        assert_int_equal(dose_ode_init(ode, 0.0, y), DOSE_OK);
        assert_int_equal(dose_ode_advance(ode, 2.0, &t, y), DOSE_OK);
        unsigned long asked = attempts;
        disarm();
        assert_int_equal(asked, 0);
        assert_close(y[0], exp(-2.0), 1e-3);
        dose_ode_free(ode);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_new_under_every_allocation_failure),
        cmocka_unit_test(test_a_created_model_allocates_nothing_while_it_runs),
        cmocka_unit_test(test_ode_new_under_every_allocation_failure),
        cmocka_unit_test(test_a_created_integrator_allocates_nothing_while_it_runs),
    };
    return cmocka_run_group_tests_name("alloc_failure", tests, NULL, NULL);
}
