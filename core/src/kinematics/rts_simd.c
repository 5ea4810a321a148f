/* rts_simd.c — which version of the RTS filters' AVX2-compiled kernels
 * runs (rts_taylor.h's RTS_AVX2: the scalar filters' lanes in rts_noise.c,
 * the coupled filter's update in rts_filter_step.c). Both versions give
 * the same bits (no FMA); the AVX2 one is faster where the CPU has it
 * (issue 9, README "Speed, sixth round"). The CPU is asked once, on the
 * first call (C11 call_once: the Monte Carlo's threads may ask together).
 *
 * Pipeline position: a helper of the RTS kinematics (rts_*.c). */
#include "rts_taylor.h"

#include <threads.h>

static once_flag probe_once = ONCE_FLAG_INIT;
static int cpu_avx2;
static int allowed = 1;

static void probe(void)
{
#if RTS_AVX2
  __builtin_cpu_init();
  cpu_avx2 = __builtin_cpu_supports("avx2") != 0;
#endif
}

int rts_avx2(void)
{
  call_once(&probe_once, probe);
  return cpu_avx2 && allowed;
}

void rts_avx2_allow(int allow)
{
  allowed = allow != 0;
}
