/* Video reader through FFmpeg's libraries; see video_ff.h. */
#include "video_ff.h"
#include "errmsg.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>

#define LIMIT_DIM 16384
#define LIST_LINE_MAX 4096
#define NS_EPOCH_MIN 1000000000000000000LL /* 2001-09-09 in ns since the epoch */
#define EPOCH_S_MIN 1e9 /* the same in s */

/* Days from 1970-01-01 to y-m-d (proleptic Gregorian; m 1..12). */
static long days_from_civil(long y, int m, int d)
{
    long era, yoe, doy, doe;
    y -= m <= 2;
    era = (y >= 0 ? y : y - 399) / 400;
    yoe = y - era * 400;
    doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + doe - 719468;
}

int video_ff_parse_utc(const char *s, double *t)
{
    int y, mo, d, h, mi, sec, n = 0;
    double frac = 0, scale = 0.1;
    if (sscanf(s, "%4d-%2d-%2d%*1[T ]%2d:%2d:%2d%n", &y, &mo, &d, &h, &mi, &sec, &n) != 6 ||
        n != 19 || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec > 60) {
        return -1;
    }
    s += n;
    if (*s == '.') {
        for (s++; *s >= '0' && *s <= '9'; s++) {
            frac += (*s - '0') * scale;
            scale *= 0.1;
        }
    }
    if (*s == 'Z') {
        s++;
    }
    if (*s) {
        return -1; /* a zone offset or anything else: not read */
    }
    *t = (double)days_from_civil(y, mo, d) * 86400.0 + h * 3600.0 + mi * 60.0 + sec + frac;
    return 0;
}

/* One opened input: a container, or one image of a list. */
typedef struct {
    AVFormatContext *fmt;
    AVCodecContext *dec;
    AVPacket *pkt;
    int idx;          /* the video stream */
    int flushing;     /* demuxer at its end, decoder being drained */
    AVRational tb;    /* the stream's time base */
    AVIOContext *io;  /* "-": our reader over stdin's FILE (else NULL) */
} ff_in_t;

struct video_ff_priv {
    ff_in_t in;
    int in_open;
    AVFrame *fr;
    int have_pre;     /* frame 0 decoded by open, not yet handed out */
    struct SwsContext *sws;
    uint8_t *gray;    /* GRAY8 conversion, when needed */
    int gray_ls;
    const uint8_t *luma;
    int luma_ls;
    int row;          /* next row of the current frame */
    int state;        /* 0 reading, 1 at end, 2 failed */
    int max_w, max_h;
    int64_t pts0;     /* container: frame 0's time stamp, stream time base */
    int64_t prev_ns;
    /* image list */
    int list;
    long n, cap;
    int64_t *ns;
    char **paths;
    char err[512];    /* the message repeated after a failure */
};

static void ff_msg(int averr, char *buf, size_t n)
{
    if (av_strerror(averr, buf, n) < 0) {
        snprintf(buf, n, "FFmpeg error %d", averr);
    }
}

/* "PREFIX: message" into err, kept for later calls; stops the reader. */
static int fail_at(video_ff_t *v, char *err, size_t errlen, const char *prefix,
                   const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (v->p) {
        errmsg_vprefix(v->p->err, sizeof v->p->err, prefix, fmt, ap);
        v->p->state = 2;
        errmsg_set(err, errlen, "%s", v->p->err);
    } else {
        errmsg_vprefix(err, errlen, prefix, fmt, ap);
    }
    va_end(ap);
    return -1;
}

/* "NAME: frame N" (for a list, "LIST: frame N: IMAGE") into where. */
static void frame_where(const video_ff_t *v, long i, char *where, size_t n)
{
    if (v->p->list && i >= 0 && i < v->p->n) {
        snprintf(where, n, "%s: frame %ld: %s", v->name, i, v->p->paths[i]);
    } else {
        snprintf(where, n, "%s: frame %ld", v->name, i);
    }
}

static void in_close(ff_in_t *in)
{
    av_packet_free(&in->pkt);
    avcodec_free_context(&in->dec);
    avformat_close_input(&in->fmt);
    if (in->io) { /* a custom context is the caller's to free */
        av_freep(&in->io->buffer);
        avio_context_free(&in->io);
    }
    memset(in, 0, sizeof *in);
}

/* Standard input through its FILE, not fd 0: bytes the caller already
 * looked at (camsrc's ungetc) are read first. */
static int read_stdin(void *opaque, uint8_t *buf, int size)
{
    size_t n = fread(buf, 1, (size_t)size, (FILE *)opaque);
    return n > 0 ? (int)n : AVERROR_EOF;
}

#define STDIN_BUF 65536

/* Open path's best video stream and its decoder. 0, or -1 with a message
 * (without the file name) in msg. */
static int in_open(ff_in_t *in, const char *path, char *msg, size_t n)
{
    const AVCodec *codec = NULL;
    AVStream *st;
    char e[256];
    int r;

    memset(in, 0, sizeof *in);
    if (!strcmp(path, "-")) { /* a stream on stdin: no seeking */
        uint8_t *buf = av_malloc(STDIN_BUF);
        in->fmt = avformat_alloc_context();
        in->io = buf ? avio_alloc_context(buf, STDIN_BUF, 0, stdin, read_stdin, NULL, NULL) : NULL;
        if (!in->fmt || !in->io) {
            if (!in->io) {
                av_free(buf);
            }
            avformat_free_context(in->fmt);
            in->fmt = NULL;
            in_close(in);
            snprintf(msg, n, "out of memory");
            return -1;
        }
        in->fmt->pb = in->io;
        path = "pipe:";
    }
    r = avformat_open_input(&in->fmt, path, NULL, NULL);
    if (r < 0) {
        ff_msg(r, e, sizeof e);
        if (r == AVERROR(ENOENT) || r == AVERROR(EACCES) || r == AVERROR(EISDIR)) {
            snprintf(msg, n, "cannot open: %s", e);
        } else {
            snprintf(msg, n, "not a video FFmpeg can read: %s", e);
        }
        in_close(in); /* the stdin reader */
        return -1;
    }
    r = avformat_find_stream_info(in->fmt, NULL);
    if (r < 0) {
        ff_msg(r, e, sizeof e);
        snprintf(msg, n, "not a video FFmpeg can read: %s", e);
        in_close(in);
        return -1;
    }
    r = av_find_best_stream(in->fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (r < 0 || !codec) {
        snprintf(msg, n, r == AVERROR_DECODER_NOT_FOUND ? "no decoder for its video stream"
                                                        : "no video stream");
        in_close(in);
        return -1;
    }
    in->idx = r;
    st = in->fmt->streams[r];
    in->tb = st->time_base;
    in->dec = avcodec_alloc_context3(codec);
    in->pkt = av_packet_alloc();
    if (!in->dec || !in->pkt) {
        snprintf(msg, n, "out of memory");
        in_close(in);
        return -1;
    }
    r = avcodec_parameters_to_context(in->dec, st->codecpar);
    if (r >= 0) {
        in->dec->thread_count = 1; /* frames in order, no threads to reap */
        r = avcodec_open2(in->dec, codec, NULL);
    }
    if (r < 0) {
        ff_msg(r, e, sizeof e);
        snprintf(msg, n, "cannot open the %s decoder: %s", codec->name, e);
        in_close(in);
        return -1;
    }
    return 0;
}

/* Decode the next frame into fr: 1, 0 at the end, -1 with *averr. */
static int in_decode(ff_in_t *in, AVFrame *fr, int *averr)
{
    for (;;) {
        int r = avcodec_receive_frame(in->dec, fr);
        if (r == 0) {
            return 1;
        }
        if (r == AVERROR_EOF) {
            return 0;
        }
        if (r != AVERROR(EAGAIN) || in->flushing) {
            *averr = r;
            return -1;
        }
        r = av_read_frame(in->fmt, in->pkt);
        if (r == AVERROR_EOF) {
            in->flushing = 1;
            r = avcodec_send_packet(in->dec, NULL);
            if (r < 0 && r != AVERROR_EOF) {
                *averr = r;
                return -1;
            }
            continue;
        }
        if (r < 0) {
            *averr = r;
            return -1;
        }
        if (in->pkt->stream_index != in->idx) {
            av_packet_unref(in->pkt);
            continue;
        }
        r = avcodec_send_packet(in->dec, in->pkt);
        av_packet_unref(in->pkt);
        if (r < 0) {
            *averr = r;
            return -1;
        }
    }
}

/* 8-bit luma in plane 0 with nothing else in that plane: planar and
 * semi-planar YUV, gray. */
static int luma_as_stored(int format)
{
    const AVPixFmtDescriptor *d = av_pix_fmt_desc_get((enum AVPixelFormat)format);
    int c;
    if (!d || (d->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_HWACCEL |
                           AV_PIX_FMT_FLAG_BITSTREAM | AV_PIX_FMT_FLAG_FLOAT))) {
        return 0;
    }
    if (d->comp[0].plane != 0 || d->comp[0].step != 1 || d->comp[0].depth != 8 ||
        d->comp[0].shift != 0 || d->comp[0].offset != 0) {
        return 0;
    }
    for (c = 1; c < d->nb_components; c++) {
        if (d->comp[c].plane == 0) {
            return 0;
        }
    }
    return 1;
}

/* Point p->luma at frame i's luma (converting when needed); frame 0 sets
 * the size. 0 or -1. */
static int set_luma(video_ff_t *v, long i, char *err, size_t errlen)
{
    struct video_ff_priv *p = v->p;
    AVFrame *fr = p->fr;
    char where[VIDEO_FF_NAME_MAX * 2 + 64];

    frame_where(v, i, where, sizeof where);
    if (i == 0) {
        if (fr->width < 1 || fr->height < 1) {
            return fail_at(v, err, errlen, where, "no picture size");
        }
        if (fr->width > p->max_w || fr->height > p->max_h) {
            return fail_at(v, err, errlen, v->name, "%d x %d exceeds the maximum %d x %d",
                           fr->width, fr->height, p->max_w, p->max_h);
        }
        v->width = fr->width;
        v->height = fr->height;
    } else if (fr->width != v->width || fr->height != v->height) {
        return fail_at(v, err, errlen, where, "size changed from %d x %d to %d x %d", v->width,
                       v->height, fr->width, fr->height);
    }
    if (luma_as_stored(fr->format)) {
        p->luma = fr->data[0];
        p->luma_ls = fr->linesize[0];
    } else {
        uint8_t *dst[4] = {NULL, NULL, NULL, NULL};
        int dls[4] = {0, 0, 0, 0};
        p->sws = sws_getCachedContext(p->sws, fr->width, fr->height, (enum AVPixelFormat)fr->format,
                                      v->width, v->height, AV_PIX_FMT_GRAY8,
                                      SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, NULL, NULL,
                                      NULL);
        if (!p->sws) {
            const char *nm = av_get_pix_fmt_name((enum AVPixelFormat)fr->format);
            return fail_at(v, err, errlen, where, "cannot convert pixel format %s to gray",
                           nm ? nm : "?");
        }
        if (!p->gray) {
            p->gray_ls = (v->width + 63) & ~63;
            p->gray = av_malloc((size_t)p->gray_ls * (size_t)v->height);
            if (!p->gray) {
                return fail_at(v, err, errlen, where, "out of memory");
            }
        }
        dst[0] = p->gray;
        dls[0] = p->gray_ls;
        sws_scale(p->sws, (const uint8_t *const *)fr->data, fr->linesize, 0, fr->height, dst,
                  dls);
        p->luma = p->gray;
        p->luma_ls = p->gray_ls;
    }
    return 0;
}

static int priv_new(video_ff_t *v, const char *path, const video_ff_opts_t *o, char *err,
                    size_t errlen)
{
    video_ff_opts_t d;
    memset(v, 0, sizeof *v);
    v->frame = -1;
    snprintf(v->name, sizeof v->name, "%s", strcmp(path, "-") ? path : "<stdin>");
    if (!o) {
        video_ff_opts_default(&d);
        o = &d;
    }
    if (o->max_w < 1 || o->max_h < 1 || o->max_w > LIMIT_DIM || o->max_h > LIMIT_DIM) {
        return fail_at(v, err, errlen, v->name,
                       "invalid options: max_w and max_h must be 1 .. %d, not %d x %d",
                       LIMIT_DIM, o->max_w, o->max_h);
    }
    av_log_set_level(AV_LOG_QUIET); /* our own one-line messages only */
    v->p = calloc(1, sizeof *v->p);
    if (v->p) {
        v->p->fr = av_frame_alloc();
    }
    if (!v->p || !v->p->fr) {
        fail_at(v, err, errlen, v->name, "out of memory");
        video_ff_close(v);
        return -1;
    }
    v->p->max_w = o->max_w;
    v->p->max_h = o->max_h;
    return 0;
}

void video_ff_opts_default(video_ff_opts_t *o)
{
    o->max_w = VIDEO_FF_DEFAULT_MAX_W;
    o->max_h = VIDEO_FF_DEFAULT_MAX_H;
}

/* Container: the next frame's time stamp, or -1 with err. */
static int frame_pts(video_ff_t *v, long i, int64_t *pts, char *err, size_t errlen)
{
    AVFrame *fr = v->p->fr;
    char where[VIDEO_FF_NAME_MAX + 32];
    *pts = fr->best_effort_timestamp;
    if (*pts == AV_NOPTS_VALUE) {
        *pts = fr->pts;
    }
    if (*pts == AV_NOPTS_VALUE) {
        frame_where(v, i, where, sizeof where);
        return fail_at(v, err, errlen, where, "no presentation time stamp (remux the video "
                       "into a container that keeps them, e.g. MKV or MP4)");
    }
    return 0;
}

int video_ff_open(video_ff_t *v, const char *path, const video_ff_opts_t *o, char *err,
                  size_t errlen)
{
    /* a pipe cannot seek back to an index at the end (a plain MP4's moov) */
    const char *hint = strcmp(path, "-") ? "" : " (standard input cannot seek: an MP4 needs "
                                                 "its index first, ffmpeg -movflags +faststart "
                                                 "or -f matroska/mpegts, or give the file)";
    struct video_ff_priv *p;
    char msg[512];
    int r, averr = 0;

    if (priv_new(v, path, o, err, errlen) != 0) {
        return -1;
    }
    p = v->p;
    if (in_open(&p->in, path, msg, sizeof msg) != 0) {
        fail_at(v, err, errlen, v->name, "%s%s", msg, hint);
        video_ff_close(v);
        return -1;
    }
    p->in_open = 1;
    snprintf(v->format, sizeof v->format, "%s: %s", p->in.fmt->iformat->name,
             p->in.dec->codec->name);
    r = in_decode(&p->in, p->fr, &averr);
    if (r <= 0) {
        if (r == 0) {
            fail_at(v, err, errlen, v->name, "no frames%s", hint);
        } else {
            ff_msg(averr, msg, sizeof msg);
            fail_at(v, err, errlen, v->name, "frame 0: cannot decode: %s%s", msg, hint);
        }
        video_ff_close(v);
        return -1;
    }
    if (frame_pts(v, 0, &p->pts0, err, errlen) != 0 || set_luma(v, 0, err, errlen) != 0) {
        video_ff_close(v);
        return -1;
    }
    p->have_pre = 1;
    v->t_first = (double)p->pts0 * av_q2d(p->in.tb);
    {
        const AVDictionaryEntry *e = av_dict_get(p->in.fmt->metadata, "creation_time", NULL, 0);
        if (!e) {
            e = av_dict_get(p->in.fmt->streams[p->in.idx]->metadata, "creation_time", NULL, 0);
        }
        if (e && video_ff_parse_utc(e->value, &v->creation_s) == 0 &&
            v->creation_s >= EPOCH_S_MIN) {
            v->has_creation = 1;
            snprintf(v->creation, sizeof v->creation, "%s", e->value);
        }
    }
    return 0;
}

/* Decode image i of the list into p->fr. 0 or -1. */
static int list_decode(video_ff_t *v, long i, char *err, size_t errlen)
{
    struct video_ff_priv *p = v->p;
    char msg[512], where[VIDEO_FF_NAME_MAX * 2 + 64];
    int r, averr = 0;

    frame_where(v, i, where, sizeof where);
    if (in_open(&p->in, p->paths[i], msg, sizeof msg) != 0) {
        return fail_at(v, err, errlen, where, "%s", msg);
    }
    av_frame_unref(p->fr);
    r = in_decode(&p->in, p->fr, &averr);
    if (i == 0) {
        snprintf(v->format, sizeof v->format, "list: %s", p->in.dec->codec->name);
    }
    in_close(&p->in);
    if (r <= 0) {
        if (r == 0) {
            return fail_at(v, err, errlen, where, "no picture in it");
        }
        ff_msg(averr, msg, sizeof msg);
        return fail_at(v, err, errlen, where, "cannot decode: %s", msg);
    }
    return set_luma(v, i, err, errlen);
}

/* Strip trailing CR, LF, spaces and tabs. */
static void rstrip(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t')) {
        s[--n] = '\0';
    }
}

static int parse_ns(const char *s, int64_t *out)
{
    int64_t x = 0;
    if (!*s) {
        return -1;
    }
    for (; *s; s++) {
        if (*s < '0' || *s > '9' || x > (INT64_MAX - 9) / 10) {
            return -1;
        }
        x = x * 10 + (*s - '0');
    }
    *out = x;
    return 0;
}

/* Append (ns, path) to the list. 0 or -1 (out of memory). */
static int list_add(struct video_ff_priv *p, int64_t ns, const char *path)
{
    char *s;
    if (p->n == p->cap) {
        long cap = p->cap ? p->cap * 2 : 256;
        int64_t *a = realloc(p->ns, (size_t)cap * sizeof *a);
        char **b;
        if (!a) {
            return -1;
        }
        p->ns = a;
        b = realloc(p->paths, (size_t)cap * sizeof *b);
        if (!b) {
            return -1;
        }
        p->paths = b;
        p->cap = cap;
    }
    s = malloc(strlen(path) + 1);
    if (!s) {
        return -1;
    }
    strcpy(s, path);
    p->ns[p->n] = ns;
    p->paths[p->n++] = s;
    return 0;
}

/* Read the list file into p->ns / p->paths. 0 or -1. */
static int list_read(video_ff_t *v, FILE *fp, const char *dir, char *err, size_t errlen)
{
    struct video_ff_priv *p = v->p;
    char line[LIST_LINE_MAX], where[VIDEO_FF_NAME_MAX + 32];
    char path[LIST_LINE_MAX + VIDEO_FF_NAME_MAX + 32];
    long ln = 0;

    while (fgets(line, sizeof line, fp)) {
        char *a = line, *b, *comma;
        int64_t ns;
        ln++;
        snprintf(where, sizeof where, "%s:%ld", v->name, ln);
        if (!strchr(line, '\n') && !feof(fp)) {
            return fail_at(v, err, errlen, where, "line longer than %d bytes", LIST_LINE_MAX - 2);
        }
        rstrip(line);
        while (*a == ' ' || *a == '\t') {
            a++;
        }
        if (*a == '\0' || *a == '#') {
            continue;
        }
        comma = strchr(a, ',');
        if (comma) { /* EuRoC: ns,filename; images in data/ */
            *comma = '\0';
            b = comma + 1;
            rstrip(a);
            while (*b == ' ' || *b == '\t') {
                b++;
            }
            if (!*b) {
                return fail_at(v, err, errlen, where, "no file name after the time stamp");
            }
        } else { /* times.txt: ns [s]; images/<ns>.png or .jpg */
            b = a + strcspn(a, " \t");
            if (*b) {
                *b = '\0';
            }
            b = NULL;
        }
        if (parse_ns(a, &ns) != 0) {
            return fail_at(v, err, errlen, where, "bad time stamp \"%.40s\" (need integer ns)", a);
        }
        if (p->n > 0 && ns <= p->ns[p->n - 1]) {
            return fail_at(v, err, errlen, where,
                           "time stamp %lld ns is not after the previous image's %lld ns",
                           (long long)ns, (long long)p->ns[p->n - 1]);
        }
        if (b) {
            snprintf(path, sizeof path, "%s/data/%s", dir, b);
        } else {
            snprintf(path, sizeof path, "%s/images/%s.png", dir, a);
            if (access(path, F_OK) != 0) {
                snprintf(path, sizeof path, "%s/images/%s.jpg", dir, a);
                if (access(path, F_OK) != 0) {
                    snprintf(path, sizeof path, "%s/images/%s.png (or .jpg)", dir, a);
                }
            }
        }
        if (access(path, R_OK) != 0) {
            return fail_at(v, err, errlen, where, "%s: cannot open: %s", path, strerror(errno));
        }
        if (list_add(p, ns, path) != 0) {
            return fail_at(v, err, errlen, v->name, "out of memory");
        }
    }
    if (ferror(fp)) {
        return fail_at(v, err, errlen, v->name, "read error: %s", strerror(errno));
    }
    if (p->n == 0) {
        return fail_at(v, err, errlen, v->name, "no images listed");
    }
    return 0;
}

int video_ff_open_list(video_ff_t *v, const char *list, const video_ff_opts_t *o, char *err,
                       size_t errlen)
{
    char dir[VIDEO_FF_NAME_MAX];
    const char *slash;
    FILE *fp;
    int rc;

    if (priv_new(v, list, o, err, errlen) != 0) {
        return -1;
    }
    v->p->list = 1;
    slash = strrchr(list, '/');
    if (slash) {
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - list), list);
        if (!dir[0]) {
            strcpy(dir, "/");
        }
    } else {
        strcpy(dir, ".");
    }
    fp = fopen(list, "r");
    if (!fp) {
        fail_at(v, err, errlen, v->name, "cannot open: %s", strerror(errno));
        video_ff_close(v);
        return -1;
    }
    rc = list_read(v, fp, dir, err, errlen);
    fclose(fp);
    if (rc != 0 || list_decode(v, 0, err, errlen) != 0) {
        video_ff_close(v);
        return -1;
    }
    v->count = v->p->n;
    v->p->have_pre = 1;
    v->t_first = (double)v->p->ns[0] * 1e-9;
    v->t_first_epoch = v->p->ns[0] >= NS_EPOCH_MIN;
    return 0;
}

int video_ff_next_frame(video_ff_t *v, char *err, size_t errlen)
{
    struct video_ff_priv *p = v->p;
    long i;
    int64_t ns;

    if (!p) {
        return fail_at(v, err, errlen, v->name, "not open");
    }
    if (p->state == 2) {
        errmsg_set(err, errlen, "%s", p->err);
        return -1;
    }
    if (p->state == 1) {
        return 0;
    }
    i = v->frame + 1;
    if (p->have_pre) {
        p->have_pre = 0;
    } else if (p->list) {
        if (i >= p->n) {
            p->state = 1;
            return 0;
        }
        if (list_decode(v, i, err, errlen) != 0) {
            return -1;
        }
    } else {
        char msg[256], where[VIDEO_FF_NAME_MAX + 32];
        int averr = 0, r = in_decode(&p->in, p->fr, &averr);
        if (r == 0) {
            p->state = 1;
            return 0;
        }
        if (r < 0) {
            ff_msg(averr, msg, sizeof msg);
            frame_where(v, i, where, sizeof where);
            return fail_at(v, err, errlen, where, "cannot decode: %s", msg);
        }
        if (set_luma(v, i, err, errlen) != 0) {
            return -1;
        }
    }
    if (p->list) {
        ns = p->ns[i] - p->ns[0];
    } else {
        int64_t pts;
        if (frame_pts(v, i, &pts, err, errlen) != 0) {
            return -1;
        }
        ns = av_rescale_q(pts - p->pts0, p->in.tb, (AVRational){1, 1000000000});
    }
    if (i > 0 && ns <= p->prev_ns) {
        char where[VIDEO_FF_NAME_MAX * 2 + 64];
        frame_where(v, i, where, sizeof where);
        return fail_at(v, err, errlen, where, "time %.6f s is not after frame %ld's %.6f s",
                       (double)ns * 1e-9, i - 1, (double)p->prev_ns * 1e-9);
    }
    p->prev_ns = ns;
    v->frame = i;
    v->t_ns = ns;
    v->t = (double)ns * 1e-9;
    p->row = 0;
    return 1;
}

int video_ff_read_row(video_ff_t *v, uint8_t *row, char *err, size_t errlen)
{
    struct video_ff_priv *p = v->p;
    if (!p || v->frame < 0 || p->state != 0 || !p->luma) {
        errmsg_set(err, errlen, "%s: no frame started (call video_ff_next_frame first)", v->name);
        return -1;
    }
    if (p->row >= v->height) {
        errmsg_set(err, errlen, "%s: frame %ld: no row left (all %d read)", v->name, v->frame,
                   v->height);
        return -1;
    }
    memcpy(row, p->luma + (size_t)p->row * (size_t)p->luma_ls, (size_t)v->width);
    p->row++;
    return 0;
}

void video_ff_close(video_ff_t *v)
{
    struct video_ff_priv *p = v->p;
    long i;
    if (!p) {
        return;
    }
    if (p->in.fmt || p->in.dec || p->in.pkt) {
        in_close(&p->in);
    }
    av_frame_free(&p->fr);
    sws_freeContext(p->sws);
    av_free(p->gray);
    for (i = 0; i < p->n; i++) {
        free(p->paths[i]);
    }
    free(p->paths);
    free(p->ns);
    free(p);
    v->p = NULL;
}
