/* A perspective room for the 3D visual-vertical tests; see scene3d.h. */
#include "scene3d.h"

#include <math.h>
#include "dmath.h"
#include <stdlib.h>

#define PI 3.14159265358979323846

void scene3d_opts_default(scene3d_opts_t *o)
{
    o->width = 640;
    o->height = 480;
    o->roll = 0;
    o->pitch = 0;
    o->yaw = 0;
    o->fov_h = 60;
    o->noise = 1;
    o->ss = 3;
    o->blur = 1;
    o->kind = SCENE3D_ROOM;
    o->seed = 1;
}

/* head -> world: Ry(yaw) Rx(-pitch) Rz(-roll) */
static void rot(const scene3d_opts_t *o, double R[3][3])
{
    double r = -o->roll * PI / 180, p = -o->pitch * PI / 180, y = o->yaw * PI / 180;
    double Rz[3][3] = {{dm_cos(r), -dm_sin(r), 0}, {dm_sin(r), dm_cos(r), 0}, {0, 0, 1}};
    double Rx[3][3] = {{1, 0, 0}, {0, dm_cos(p), -dm_sin(p)}, {0, dm_sin(p), dm_cos(p)}};
    double Ry[3][3] = {{dm_cos(y), 0, dm_sin(y)}, {0, 1, 0}, {-dm_sin(y), 0, dm_cos(y)}};
    double T[3][3];
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            T[i][j] = 0;
            for (k = 0; k < 3; k++) {
                T[i][j] += Rx[i][k] * Rz[k][j];
            }
        }
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            R[i][j] = 0;
            for (k = 0; k < 3; k++) {
                R[i][j] += Ry[i][k] * T[k][j];
            }
        }
    }
}

void scene3d_truth(const scene3d_opts_t *o, double up_cam[3], double *theta_g, double *pitch)
{
    double R[3][3], uh[3];
    int i;
    rot(o, R);
    for (i = 0; i < 3; i++) {
        uh[i] = R[1][i]; /* R^T (0, 1, 0) */
    }
    up_cam[0] = uh[0];
    up_cam[1] = -uh[1];
    up_cam[2] = -uh[2];
    *theta_g = dm_atan2(uh[1], uh[0]) * 180 / PI;
    *pitch = dm_asin(uh[2] > 1 ? 1 : (uh[2] < -1 ? -1 : uh[2])) * 180 / PI;
}

static double frac(double x) { return x - floor(x); }

/* luma of a wall point: w along the wall (m), y height (m), wall index */
static double wall_luma(double w, double y, int wall)
{
    static const double base[4] = {150, 120, 170, 105};
    double L = base[wall];
    double u = w + 1.3 * wall;
    double p = frac(u / 2.2) * 2.2; /* bays of 2.2 m */
    if (y < 0.12) {
        return 60; /* skirting */
    }
    if (p < 0.3) {
        L = 200; /* column */
    } else if (p > 0.8 && p < 1.9 && y < 2.1) {
        if (p < 0.88 || p > 1.82 || y > 2.02) {
            L = 45; /* door frame */
        } else {
            L = 85; /* door */
        }
    }
    if (y > 1.1 && y < 1.14 && (p < 0.3 || p > 1.9)) {
        L = 50; /* shelf edge, horizontal */
    }
    return L;
}

static double trace(const double P[3], const double d[3])
{
    static const double lo[3] = {-3, 0, -4}, hi[3] = {3, 2.7, 4};
    double tb = 1e30;
    int ax = -1, side = 0, i;
    for (i = 0; i < 3; i++) {
        if (d[i] > 1e-12) {
            double t = (hi[i] - P[i]) / d[i];
            if (t < tb) {
                tb = t;
                ax = i;
                side = 1;
            }
        } else if (d[i] < -1e-12) {
            double t = (lo[i] - P[i]) / d[i];
            if (t < tb) {
                tb = t;
                ax = i;
                side = 0;
            }
        }
    }
    {
        double X = P[0] + tb * d[0], Y = P[1] + tb * d[1], Z = P[2] + tb * d[2];
        if (ax == 1) {
            if (side) {
                return 210; /* ceiling */
            }
            return ((int)floor(X / 0.6) + (int)floor(Z / 0.6)) & 1 ? 95 : 118;
        }
        if (ax == 0) {
            return wall_luma(side ? Z : -Z, Y, side ? 0 : 2);
        }
        return wall_luma(side ? -X : X, Y, side ? 1 : 3);
    }
}

static uint64_t mix(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double gauss(uint64_t seed, uint64_t i)
{
    uint64_t h1 = mix(seed * 0x100000001B3ull ^ (2 * i)), h2 = mix(h1 ^ (2 * i + 1));
    double u1 = ((double)(h1 >> 11) + 0.5) / 9007199254740992.0;
    double u2 = (double)(h2 >> 11) / 9007199254740992.0;
    return sqrt(-2 * dm_log(u1)) * dm_cos(2 * PI * u2);
}

int scene3d_render(const scene3d_opts_t *o, uint8_t *img, size_t stride)
{
    double R[3][3], f;
    static const double P[3] = {0.3, 1.55, 0.4};
    int r, c, ss = o->ss;
    double *buf;
    if (!img || o->width < 1 || o->height < 1 || o->width > 8192 || o->height > 8192 ||
        stride < (size_t)o->width || ss < 1 || ss > 8 || !(o->fov_h > 1 && o->fov_h < 170) ||
        !(o->noise >= 0)) {
        return -1;
    }
    buf = malloc((size_t)o->width * (size_t)o->height * sizeof *buf);
    if (!buf) {
        return -1;
    }
    rot(o, R);
    f = o->width / 2.0 / dm_tan(o->fov_h * PI / 360);
    for (r = 0; r < o->height; r++) {
        for (c = 0; c < o->width; c++) {
            double sum = 0;
            int i, j;
            for (j = 0; j < ss; j++) {
                for (i = 0; i < ss; i++) {
                    double xc = (c + (i + 0.5) / ss - o->width / 2.0) / f;
                    double yc = (r + (j + 0.5) / ss - o->height / 2.0) / f;
                    if (o->kind == SCENE3D_HSTRIPES) {
                        double a = o->roll * PI / 180;
                        double yr = (-xc * dm_sin(a) + yc * dm_cos(a)) * f;
                        sum += 128 + 60 * dm_sin(2 * PI * yr / 24);
                    } else {
                        double h[3] = {xc, -yc, -1}, d[3];
                        int k;
                        for (k = 0; k < 3; k++) {
                            d[k] = R[k][0] * h[0] + R[k][1] * h[1] + R[k][2] * h[2];
                        }
                        sum += trace(P, d);
                    }
                }
            }
            img[(size_t)r * stride + (size_t)c] = 0;
            buf[(size_t)r * (size_t)o->width + (size_t)c] = sum / (ss * ss);
        }
    }
    for (r = 0; r < o->height; r++) {
        for (c = 0; c < o->width; c++) {
            double v = 0;
            int i, j;
            if (o->blur) { /* lens blur (1 4 6 4 1)^2 / 256, edges clamped */
                static const double w[5] = {1, 4, 6, 4, 1};
                for (j = -2; j <= 2; j++) {
                    int rr = r + j < 0 ? 0 : (r + j >= o->height ? o->height - 1 : r + j);
                    for (i = -2; i <= 2; i++) {
                        int cc = c + i < 0 ? 0 : (c + i >= o->width ? o->width - 1 : c + i);
                        v += w[j + 2] * w[i + 2] * buf[(size_t)rr * (size_t)o->width + (size_t)cc];
                    }
                }
                v /= 256;
            } else {
                v = buf[(size_t)r * (size_t)o->width + (size_t)c];
            }
            if (o->noise > 0) {
                v += o->noise * gauss(o->seed, (uint64_t)r * (uint64_t)o->width + (uint64_t)c);
            }
            v = floor(v + 0.5);
            img[(size_t)r * stride + (size_t)c] = (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    }
    free(buf);
    return 0;
}
