/*
 * host_sim/io/video_ff without FFmpeg, for tests/test_valgrind.sh only:
 * Debian 12's libavcodec pulls in libhwy, whose load-time constructor
 * executes an instruction valgrind 3.19 does not know (SIGILL before
 * main), so msisim is checked under valgrind as build/host/tests/msisim_vg,
 * linked with this file: Y4M and IMU paths as in msisim, every FFmpeg
 * input refused. The FFmpeg reader itself runs under ASan+UBSan
 * (build/asan/tests/test_video_ff, tests/test_asan_tools.sh).
 */
#include "../host_sim/io/video_ff.h"
#include "../host_sim/io/errmsg.h"

#include <stdio.h>
#include <string.h>

void video_ff_opts_default(video_ff_opts_t *o)
{
    o->max_w = VIDEO_FF_DEFAULT_MAX_W;
    o->max_h = VIDEO_FF_DEFAULT_MAX_H;
}

static int none(video_ff_t *v, const char *path, const video_ff_opts_t *o, char *err,
                size_t errlen)
{
    (void)o;
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", path);
    errmsg_set(err, errlen, "%s: this build reads YUV4MPEG2 only (no FFmpeg)", path);
    return -1;
}

int video_ff_open(video_ff_t *v, const char *path, const video_ff_opts_t *o, char *err,
                  size_t errlen)
{
    return none(v, path, o, err, errlen);
}

int video_ff_open_list(video_ff_t *v, const char *list, const video_ff_opts_t *o, char *err,
                       size_t errlen)
{
    return none(v, list, o, err, errlen);
}

int video_ff_next_frame(video_ff_t *v, char *err, size_t errlen)
{
    errmsg_set(err, errlen, "%s: not open", v->name);
    return -1;
}

int video_ff_read_row(video_ff_t *v, uint8_t *row, char *err, size_t errlen)
{
    (void)row;
    errmsg_set(err, errlen, "%s: not open", v->name);
    return -1;
}

void video_ff_close(video_ff_t *v) { (void)v; }
