/* Shared helpers of the libFuzzer targets (tests/fuzz/fuzz_*.c): a byte
 * reader over the fuzz input, a file view of it for the file readers, and
 * the property check that aborts (so libFuzzer reports the input). */
#ifndef FSA_FUZZ_UTIL_H
#define FSA_FUZZ_UTIL_H

#define _GNU_SOURCE 1
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

/* A violated property: print it and abort (libFuzzer saves the input). */
#define FUZZ_CHECK(cond)                                                         \
    do {                                                                         \
        if (!(cond)) {                                                           \
            fprintf(stderr, "%s:%d: property violated: %s\n", __FILE__, __LINE__, \
                    #cond);                                                      \
            FUZZ_REPORT();                                                       \
            abort();                                                             \
        }                                                                        \
    } while (0)

/* A target may define FUZZ_REPORT() to print context on a violation. */
#ifndef FUZZ_REPORT
#define FUZZ_REPORT() ((void)0)
#endif

typedef struct fuzz_in {
    const uint8_t *p;
    size_t n, at;
} fuzz_in;

static inline fuzz_in fuzz_in_make(const uint8_t *p, size_t n)
{
    fuzz_in f;
    f.p = p;
    f.n = n;
    f.at = 0;
    return f;
}

/* k bytes (zeros once the input runs out). */
static inline void fuzz_bytes(fuzz_in *f, void *dst, size_t k)
{
    size_t have = f->at < f->n ? f->n - f->at : 0;
    size_t take = have < k ? have : k;
    memcpy(dst, f->p + f->at, take);
    memset((uint8_t *)dst + take, 0, k - take);
    f->at += take;
}

static inline uint8_t fuzz_u8(fuzz_in *f)
{
    uint8_t v;
    fuzz_bytes(f, &v, 1);
    return v;
}

static inline int64_t fuzz_i64(fuzz_in *f)
{
    int64_t v;
    fuzz_bytes(f, &v, sizeof v);
    return v;
}

/* Any double, NaN and infinity included: the raw bit pattern. */
static inline double fuzz_raw_double(fuzz_in *f)
{
    double v;
    fuzz_bytes(f, &v, sizeof v);
    return v;
}

/* A double that is usually near `centre` (within +-span), sometimes one of
 * the hostile specials, sometimes any bit pattern: lets the fuzzer reach
 * deep code (plausible values) and the edges (non-finite, huge, tiny). */
static inline double fuzz_double(fuzz_in *f, double centre, double span)
{
    static const double special[] = {0.0, -0.0, NAN, INFINITY, -INFINITY, 1e308, -1e308,
                                     5e-324, 1e-300, 1.0, -1.0};
    uint8_t sel = fuzz_u8(f);
    if (sel < 200) {
        uint16_t r;
        fuzz_bytes(f, &r, sizeof r);
        return centre + span * ((double)r / 32767.5 - 1.0);
    }
    if (sel < 240) {
        return special[sel % (sizeof special / sizeof special[0])];
    }
    return fuzz_raw_double(f);
}

static inline size_t fuzz_left(const fuzz_in *f)
{
    return f->at < f->n ? f->n - f->at : 0;
}

/* The bytes as a file for the readers that take a path: an anonymous
 * memory file, named through /proc/self/fd. Returns the fd (close it) and
 * the name in name[64], or -1. */
static inline int fuzz_memfile(const uint8_t *p, size_t n, char name[64])
{
    int fd = memfd_create("fsa-fuzz", 0);
    size_t off = 0;
    if (fd < 0) {
        return -1;
    }
    while (off < n) {
        ssize_t w = write(fd, p + off, n - off);
        if (w <= 0) {
            close(fd);
            return -1;
        }
        off += (size_t)w;
    }
    snprintf(name, 64, "/proc/self/fd/%d", fd);
    return fd;
}

#endif /* FSA_FUZZ_UTIL_H */
