/*
 * Clutter for the perspective room (host only, double; ridegen
 * --room-clutter C; docs/scene.md, "Clutter in the perspective room"):
 * the things a laboratory in use holds besides its furniture, added to a
 * built room3d_t as more furniture objects (boxes of any orientation, each
 * face shaded and back-face culled as room3d.c's furniture):
 *   - on every table: monitors (screen tilted back), open laptops (lid
 *     leaning back), binders and paper stacks, boxes, at seeded places and
 *     angles;
 *   - standing people (the experimenters: legs apart, torso leaning, arms
 *     swung), camera tripods (splayed legs), boards and frames leaning on
 *     the side walls, cardboard boxes on the floor, at seeded angles,
 *     in the room's free strips (outside the slalom's band, off the
 *     whiteboards).
 * Units: metres and radians in the room frame of room3d.h; C is a density,
 * 0..4 (u below: a uniform draw in [0, 1)): per table floor(2 C + u) items,
 * at most 3; per free floor spot (8 between the table groups by the side
 * walls, 4 at the end walls beside the whiteboards) floor(C / 2 + u)
 * items, at most 2 (a person 40 %, a tripod 20 %, a box stack 40 %; at the
 * end walls box stacks only); per table gap by a side wall a leaning board
 * with probability 0.4 C. At C = 1 (--realism paper): 2 items a table,
 * an item in half the spots (about 1.6 people), about 3 boards.
 * C = 0 adds nothing (the room's faces stay as room3d_build made them).
 * Reproducible from the seed: a random stream of its own (not room3d's).
 */
#ifndef HOST_SIM_ROOM3D_CLUTTER_H
#define HOST_SIM_ROOM3D_CLUTTER_H

#include <stdint.h>

#include "room3d.h"

#define ROOM3D_CLUTTER_MAX 4.0 /* largest density C */

/* Add the clutter of density c (0..ROOM3D_CLUTTER_MAX) and seed to rm
 * (built by room3d_build). Returns the number of faces added (stops
 * quietly at ROOM3D_MAX_FACES / ROOM3D_MAX_OBJS). */
int room3d_clutter(room3d_t *rm, uint64_t seed, double c);

#endif
