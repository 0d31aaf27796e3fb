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
 * builds, and -DHOT_NO_CLONES.
 */
#ifndef HOTCLONE_H
#define HOTCLONE_H

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(HOT_NO_CLONES)
#define HOT_AVX2 __attribute__((target_clones("avx2", "default")))
#else
#define HOT_AVX2
#endif

#endif
