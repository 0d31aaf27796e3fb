/*
 * The supersampled scene renderer that scene.c replaced (host only), kept
 * as its reference: the same scenes (scene.h), each pixel the mean of 16
 * point samples on a sheared 4 x 4 grid, every sample a bucket look-up and
 * point-in-shape tests, then the same lens blur and texture, and Box-Muller
 * sensor noise drawn in row-major order. About 100 times slower than
 * scene_render(); tests/test_scene.c compares the two pixel by pixel
 * (docs/scene.md gives the figures).
 */
#ifndef HOST_SIM_SCENE_REF_H
#define HOST_SIM_SCENE_REF_H

#include <stddef.h>
#include <stdint.h>

#include "scene.h"

/* As scene_render() (same checks and return values). */
int scene_render_ref(const scene_opts_t *o, uint8_t *img, size_t stride);

#endif
