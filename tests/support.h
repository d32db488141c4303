/* Shared helpers for the cmocka tests. */
#ifndef FSA_TEST_SUPPORT_H
#define FSA_TEST_SUPPORT_H

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

/* Hook for every value assert_close_rel/abs compares: nothing under cmocka;
 * the target's harness (tests/target/cmocka.h) prints it. */
#ifndef FSA_TEST_VALUE
#define FSA_TEST_VALUE(name, v) ((void)0)
#endif

/* Deterministic generator (xorshift64*), uniform in [0, 1); *s != 0. */
static inline double test_uniform(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

/* Fail unless |got - want| <= rel * max(|want|, floor). */
#define assert_close_rel(got, want, rel, floor_)                                  \
    do {                                                                          \
        double g_ = (got), w_ = (want), s_ = fabs(w_) > (floor_) ? fabs(w_) : (floor_); \
        FSA_TEST_VALUE(#got, g_);                                                 \
        if (!(fabs(g_ - w_) <= (rel) * s_)) {                                     \
            print_error("%s = %.12g, expected %.12g (rel tol %g)\n", #got, g_, w_,  \
                        (double)(rel));                                           \
            fail();                                                               \
        }                                                                         \
    } while (0)

/* Fail unless |got - want| <= tol. */
#define assert_close_abs(got, want, tol)                                          \
    do {                                                                          \
        double g_ = (got), w_ = (want);                                           \
        FSA_TEST_VALUE(#got, g_);                                                 \
        if (!(fabs(g_ - w_) <= (tol))) {                                          \
            print_error("%s = %.12g, expected %.12g (abs tol %g)\n", #got, g_, w_,  \
                        (double)(tol));                                           \
            fail();                                                               \
        }                                                                         \
    } while (0)

#endif
