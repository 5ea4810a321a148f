/* rng.c — xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64,
 * and Box–Muller normals: the noise source of the virtual lab (pixel noise
 * on projected points). See rng.h. */
#include "armdyn/rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void ad_rng_seed(AdRng *rng, uint64_t seed)
{
  uint64_t x = seed;
  for (int i = 0; i < 4; i++)
    rng->s[i] = splitmix64(&x);
  rng->has_spare = 0;
  rng->spare = 0.0;
}

/* The generator's step and the uniform of its bits, inlined into the
 * batch (ad_rng_uniform_fill): the public functions may be interposed in
 * the shared library, so the compiler keeps their calls. */
static inline uint64_t step(uint64_t *s)
{
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

static inline double unit(uint64_t x)
{
  return (double)(x >> 11) * 0x1.0p-53;
}

uint64_t ad_rng_next(AdRng *rng)
{
  return step(rng->s);
}

double ad_rng_uniform(AdRng *rng)
{
  return unit(step(rng->s));
}

void ad_rng_uniform_fill(AdRng *rng, double *u, size_t n)
{
  for (size_t i = 0; i < n; i++)
    u[i] = unit(step(rng->s));
}

double ad_rng_gauss(AdRng *rng)
{
  if (rng->has_spare) {
    rng->has_spare = 0;
    return rng->spare;
  }
  double u1 = 1.0 - ad_rng_uniform(rng); /* (0, 1]: log is finite */
  double u2 = ad_rng_uniform(rng);
  double r = sqrt(-2.0 * log(u1));
  double a = 6.283185307179586476925 * u2; /* 2π */
  rng->spare = r * sin(a);
  rng->has_spare = 1;
  return r * cos(a);
}
