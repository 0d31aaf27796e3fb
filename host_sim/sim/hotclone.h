/*
 * HOT_AVX2: put before a pixel-loop function of the host's renderers
 * (scene.c, camfx.c) to have GCC compile it twice, for baseline x86-64
 * and for AVX2, and pick one per CPU when the program loads
 * (target_clones, an ifunc). The loops are plain IEEE arithmetic with
 * contraction off (-std=c99) and AVX2 brings no FMA, so both versions
 * compute the same bits, 4 doubles or 8 floats a step instead of 2 or 4
 * (tests/test_camfx.sh compares a ridegen run under qemu-x86_64 -cpu
 * Nehalem, the baseline version, with one on this CPU; docs/scene.md,
 * "Speed"). Empty elsewhere: other compilers and targets, the sanitizer
 * builds, and -DHOT_NO_CLONES. Where HOT_CLONES is 1 a file may also
 * hold an explicit AVX2 form of a loop (target("avx2") and <immintrin.h>),
 * called where hot_avx2() says the CPU has AVX2: the same operations on
 * each element in the same order as the plain loop it stands for.
 */
#ifndef HOTCLONE_H
#define HOTCLONE_H

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(HOT_NO_CLONES)
#define HOT_CLONES 1
#define HOT_AVX2 __attribute__((target_clones("avx2", "default")))
#else
#define HOT_CLONES 0
#define HOT_AVX2
#endif

#if HOT_CLONES
/* 1 if the CPU has AVX2, asked once */
static inline int hot_avx2(void)
{
    static int known = -1;
    if (known < 0)
        known = __builtin_cpu_supports("avx2") ? 1 : 0;
    return known;
}
#endif

/* HOT_INLINE: a helper of HOT_AVX2 functions, inlined into each version
 * (GCC does not inline a plain function into a target clone by itself) */
#if defined(__GNUC__)
#define HOT_INLINE __attribute__((always_inline)) inline
#else
#define HOT_INLINE
#endif

#endif
