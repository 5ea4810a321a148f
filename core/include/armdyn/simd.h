/* simd.h — whether the kernels that core also compiles for AVX2 run in
 * their AVX2 version (implemented in src/common/simd.c). They are compiled
 * with AD_TARGET_AVX2, without FMA, so every product and sum rounds as in
 * the SSE2 build: both versions give the same bits, the AVX2 one is faster
 * where the CPU has it (issue 9; users: the RTS kinematics, rts_taylor.h,
 * and eq. 30's block elimination, dynamics/invdyn_fast.c). x86-64
 * GNU/Linux with GCC or Clang only; elsewhere AD_AVX2 is 0. */
#ifndef ARMDYN_SIMD_H
#define ARMDYN_SIMD_H

#if defined(__GNUC__) && defined(__x86_64__) && defined(__gnu_linux__) && defined(__has_attribute)
#if __has_attribute(target)
#define AD_TARGET_AVX2 __attribute__((target("avx2")))
#define AD_AVX2 1
#endif
#endif
#ifndef AD_AVX2
#define AD_AVX2 0
#endif

/* 1 where the AVX2 versions run: the CPU has AVX2 (asked once, thread-safe)
 * and ad_avx2_allow has not turned them off. ad_avx2_allow(0) is for the
 * tests: the SSE2 versions on an AVX2 machine, whose outputs must be the
 * same bits (core-motion-rts_simd); not while an analysis runs. */
int ad_avx2(void);
void ad_avx2_allow(int allow);

#endif
