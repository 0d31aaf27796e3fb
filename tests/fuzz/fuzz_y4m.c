/*
 * Fuzz target: the YUV4MPEG2 reader (host_sim/y4m.[ch]).
 *
 * Input layout: byte 0 picks the open options (defaults, a small max_w /
 * max_h from byte 1, or invalid limits) and the error buffer size; byte 2
 * how many rows of each frame to read (all, none, or a fraction, so that
 * y4m_next_frame skips the rest) and whether to try the misuse calls; the
 * rest is the stream, read through a real path.
 *
 * Invariants: y4m_open fails exactly for invalid options or a bad header,
 * with a message; after a successful open the header fields are within
 * the documented limits and frame_bytes follows the chroma layout; rows
 * are copied into a buffer of exactly `width` bytes (ASan catches any
 * overrun); frame numbers count up from 0; a clean end stays 0, an error
 * stays -1, misuse calls fail without stopping the reader; messages are
 * non-empty and NUL-terminated in their buffers; no leak, no UB.
 */
#include "../../host_sim/io/y4m.h"
#include "fuzz_util.h"

static const size_t errlens[4] = {2, 12, 80, 256};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in_t in = {data, size};
    y4m_opts_t o;
    y4m_t v;
    char err[256 + FZ_CANARY];
    uint8_t b0 = fz_u8(&in), b1 = fz_u8(&in), b2 = fz_u8(&in);
    size_t errlen = errlens[b0 & 3u];
    int bad_opt = 0, rc, y, want_rows, misuse = (b2 & 0x80u) != 0;
    long frames = 0;
    uint8_t *row;

    y4m_opts_default(&o);
    switch ((b0 >> 2) & 3u) {
    case 1: /* small limits, so the size check is reachable */
        o.max_w = 1 + (b1 & 0x0Fu) * 4;
        o.max_h = 1 + (b1 >> 4) * 4;
        break;
    case 2: /* invalid */
        if (b1 & 1u) {
            o.max_w = 0;
        } else {
            o.max_h = Y4M_LIMIT_DIM + 1 + (b1 >> 1);
        }
        bad_opt = 1;
        break;
    case 3:
        o.max_w = o.max_h = Y4M_LIMIT_DIM;
        break;
    default:
        break;
    }
    if ((b0 & 0x10u) && !bad_opt) { /* NULL options: the defaults */
        y4m_opts_default(&o);
    }
    fz_err_prepare(err, errlen);
    if (y4m_open(&v, fz_file(in.p, in.n), (b0 & 0x10u) && !bad_opt ? NULL : &o, err,
                 errlen) != 0) {
        fz_check_err(err, errlen, "y4m_open");
        y4m_close(&v);
        return 0;
    }
    FZ_ASSERT(!bad_opt, "invalid options accepted");
    FZ_ASSERT(v.width >= 1 && v.width <= o.max_w && v.height >= 1 && v.height <= o.max_h,
              "size %d x %d, max %d x %d", v.width, v.height, o.max_w, o.max_h);
    FZ_ASSERT(v.fps_num > 0 && v.fps_den > 0, "fps %d:%d", v.fps_num, v.fps_den);
    FZ_ASSERT(v.aspect_num >= 0 && v.aspect_den >= 0, "aspect");
    FZ_ASSERT(v.frame == -1 && y4m_frame_count(&v) == 0, "frame before the first");
    {
        size_t cw = 0, ch = 0;
        switch (v.chroma) {
        case Y4M_C_MONO: break;
        case Y4M_C_420: cw = ((size_t)v.width + 1) / 2; ch = ((size_t)v.height + 1) / 2; break;
        case Y4M_C_422: cw = ((size_t)v.width + 1) / 2; ch = (size_t)v.height; break;
        case Y4M_C_444: cw = (size_t)v.width; ch = (size_t)v.height; break;
        default: FZ_ASSERT(0, "chroma %d", (int)v.chroma);
        }
        FZ_ASSERT((size_t)v.chroma_w == cw && (size_t)v.chroma_h == ch, "chroma plane size");
        FZ_ASSERT(v.frame_bytes == (size_t)v.width * (size_t)v.height + 2 * cw * ch,
                  "frame_bytes %zu", v.frame_bytes);
        FZ_ASSERT(memchr(v.chroma_tag, '\0', sizeof v.chroma_tag) != NULL, "chroma tag");
        FZ_ASSERT(strchr("ptbm?", v.interlace) != NULL && v.interlace != '\0', "interlace");
    }
    row = malloc((size_t)v.width);
    FZ_ASSERT(row != NULL, "malloc");
    if (misuse) {
        fz_err_prepare(err, errlen);
        FZ_ASSERT(y4m_read_row(&v, row, err, errlen) == -1, "row before a frame");
        fz_check_err(err, errlen, "y4m_read_row before a frame");
    }
    switch (b2 & 3u) {
    case 0: want_rows = v.height; break;
    case 1: want_rows = 0; break;
    case 2: want_rows = v.height / 2; break;
    default: want_rows = (b2 >> 2) % (v.height + 1); break;
    }
    for (;;) {
        fz_err_prepare(err, errlen);
        rc = y4m_next_frame(&v, err, errlen);
        if (rc != 1) {
            break;
        }
        FZ_ASSERT(v.frame == frames, "frame %ld, want %ld", v.frame, frames);
        frames++;
        for (y = 0; y < want_rows; y++) {
            fz_err_prepare(err, errlen);
            if (y4m_read_row(&v, row, err, errlen) != 0) {
                fz_check_err(err, errlen, "y4m_read_row");
                break;
            }
        }
        if (y < want_rows) {
            fz_err_prepare(err, errlen);
            rc = y4m_next_frame(&v, err, errlen);
            FZ_ASSERT(rc == -1, "next frame after a row error: %d", rc);
            break;
        }
        if (misuse && y == v.height) { /* one row too many: fails, reader goes on */
            fz_err_prepare(err, errlen);
            FZ_ASSERT(y4m_read_row(&v, row, err, errlen) == -1, "row past the last");
            fz_check_err(err, errlen, "y4m_read_row past the last row");
        }
    }
    FZ_ASSERT(rc == 0 || rc == -1, "y4m_next_frame returned %d", rc);
    if (rc < 0) {
        fz_check_err(err, errlen, "y4m_next_frame");
    } else {
        FZ_ASSERT(y4m_frame_count(&v) == frames, "frame count %ld, read %ld",
                  y4m_frame_count(&v), frames);
    }
    fz_err_prepare(err, errlen);
    FZ_ASSERT(y4m_next_frame(&v, err, errlen) == rc, "state not sticky after %d", rc);
    if (rc < 0) {
        fz_check_err(err, errlen, "y4m_next_frame after an error");
    }
    free(row);
    y4m_close(&v);
    y4m_close(&v);
    return 0;
}
