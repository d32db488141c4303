/*
 * Seeded Gaussian height noise per world lattice cell, shared by the tools
 * (fsa-scene, fsa-scene-log, fsa-noise-study) so that the same seed puts the
 * same noise on the same world cell in every tool: a map is a measurement of
 * one terrain, and its error does not change between sweeps of a fused map.
 *
 * N(0, 1) from a hash of (seed, i, j): splitmix64 (Steele, Lea & Flood,
 * "Fast splittable pseudorandom number generators", OOPSLA 2014) gives two
 * uniforms, Box-Muller the normal. Header-only (fsa-scene is built from one
 * file, data/README.md).
 */
#ifndef FSA_TOOLS_NOISE_H
#define FSA_TOOLS_NOISE_H

#include <math.h>
#include <stdint.h>

static uint64_t fsa_noise_mix(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/* A standard normal deviate for lattice cell (i, j) under seed. */
static double fsa_noise_gauss(uint64_t seed, int64_t i, int64_t j)
{
    uint64_t h = fsa_noise_mix(fsa_noise_mix(fsa_noise_mix(seed) ^ (uint64_t)i) ^ (uint64_t)j);
    uint64_t h2 = fsa_noise_mix(h);
    double u1 = ((double)(h >> 11) + 0.5) * (1.0 / 9007199254740992.0); /* (0, 1) */
    double u2 = (double)(h2 >> 11) * (1.0 / 9007199254740992.0);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* Lattice index of a cell centre at c (m) on cells of cell_m. */
static int64_t fsa_noise_index(double c, double cell_m)
{
    return (int64_t)floor(c / cell_m + 0.5);
}

#endif /* FSA_TOOLS_NOISE_H */
