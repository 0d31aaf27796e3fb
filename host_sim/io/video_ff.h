/*
 * Video reader through FFmpeg's libraries (host only): any container and
 * codec libavformat/libavcodec read, or an image sequence with one time
 * stamp per image; streams the luma plane row by row into a caller buffer,
 * like y4m.h (docs/interfaces.md section 3, docs/msisim.md "Video").
 *
 * Luma: the decoder's first plane when its pixel format is planar YUV,
 * semi-planar YUV (NV12/NV21) or gray, 8 bits per sample, taken as stored
 * (so a losslessly coded Y4M's luma comes back byte for byte); any other
 * format (RGB, palette, 16-bit ...) is converted to GRAY8 with libswscale.
 *
 * Times: each frame's presentation time, best_effort_timestamp in the
 * stream's time base, so variable frame rates come out right. t is
 * relative to frame 0 (frame 0 at 0); t_first is frame 0's time as the
 * input states it (the stream's first time stamp, or for a list the first
 * image's stamp), and t_first_epoch says whether that is seconds since the
 * Unix epoch (a list's nanosecond stamps of 1e18-class, as in VIO data
 * sets and phone exports). Times must increase from frame to frame.
 * A container's creation_time tag is kept too (has_creation, below).
 * video_ff_open(v, "-", ...) reads standard input through its FILE (a
 * byte put back with ungetc is read first); the stream cannot seek, so an
 * MP4 needs its index first (+faststart).
 *
 * Image lists (video_ff_open_list), told apart by their lines:
 *   EuRoC cam0/data.csv:  "#timestamp [ns],filename" then "<ns>,<file>"
 *                         lines; the images are in data/ beside the list
 *   times.txt:            "<ns> <s>" lines (or "<ns>" alone); the images
 *                         are images/<ns>.png (or .jpg) beside the list
 * Lines starting with '#' and blank lines are skipped. Each image is
 * decoded through libavformat/libavcodec (image2 demuxer, png/mjpeg/...
 * decoders); all must have frame 0's size. Every listed image must exist
 * when the list is opened.
 *
 * Typical use:
 *
 *     video_ff_t v;
 *     uint8_t row[VIDEO_FF_DEFAULT_MAX_W];
 *     char err[512];
 *     int rc, y;
 *     if (video_ff_open(&v, "ride.mp4", NULL, err, sizeof err) != 0) { fail }
 *     while ((rc = video_ff_next_frame(&v, err, sizeof err)) == 1) {
 *         double t = v.t;                    frame v.frame, s after frame 0
 *         for (y = 0; y < v.height; y++) {
 *             if (video_ff_read_row(&v, row, err, sizeof err) != 0) { fail }
 *             use row[0 .. v.width - 1]
 *         }
 *     }
 *     video_ff_close(&v);
 *     if (rc < 0) { fail: err says "ride.mp4: frame 12: ..." }
 *
 * Messages are one line naming the file (for a list, the image) and, once
 * frames are being read, the 0-based frame. The FFmpeg state is on the
 * heap behind a private pointer; video_ff_close() frees all of it.
 */
#ifndef HOST_SIM_VIDEO_FF_H
#define HOST_SIM_VIDEO_FF_H

#include <stddef.h>
#include <stdint.h>

#define VIDEO_FF_NAME_MAX 256
#define VIDEO_FF_DEFAULT_MAX_W 4096
#define VIDEO_FF_DEFAULT_MAX_H 4096

typedef struct {
    int max_w, max_h; /* largest accepted frame; 1 .. 16384 each */
} video_ff_opts_t;

struct video_ff_priv;

typedef struct video_ff {
    int width, height;     /* frame 0's size; every frame must have it */
    long frame;            /* 0-based index of the current frame, -1 before */
    long count;            /* frames in a list (0 for a container) */
    int64_t t_ns;          /* current frame's time after frame 0, ns */
    double t;              /* the same in s */
    double t_first;        /* frame 0's time as the input states it, s */
    int t_first_epoch;     /* 1: t_first is seconds since the Unix epoch */
    /* A container's "creation_time" tag (format, else video stream
     * metadata), when it reads as UTC "YYYY-MM-DD[T ]HH:MM:SS[.frac][Z]"
     * after 2001-09-09: the moment of the timeline's 0, so frame i was at
     * creation_s + t_first + t. MP4 (mvhd) holds whole seconds, Matroska
     * microseconds. */
    int has_creation;
    double creation_s;     /* s since the Unix epoch, UTC */
    char creation[40];     /* the tag as written, for the summary */
    char format[32];       /* "mov,mp4,...: h264", "list: png", for messages */
    char name[VIDEO_FF_NAME_MAX]; /* path, for messages */
    struct video_ff_priv *p; /* private; NULL when closed */
} video_ff_t;

void video_ff_opts_default(video_ff_opts_t *o);

/* "YYYY-MM-DD[T ]HH:MM:SS[.frac][Z]" (UTC) to s since the Unix epoch: 0,
 * or -1 when s is not in that form (a zone offset included). */
int video_ff_parse_utc(const char *s, double *t);

/*
 * Open a video file (any container FFmpeg reads) and its best video
 * stream, and decode frame 0 to learn the size (it is still returned by
 * the first video_ff_next_frame()). o may be NULL. 0, or -1 with err, e.g.
 *   "FILE: cannot open: No such file or directory"
 *   "FILE: not a video FFmpeg can read: Invalid data found when processing input"
 *   "FILE: no video stream"
 *   "FILE: frame 0: cannot decode: ..."
 *   "FILE: no frames"
 *   "FILE: 8000 x 600 exceeds the maximum 1280 x 720"
 * Nothing is left open on failure (closing v is harmless).
 */
int video_ff_open(video_ff_t *v, const char *path, const video_ff_opts_t *o, char *err,
                  size_t errlen);

/* Open an image list (see above) and decode its first image. 0 or -1:
 *   "LIST: cannot open: ..."   "LIST:7: bad time stamp \"x\" (need integer ns)"
 *   "LIST:7: time stamp 33 ns is not after the previous line's 40 ns"
 *   "LIST: no images listed"   "LIST:7: IMAGE: cannot open: No such file ..." */
int video_ff_open_list(video_ff_t *v, const char *list, const video_ff_opts_t *o, char *err,
                       size_t errlen);

/* Start the next frame (rows of the previous one may be left unread):
 * 1 with v->frame, v->t, v->t_ns set; 0 at the end; -1 with err, e.g.
 *   "FILE: frame 3: cannot decode: Invalid data found when processing input"
 *   "FILE: frame 3: size changed from 160 x 64 to 320 x 240"
 *   "FILE: frame 3: time 0.100 s is not after frame 2's 0.100 s"
 * After 0 or -1 every call returns the same. */
int video_ff_next_frame(video_ff_t *v, char *err, size_t errlen);

/* Copy the next luma row (v->width bytes) of the current frame. 0 or -1
 * ("FILE: frame 3: no row left (all 64 read)", "FILE: no frame started"). */
int video_ff_read_row(video_ff_t *v, uint8_t *row, char *err, size_t errlen);

/* Free everything. Safe twice and after a failed open. */
void video_ff_close(video_ff_t *v);

#endif
