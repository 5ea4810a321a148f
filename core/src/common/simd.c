/* simd.c — which version of core's AVX2-compiled kernels runs (simd.h:
 * the RTS kinematics' filters and output stage, eq. 30's block
 * elimination). Both versions give the same bits (no FMA); the AVX2 one is
 * faster where the CPU has it (issue 9, README "Speed, sixth round"). The
 * CPU is asked once, on the first call (C11 call_once: the Monte Carlo's
 * threads may ask together).
 *
 * Pipeline position: common, below every stage that calls it. */
#include "armdyn/simd.h"

#include <threads.h>

static once_flag probe_once = ONCE_FLAG_INIT;
static int cpu_avx2;
static int allowed = 1;

static void probe(void)
{
#if AD_AVX2
  __builtin_cpu_init();
  cpu_avx2 = __builtin_cpu_supports("avx2") != 0;
#endif
}

int ad_avx2(void)
{
  call_once(&probe_once, probe);
  return cpu_avx2 && allowed;
}

void ad_avx2_allow(int allow)
{
  allowed = allow != 0;
}
