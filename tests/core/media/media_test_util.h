/* media_test_util.h — what the core/media tests share: frames that carry
 * their own index as a visible binary code (a 4 × 4 grid of black/white
 * blocks, robust to compression), a scratch folder, and test videos made
 * with the writer or the ffmpeg program. The code is the independent
 * truth: a decoded frame says which frame it is. */
#ifndef MEDIA_TEST_UTIL_H
#define MEDIA_TEST_UTIL_H

#include "armdyn/media.h"

/* 12 bits of index and a 4-bit check (16 blocks). */
#define MT_MAX_INDEX 4095

/* Paints the code of `index` over the whole image (plus a faint moving
 * gradient inside each block so the encoder has texture to predict). */
void mt_paint(AdImageRGB *img, long index);
/* The index a grey frame carries, −1 when the blocks or the check are not
 * readable (a wrong or damaged picture). */
long mt_read_grey(const AdImage8 *img);
long mt_read_rgb(const AdImageRGB *img);
/* The index a 0xffRRGGBB buffer carries (w × h, rows `stride` bytes apart),
 * through an RGB copy. */
long mt_read_xrgb(const unsigned char *buf, int stride, int w, int h);

/* A fresh scratch folder under $TMPDIR (or /tmp); mt_cleanup removes it. */
const char *mt_scratch(void);
void mt_cleanup(void);
/* scratch/name into buf. */
const char *mt_path(char *buf, size_t size, const char *name);

/* Writes n coded frames (w × h) to path with the options; 0 on success
 * (after printing the error otherwise). Frame i carries index i. */
int mt_write_video(const char *path, int w, int h, long n, const AdVideoWriterOptions *o);

/* The ffmpeg program given by meson (FFMPEG_PROGRAM), NULL when absent. */
const char *mt_ffmpeg(void);
/* Runs `ffmpeg -hide_banner -loglevel error -y ARGS`; 0 on success. */
int mt_run_ffmpeg(const char *args);

/* Checks that every frame of `path` decodes to its own index, read
 * forwards, backwards and in a random order (RGB and grey), with `offset`
 * added to the expected code (ARMDYN_TRACK_QUICK or ARMDYN_MEDIA_QUICK_READS
 * set: not backwards, one random order, see the .c). Returns the number of
 * wrong frames. */
long mt_check_all_frames(const char *path, long expect_frames, long offset);

/* Writes n coded frames (w × h, any size) as raw packed RGB24 to path (an
 * input for `ffmpeg -f rawvideo -pix_fmt rgb24`): frame i carries i + offset.
 * 0 on success. */
int mt_write_raw(const char *path, int w, int h, long n, long offset);
/* 1 when the ffmpeg program has an encoder of that name (`ffmpeg -encoders`). */
int mt_have_encoder(const char *name);

/* A new grey image: `a` turned by deg clockwise (0, 90, 180, 270). */
AdImage8 *mt_turn_grey(const AdImage8 *a, int deg);

/* A permutation of 0 … n−1 from a fixed seed. */
void mt_shuffle(long *order, long n, unsigned seed);

#endif
