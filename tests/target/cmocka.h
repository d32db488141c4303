/* A stand-in for <cmocka.h> so that the cmocka tests build, unchanged, for
 * a bare-metal target (Cortex-M7 under QEMU, newlib with semihosting) and,
 * as their twin for comparison, on the host (scripts/target-test.sh puts
 * this directory first on the include path). It covers the subset the
 * tests that run on the target use: assert_true/false, assert_int_equal,
 * assert_int_not_equal, assert_memory_equal, assert_string_equal, fail, print_message/error and
 * the group runners. A failed assertion prints where and longjmps out of
 * the test, as cmocka does; each group ends with a line
 * "<group>: N passed, N failed".
 *
 * Every value a test compares with assert_close_rel/abs (tests/support.h)
 * is also printed as "VAL <expression> <%.17g>", so the host and target
 * runs can be compared number by number (scripts/target-compare.awk).
 *
 * One test program is one translation unit: the state below is static. */
#ifndef FSA_TARGET_CMOCKA_H
#define FSA_TARGET_CMOCKA_H

#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* Every compared value, at full precision (see support.h). */
#define FSA_TEST_VALUE(name, v) printf("VAL %s %.17g\n", name, (double)(v))

typedef void (*fsa_tt_fn)(void **state);
struct CMUnitTest {
    const char *name;
    fsa_tt_fn test_func;
};
#define cmocka_unit_test(f) {#f, f}

static jmp_buf fsa_tt_env;

static inline void print_message(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline void print_message(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
}

static inline void print_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline void print_error(const char *fmt, ...)
{
    va_list ap;
    printf("ERROR: ");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
}

static inline void fsa_tt_fail(const char *file, int line, const char *what)
{
    printf("ERROR: %s:%d: %s\n", file, line, what);
    longjmp(fsa_tt_env, 1);
}

#define fail() fsa_tt_fail(__FILE__, __LINE__, "fail()")
#define assert_true(c) ((c) ? (void)0 : fsa_tt_fail(__FILE__, __LINE__, #c))
#define assert_false(c) (!(c) ? (void)0 : fsa_tt_fail(__FILE__, __LINE__, "!(" #c ")"))

/* Decimal text of v into buf (newlib's printf has no %jd). */
static inline const char *fsa_tt_itoa(intmax_t v, char buf[24])
{
    uintmax_t u = v < 0 ? (uintmax_t)0 - (uintmax_t)v : (uintmax_t)v;
    char *p = buf + 23;
    *p = '\0';
    do {
        *--p = (char)('0' + (int)(u % 10u));
        u /= 10u;
    } while (u != 0u);
    if (v < 0) {
        *--p = '-';
    }
    return p;
}

static inline void fsa_tt_int_equal(intmax_t a, intmax_t b, const char *file, int line, const char *what)
{
    if (a != b) {
        char ba[24], bb[24];
        printf("ERROR: %s:%d: %s: %s != %s\n", file, line, what, fsa_tt_itoa(a, ba), fsa_tt_itoa(b, bb));
        longjmp(fsa_tt_env, 1);
    }
}
#define assert_int_equal(a, b) \
    fsa_tt_int_equal((intmax_t)(a), (intmax_t)(b), __FILE__, __LINE__, #a " == " #b)
#define assert_int_not_equal(a, b) assert_true((intmax_t)(a) != (intmax_t)(b))
#define assert_memory_equal(a, b, n) \
    assert_true(memcmp((const void *)(a), (const void *)(b), (n)) == 0)
#define assert_string_equal(a, b) assert_true(strcmp((a), (b)) == 0)

/* Run the tests; returns the number that failed (as cmocka). */
static inline int fsa_tt_run(const char *group, const struct CMUnitTest *t, size_t n)
{
    volatile size_t i;
    volatile int passed = 0, failed = 0;
    for (i = 0; i < n; ++i) {
        void *state = NULL;
        printf("[ RUN      ] %s\n", t[i].name);
        if (setjmp(fsa_tt_env) == 0) {
            t[i].test_func(&state);
            printf("[       OK ] %s\n", t[i].name);
            passed++;
        } else {
            printf("[  FAILED  ] %s\n", t[i].name);
            failed++;
        }
    }
    printf("%s: %d passed, %d failed\n", group, passed, failed);
    return failed;
}
#define cmocka_run_group_tests_name(name, tests, setup, teardown) \
    fsa_tt_run(name, tests, sizeof(tests) / sizeof((tests)[0]))
#define cmocka_run_group_tests(tests, setup, teardown) \
    fsa_tt_run(#tests, tests, sizeof(tests) / sizeof((tests)[0]))

#endif
