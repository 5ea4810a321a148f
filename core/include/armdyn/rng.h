/* rng.h — a small seeded pseudo-random generator (xoshiro256**, seeded by
 * splitmix64) with uniform and Gaussian draws, for the virtual lab and
 * Monte Carlo work. No global state: each caller owns its AdRng, so runs
 * are reproducible from their seed and threads never share a stream.
 * Not for cryptography. */
#ifndef ARMDYN_RNG_H
#define ARMDYN_RNG_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uint64_t s[4];    /* generator state, never all zero */
  double spare;     /* second normal deviate of the last Box–Muller pair */
  int has_spare;    /* 1 when spare is waiting */
} AdRng;

/* Seeds the stream; the same seed gives the same sequence everywhere. */
void ad_rng_seed(AdRng *rng, uint64_t seed);

/* Next 64 random bits. */
uint64_t ad_rng_next(AdRng *rng);

/* Uniform in [0, 1), 53 random bits. */
double ad_rng_uniform(AdRng *rng);

/* n uniforms into u: those of n ad_rng_uniform calls in a row (the same
 * stream, the generator inlined: for batches, as the Monte Carlo's). */
void ad_rng_uniform_fill(AdRng *rng, double *u, size_t n);

/* Standard normal N(0, 1) (Box–Muller). */
double ad_rng_gauss(AdRng *rng);

#ifdef __cplusplus
}
#endif
#endif
