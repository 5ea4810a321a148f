/* media.h — video files in the engine: frame-exact reading of a video file
 * or an image sequence, a thread-safe frame cache with read-ahead for the
 * digitiser, the audio track as mono samples (camera sync), and a writer
 * (encoder) for the virtual lab's demo videos.
 *
 * This is the only part of core that links FFmpeg (libavformat, libavcodec,
 * libswscale, libswresample, libavutil): link `media_dep` (library
 * armdyn-media) to use it; core_dep alone does not provide these symbols.
 *
 * Frames are numbered 0 … n_frames − 1 in presentation order. Opening a
 * file reads all its video packets once (timestamps, key frames) so that the
 * count is exact and frame N is always the same picture, whatever was read
 * before: a read seeks to the key frame at or before N, flushes the decoder,
 * decodes forward and checks the timestamp of every picture it returns
 * against the index. B-frames, edit lists (pictures before the edit are
 * decoded but never numbered) and a first timestamp ≠ 0 are handled.
 *
 * Pixel convention (image.h, image_rgb.h): pixels as stored in the file —
 * the rotation tag is reported, not applied —, origin at the top-left
 * corner, u right, v down, u = 0.5 the centre of the first pixel column.
 *
 * Errors: every function returns an AdStatus; the optional AdError names
 * the file, the frame (err->frame, 0-based) when there is one, and the
 * reason. AD_ERR_IO: cannot open/read/write; AD_ERR_PARSE: not a video,
 * truncated, no video stream, unsupported codec, a frame that does not
 * decode; AD_ERR_RANGE: frame index outside 0 … n_frames − 1;
 * AD_ERR_BAD_INPUT: a bad argument; AD_ERR_NOMEM.
 *
 * Threads: an AdVideo (and an AdVideoWriter) is used by one thread at a
 * time. AdFrameCache is thread-safe: any thread may call its functions; it
 * decodes ahead in its own worker thread (pthreads). Libav's log output is
 * silenced (core never prints); reasons come back in AdError.
 */
#ifndef ARMDYN_MEDIA_H
#define ARMDYN_MEDIA_H

#include "armdyn/image.h"
#include "armdyn/image_rgb.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- reading */

typedef struct AdVideo AdVideo;

#define AD_VIDEO_CODEC_NAME_SIZE 32

typedef struct {
  long n_frames;          /* pictures in presentation order, ≥ 1 */
  double rate_hz;         /* frames per second: the mean over the file (the
                             container's exact rate when they agree; image
                             sequence: the rate given at open) */
  int width, height;      /* px, as stored (before any rotation) */
  char codec[AD_VIDEO_CODEC_NAME_SIZE]; /* libav codec name: "h264", "mjpeg", "png" … */
  double duration_s;      /* s, first picture's start to last picture's end */
  double start_time_s;    /* s, presentation time of frame 0 in the file's clock */
  int rotation_deg;       /* 0, 90, 180 or 270: clockwise turn that shows the
                             picture upright (the display-matrix tag); not applied */
  int has_audio;          /* 1 when the file has a decodable audio stream */
  int audio_rate_hz;      /* sample rate of that stream, 0 without audio */
  int variable_rate;      /* 1 when frame intervals differ by more than 1 % (and
                             are not whole multiples of one interval: gaps) */
  int is_sequence;        /* 1 for an image sequence */
  long n_missing;         /* frames a constant-rate file's timestamps call for but
                             that it lacks (dropped when filming, or damaged): they
                             keep their numbers, reading one is an error */
} AdVideoInfo;

typedef struct {
  /* Frame rate given to an image sequence (it has none of its own), Hz. */
  double sequence_rate_hz;
  /* Decoder threads: 0 lets libav choose, 1 decodes in the caller's thread. */
  int decoder_threads;
} AdVideoOptions;

/* sequence_rate_hz = 25, decoder_threads = 0. */
AdVideoOptions ad_video_default_options(void);

/* Opens `path`:
 *  - a video file (any container and codec libav reads: MP4, MOV, MKV,
 *    AVI, …);
 *  - a folder of numbered images (PNG, JPEG, PPM, PGM, BMP, TIFF): the files
 *    whose name ends in a number before the extension, in numeric order;
 *  - a printf pattern with one integer conversion, e.g. "frames/img%04d.png":
 *    consecutive numbers starting at the first that exists among 0 … 9999.
 * `opt` NULL means ad_video_default_options(). Reads the whole packet index
 * (one pass over the file, no decoding) and decodes frame 0 to prove the
 * stream decodes. On success *out is owned by the caller (ad_video_free). */
AdStatus ad_video_open(const char *path, const AdVideoOptions *opt, AdVideo **out,
                       AdError *err);
void ad_video_free(AdVideo *v);  /* NULL accepted */

/* The metadata; valid while v is open. */
const AdVideoInfo *ad_video_info(const AdVideo *v);
/* The path given at open. */
const char *ad_video_path(const AdVideo *v);

/* Presentation time of frame `index` relative to frame 0, s (frame 0 → 0);
 * NaN when index is out of range. For a variable-rate file these are the
 * real timestamps, not index / rate. */
double ad_video_frame_time_s(const AdVideo *v, long index);
/* 1 when frame `index` is a key frame (decodes on its own), else 0. */
int ad_video_frame_is_key(const AdVideo *v, long index);

/* Decodes frame `index` into `out`, which the caller allocated with the
 * video's width × height (else AD_ERR_BAD_INPUT). Sequential reads
 * (index + 1) continue decoding without a seek. Grey is the luma plane
 * (limited range stretched to 0 … 255) for YUV video, BT.601 Y for RGB. */
AdStatus ad_video_read_rgb(AdVideo *v, long index, AdImageRGB *out, AdError *err);
AdStatus ad_video_read_grey(AdVideo *v, long index, AdImage8 *out, AdError *err);

/* Frames from … to (from ≤ to) read backwards: fn(user, index, grey, err)
 * is called for to, to − 1, …, from (grey valid during the call only;
 * a non-AD_OK return stops the run and is returned). The run is decoded
 * forwards in blocks that end at a key frame's group (at most max_block
 * frames each, kept as grey images: max_block × width × height bytes),
 * so each group of pictures is decoded once instead of once per frame.
 * Same pixels as ad_video_read_grey; same errors (a frame that does not
 * decode stops the run with its error, after the later frames were given). */
typedef AdStatus (*AdVideoGreyFn)(void *user, long index, const AdImage8 *grey, AdError *err);
AdStatus ad_video_read_grey_backward(AdVideo *v, long from, long to, long max_block,
                                     AdVideoGreyFn fn, void *user, AdError *err);

/* The first audio stream decoded whole, down-mixed to mono float samples
 * (nominally −1 … 1) at the stream's own rate. *samples is malloc'd (free
 * it with free()); *n_samples its length; *rate_hz the sample rate;
 * *start_s the time of the first sample on the same clock as
 * AdVideoInfo.start_time_s (so the audio lines up with frame 0 at
 * start_time_s). AD_ERR_PARSE when the file has no audio. Independent of
 * the video reading position. */
AdStatus ad_video_read_audio(AdVideo *v, float **samples, long *n_samples, int *rate_hz,
                             double *start_s, AdError *err);

/* ------------------------------------------------------------ intra proxy */

/* An intra-frame proxy: the video re-encoded losslessly frame by frame
 * (ffvhuff in Matroska, the decoder's own pixel format and colour tags),
 * so that any frame decodes on its own — random access without decoding a
 * group of pictures — to the same pixels (RGB and grey byte for byte).
 * Frame i of the proxy (ad_video_open on its path) is frame i of the
 * source. About half the size of the raw frames (≈ 1.5 MB per 1080p
 * frame): made in a scratch folder. Not for image sequences or files with
 * missing frames (AD_ERR_BAD_INPUT), nor pixel formats ffvhuff lacks
 * (AD_ERR_PARSE). */
typedef struct AdVideoProxy AdVideoProxy;

/* Starts a proxy of src at path; src is then read sequentially by
 * ad_video_proxy_step (use a separate AdVideo if another reader needs it). */
AdStatus ad_video_proxy_begin(AdVideo *src, const char *path, AdVideoProxy **out, AdError *err);
/* Writes the next frame (or, after the last, the trailer: *done = 1). */
AdStatus ad_video_proxy_step(AdVideoProxy *p, int *done, AdError *err);
/* Frames written so far. */
long ad_video_proxy_progress(const AdVideoProxy *p);
/* Before the first step: also writes, at `path`, a companion proxy at
 * width × height (even, within the video's size; 2 ≤ each), scaled
 * (bilinear) from the same decoded pictures: not the source's pixels, but
 * frame i is frame i, for showing a frame at a view's size from a quarter
 * of the pixels (ffvhuff decodes in time proportional to them). Finished
 * and freed with p. */
AdStatus ad_video_proxy_add_reduced(AdVideoProxy *p, const char *path, int width, int height,
                                    AdError *err);
/* Frees it; an unfinished proxy file is removed. NULL accepted. */
void ad_video_proxy_free(AdVideoProxy *p);
/* The whole proxy in one call. */
AdStatus ad_video_proxy_write(AdVideo *src, const char *path, AdError *err);

/* ------------------------------------------------------------ frame cache */

typedef struct AdFrameCache AdFrameCache;

typedef struct {
  size_t max_bytes;  /* memory for cached frames, counted as 3 bytes per pixel (they are
                        kept decoded, 1.5 bytes per pixel for 4:2:0 video); default 512 MiB
                        (≥ 4 frames kept) */
  int ahead;         /* frames read ahead of the last one asked for, in the direction
                        of the last move (after it, or before it when stepping back);
                        default 8 */
  int behind;        /* frames kept decoded on the other side; default 8 */
  AdVideoOptions video;
  const char *proxy_dir; /* NULL (default): no proxy; else a folder where a thread of
                            the cache's (at proxy_nice) makes an intra proxy
                            (AdVideoProxy) of a file with groups of pictures, and,
                            once it is complete, the cache decodes a frame it would
                            have to seek to from the proxy (one frame instead of a
                            group). Removed when the cache is freed. Same pixels
                            either way. */
  int proxy_nice;        /* 0 … 19: how much lower the proxy thread's scheduling
                            priority is (Linux: that thread only); default 0. The
                            digitiser uses 19, so that making the proxy takes only the
                            CPU that stepping leaves (on a busy machine it may then
                            take long to finish). */
  int ahead_nice;        /* 0 … 19: the same for the read-ahead worker; default 0. The
                            digitiser uses 5: a frame asked for (decoded in the
                            caller's thread) and the window's drawing come before
                            the frames around it. */
  int view_idle_ms;      /* 0 … 60000: after a view's read at a size the reduced proxy
                            covers (ad_frame_cache_get_xrgb ≤ half size), the worker
                            reads the window from the reduced proxy first (a quarter
                            of the pixels), then the full-size pictures once no frame
                            was asked for during this long; default 0 (at once). The
                            digitiser uses 500: a jump's neighbours cost a quarter. A
                            full-size read ends the view mode (full-size window at
                            once). Full-size pixels are the same either way. */
} AdFrameCacheOptions;

AdFrameCacheOptions ad_frame_cache_default_options(void);

/* Opens `path` (as ad_video_open) and starts the read-ahead worker. */
AdStatus ad_frame_cache_open(const char *path, const AdFrameCacheOptions *opt,
                             AdFrameCache **out, AdError *err);
/* Stops the worker and frees everything; NULL accepted. */
void ad_frame_cache_free(AdFrameCache *c);

/* Metadata of the cached video (immutable: safe from any thread). */
const AdVideoInfo *ad_frame_cache_info(const AdFrameCache *c);
double ad_frame_cache_frame_time_s(const AdFrameCache *c, long index);

/* Copies frame `index` into `out` (width × height of the video). A cached
 * frame returns at once; otherwise the caller's thread decodes it (the
 * worker gives the decoder up at its next picture). Either way the worker then
 * reads ahead around `index` (the next `ahead` frames and the `behind`
 * previous ones). Thread-safe. */
AdStatus ad_frame_cache_get_rgb(AdFrameCache *c, long index, AdImageRGB *out, AdError *err);
/* Frame `index` converted straight into `dst`: width × height pixels of
 * 32 bits, native-endian 0xffRRGGBB (cairo's CAIRO_FORMAT_RGB24 layout),
 * `stride` bytes per row (≥ 4 × width). At the video's own size these are
 * the pixels of ad_frame_cache_get_rgb; at another size the frame is
 * scaled (bilinear) in the same pass — what a view shows at its zoom —
 * without making the full-size picture. Cached as get_rgb (the cache keeps
 * decoded pictures; only the frames asked for are converted). */
AdStatus ad_frame_cache_get_xrgb(AdFrameCache *c, long index, unsigned char *dst, int stride,
                                 int width, int height, AdError *err);
/* The same in grey: Y of the cached RGB frame (ad_image_rgb_to_grey), so it
 * may differ by a level or two from ad_video_read_grey (the luma plane). */
AdStatus ad_frame_cache_get_grey(AdFrameCache *c, long index, AdImage8 *out, AdError *err);
/* Never blocks: copies frame `index` into `out` and returns 1 when it is
 * cached; otherwise returns 0 and has the worker decode it first (then its
 * window), so that a GUI can show the frame when it arrives (poll, or try
 * again on the next tick). A frame that fails to decode is never cached:
 * ad_frame_cache_get_rgb then gives the error. Thread-safe. */
int ad_frame_cache_peek_rgb(AdFrameCache *c, long index, AdImageRGB *out);
/* 1 when frame `index` is in the cache now (for tests and benchmarks). */
int ad_frame_cache_has(AdFrameCache *c, long index);
/* 1 when the intra proxy is complete and in use (proxy_dir). May wait for
 * a decode in progress. */
int ad_frame_cache_has_proxy(AdFrameCache *c);
/* Blocks until the worker has nothing left to read ahead, nor a proxy
 * to make (tests, benchmarks). */
void ad_frame_cache_wait_idle(AdFrameCache *c);

/* ----------------------------------------------------------------- writing */

typedef enum {
  AD_VIDEO_CODEC_AUTO = 0, /* H.264 (libx264) when available, else MPEG-4 part 2 */
  AD_VIDEO_CODEC_H264,
  AD_VIDEO_CODEC_MPEG4,
  AD_VIDEO_CODEC_MJPEG
} AdVideoCodec;

typedef struct {
  double rate_hz;       /* frames per second, > 0 (default 25) */
  AdVideoCodec codec;   /* default AUTO */
  int max_b_frames;     /* consecutive B-frames, 0 … 16 (default 0; ignored by MJPEG) */
  int gop;              /* frames between key frames, ≥ 1 (default 12; MJPEG: all key) */
  int quality;          /* 0 codec default; else H.264 CRF 0 … 51, MPEG-4/MJPEG qscale 1 … 31 */
  long start_frames;    /* timestamp of the first frame, in frames (default 0):
                           a start time ≠ 0 as phones write; MP4/MOV get an edit list */
  int audio_rate_hz;    /* > 0 adds a mono audio track (AAC in MP4/MOV/MKV, PCM in AVI) */
  int threads;          /* encoder threads, 0 = libav chooses (default 0) */
} AdVideoWriterOptions;

typedef struct AdVideoWriter AdVideoWriter;

AdVideoWriterOptions ad_video_writer_default_options(void);

/* 1 when the codec has an encoder in this libav build. */
int ad_video_codec_available(AdVideoCodec codec);

/* Creates `path`; the container follows the extension (.mp4, .mkv, .avi,
 * .mov). width and height in px, even for H.264 and MPEG-4 (4:2:0).
 * AD_ERR_BAD_INPUT for a bad size, rate or option, or an unknown extension;
 * AD_ERR_PARSE when the container cannot hold the codec; AD_ERR_IO. */
AdStatus ad_video_writer_open(const char *path, int width, int height,
                              const AdVideoWriterOptions *opt, AdVideoWriter **out,
                              AdError *err);
/* Appends one frame (width × height as opened). */
AdStatus ad_video_writer_add_rgb(AdVideoWriter *w, const AdImageRGB *frame, AdError *err);
/* Appends mono samples (−1 … 1) to the audio track; the first sample is at
 * the time of the first frame. AD_ERR_BAD_INPUT without an audio track. */
AdStatus ad_video_writer_add_audio(AdVideoWriter *w, const float *samples, long n,
                                   AdError *err);
/* Flushes the encoders and writes the trailer. After a failure the file is
 * incomplete. Always call ad_video_writer_free afterwards. */
AdStatus ad_video_writer_close(AdVideoWriter *w, AdError *err);
/* Frees the writer (closing the file without a trailer if not closed); NULL accepted. */
void ad_video_writer_free(AdVideoWriter *w);

/* Joins n video files end to end into `output` (video_join.c): the video
 * by stream copy (the pictures are the inputs' bit for bit), input k
 * starting where input k − 1's last picture ends; the sound, when the first
 * input has some, decoded and encoded again as mono over exactly each
 * input's pictures, so that it stays on the video's clock (every later input
 * must then have sound at the same rate). The inputs must have the same video
 * parameters and time base and no pictures hidden by an edit list (a
 * camera's recordings, the virtual lab's takes): AD_ERR_BAD_INPUT naming the
 * one that differs, or when the output is one of the inputs; AD_ERR_IO /
 * AD_ERR_PARSE naming the file. The output is written under a temporary
 * name and renamed when complete: a failed join leaves `output` as it was. */
AdStatus ad_video_join(const char *const *inputs, int n, const char *output, AdError *err);

/* ----------------------------------------------------------------- stills */

/* Writes a frame as a still, the format following the extension: .png
 * (RGB, through libav's PNG encoder), .ppm (P6) or .pgm (P5, grey levels as
 * ad_image_rgb_to_grey). AD_ERR_BAD_INPUT for another extension, AD_ERR_IO. */
AdStatus ad_still_write_rgb(const char *path, const AdImageRGB *img, AdError *err);
/* The same for a grey image (.png grey, .pgm; .ppm with R = G = B). */
AdStatus ad_still_write_grey(const char *path, const AdImage8 *img, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
