/* Open-GOP H.264 with a single IDR (media.h; h264_keys.c, video_decode.c):
 * x264 open-gop, keyint 250, scene cuts off, 3 B-frames, 754 frames — an IDR
 * at frame 0 and recovery points (non-IDR I + SEI) at 250, 500 and 750, the
 * last one 4 frames before the end — in MP4 and MKV (length-prefixed units)
 * and MPEG-TS (Annex B start codes); and the same from x265 (CRA pictures
 * with RASL leading pictures: starts already) in the full run.
 *
 * Truth: the sequential decode (frames 0 … 753 read in order from the IDR,
 * one seek) gives each frame's RGB hash, and each frame carries its index
 * as the block code. Every other path — random order, skips of 13, every
 * other frame, backwards in blocks — must give the same bytes; a cold read
 * of frame 590 must start at the recovery point (packets sent ≪ 591).
 *
 * Damage: the first trailing P after the recovery point at 250 (the packet
 * whose memory-management commands name pictures before the recovery
 * point: the one complaint a seek there tolerates) and a packet deep in the
 * last group get random bytes. On every path those frames are reported as
 * not decoding, and no read gives bytes other than the clean file's. */
#include "ad_test.h"
#include "media_private.h"
#include "media_test_util.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#define W 160
#define H 120
#define N 754 /* the last recovery point (750) 4 frames before the end */

static uint64_t hash_rgb(const AdImageRGB *img)
{
  uint64_t h = 1469598103934665603u;
  size_t n = 3 * (size_t)img->width * (size_t)img->height;
  for (size_t i = 0; i < n; i++)
    h = (h ^ img->pixels[i]) * 1099511628211u;
  return h;
}

static uint64_t hash_grey(const AdImage8 *img)
{
  uint64_t h = 1469598103934665603u;
  size_t n = (size_t)img->width * (size_t)img->height;
  for (size_t i = 0; i < n; i++)
    h = (h ^ img->pixels[i]) * 1099511628211u;
  return h;
}

static int quick; /* argument "quick": MP4 only, fewer reads (the core suite, valgrind) */
static int memcheck; /* ARMDYN_TRACK_QUICK set (scripts/test.sh's valgrind lane): fewer still */

typedef struct {
  uint64_t rgb[N], grey[N];
} Truth;

static AdVideo *open_with(const char *path, int threads)
{
  AdVideo *v = NULL;
  AdError err;
  AdVideoOptions o = ad_video_default_options();
  o.decoder_threads = threads;
  AdStatus s = ad_video_open(path, &o, &v, &err);
  AD_CHECK_MSG(s == AD_OK, "%s: %s", path, err.message);
  return s == AD_OK ? v : NULL;
}

static AdVideo *open_or_fail(const char *path)
{
  return open_with(path, 0);
}

static int reader_threads; /* decoder_threads of read_paths' reader */

/* The sequential decode of the clean file. */
static int sequential_truth(const char *path, Truth *t)
{
  AdVideo *v = open_or_fail(path);
  if (!v)
    return -1;
  AD_CHECK_MSG(ad_video_info(v)->n_frames == N, "%s: %ld frames", path,
               ad_video_info(v)->n_frames);
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  AdImage8 *g = ad_image8_new(W, H, 0);
  AdError err;
  long bad = 0;
  for (long i = 0; i < N && i < ad_video_info(v)->n_frames; i++) {
    AdStatus s = ad_video_read_rgb(v, i, img, &err);
    AD_CHECK_MSG(s == AD_OK, "%s", err.message);
    t->rgb[i] = hash_rgb(img);
    bad += mt_read_rgb(img) != i;
  }
  AD_CHECK_MSG(bad == 0, "%s: %ld frames carry another index", path, bad);
  /* one seek to frame 0 at the open, one to read it again, none after */
  AD_CHECK_MSG(v->n_seeks <= 2, "%s: sequential read made %ld seeks", path, v->n_seeks);
  ad_video_free(v);
  v = open_or_fail(path); /* grey on a fresh reader: sequential too */
  for (long i = 0; v && i < N; i++) {
    AD_CHECK(ad_video_read_grey(v, i, g, &err) == AD_OK);
    t->grey[i] = hash_grey(g);
  }
  ad_video_free(v);
  ad_image8_free(g);
  ad_image_rgb_free(img);
  return 0;
}

typedef struct {
  const Truth *t;
  long wrong, calls, expect;
  const long *damaged; /* frames that must not come out, -1 ends */
} Back;

static AdStatus back_seen(void *user, long index, const AdImage8 *g, AdError *err)
{
  (void)err;
  Back *b = user;
  b->calls++;
  b->wrong += index != b->expect || hash_grey(g) != b->t->grey[index];
  b->expect = index - 1;
  return AD_OK;
}

/* Reads `order` (n frames): each either the truth's bytes or an error naming
 * the file and frame. Counts errors; a frame in `damaged` must be one. */
static long read_paths(const char *path, const Truth *t, const long *order, long n,
                       const long *damaged, long *wrong)
{
  AdVideo *v = open_with(path, reader_threads);
  if (!v)
    return -1;
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  AdError err;
  long errors = 0;
  for (long k = 0; k < n; k++) {
    long i = order[k];
    AdStatus s = ad_video_read_rgb(v, i, img, &err);
    int must_fail = 0;
    for (const long *d = damaged; d && *d >= 0; d++)
      must_fail |= *d == i;
    if (s != AD_OK) {
      errors++;
      AD_CHECK_MSG(strstr(err.message, path) && err.frame == i, "frame %ld: %s", i, err.message);
    } else if (hash_rgb(img) != t->rgb[i]) {
      (*wrong)++;
      fprintf(stderr, "%s: frame %ld (read %ld of the order) differs from the sequential "
              "decode (code %ld)\n", path, i, k, mt_read_rgb(img));
    }
    AD_CHECK_MSG(!must_fail || s != AD_OK, "%s: damaged frame %ld read as a picture", path, i);
  }
  ad_image_rgb_free(img);
  ad_video_free(v);
  return errors;
}

/* Packet of the first trailing picture after the recovery point shown at
 * `frame` (decode order after it, shown after it), and its frame. */
static long first_trailing(const AdVideo *v, long frame, long *pres)
{
  long k = v->dec_of[frame];
  for (long d = k + 1; d < v->n_pk; d++)
    if (v->pk[d].ts > v->pk[k].ts) {
      *pres = v->pk[d].pres;
      return d;
    }
  return -1;
}

#define X264 "-c:v libx264 -preset veryfast -crf 18 " \
  "-x264-params open-gop=1:keyint=250:min-keyint=250:scenecut=0:bframes=3"
/* HEVC: CRA pictures (libav's key frames) with RASL leading pictures */
#define X265 "-c:v libx265 -preset ultrafast -x265-params " \
  "open-gop=1:keyint=250:min-keyint=250:scenecut=0:bframes=3:log-level=0 -tag:v hvc1"

static void check_file(const char *name, const char *codec_args, const char *container_args,
                       long n_random, int damage)
{
  char raw[600], path[600], cmd[2400];
  mt_path(raw, sizeof raw, "og.rgb");
  mt_path(path, sizeof path, name);
  int h264 = strstr(codec_args, "libx264") != NULL;
  snprintf(cmd, sizeof cmd, "-f rawvideo -pix_fmt rgb24 -s %dx%d -r 30 -i %s %s -pix_fmt yuv420p "
           "%s %s", W, H, raw, codec_args, container_args, path);
  if (mt_run_ffmpeg(cmd) != 0) {
    AD_CHECK_MSG(0, "ffmpeg could not make %s", path);
    return;
  }
  Truth *t = calloc(1, sizeof *t);
  if (!t || sequential_truth(path, t) != 0) {
    free(t);
    return;
  }
  /* the file is what the test is about: one IDR, recovery points at 250, 500, 750 */
  AdVideo *v = open_or_fail(path);
  if (!v) {
    free(t);
    return;
  }
  long idr = 0, recovery = 0, unclean = 0;
  for (long d = 0; d < v->n_pk; d++)
    if (v->pk[d].key) {
      recovery += v->pk[d].recovery;
      unclean += v->pk[d].open;
      idr += !v->pk[d].recovery && !v->pk[d].open;
    }
  /* (HEVC: the IDR and the CRAs all count as IDRs here) */
  AD_CHECK_MSG(idr == (h264 ? 1 : 4) && recovery == (h264 ? 3 : 0) && unclean == 0,
               "%s: %ld IDR, %ld recovery points, %ld other keys", name, idr, recovery, unclean);
  AD_CHECK_MSG(ad_video_frame_is_key(v, 250) && ad_video_frame_is_key(v, 500),
               "%s: frames 250 and 500 are not starts", name);
  AD_CHECK_MSG(v->key_of[249] < v->dec_of[250], "%s: leading frame 249 starts at its own group",
               name);
  /* cost: a cold read of frame 590 decodes from 500, not from 0 */
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  AdError err;
  AD_CHECK(ad_video_read_rgb(v, 590, img, &err) == AD_OK && hash_rgb(img) == t->rgb[590]);
  printf("  %s: cold read of frame 590 sent %ld packets (%ld from the IDR)\n", name,
         v->n_sent, v->dec_of[590] + 1);
  AD_CHECK_MSG(v->n_sent < 120, "%s: frame 590 sent %ld packets", name, v->n_sent);
  long d_mmco = -1, f_mmco = -1, f_deep = 560;
  d_mmco = first_trailing(v, 250, &f_mmco);
  long d_deep = v->dec_of[f_deep];
  long pos[2] = {v->pk[d_mmco].pos, v->pk[d_deep].pos};
  long end[2] = {v->pk[d_mmco + 1].pos, v->pk[d_deep + 1].pos};
  ad_image_rgb_free(img);
  ad_video_free(v);

  /* clean file: every path gives the sequential bytes; first each of the
   * last frames straight after a seek to the last recovery point (libav
   * dropped the last ones at the end of the stream) */
  long order[N];
  long wrong = 0, n = 0;
  for (long j = 1; j <= 5; j++) {
    order[n++] = 5 * j;
    order[n++] = N - j;
  }
  long errors = read_paths(path, t, order, n, NULL, &wrong);
  reader_threads = 1; /* the same with a single-threaded reader (the proxy maker's) */
  errors += read_paths(path, t, order, n, NULL, &wrong);
  reader_threads = 0;
  mt_shuffle(order, N, 11);
  errors += read_paths(path, t, order, n_random, NULL, &wrong);
  n = 0;
  for (long i = 3; i < N && !memcheck; i += 13)
    order[n++] = i;
  for (long i = 1; i < N && !quick; i += 2)
    order[n++] = i;
  errors += read_paths(path, t, order, n, NULL, &wrong);
  AD_CHECK_MSG(errors == 0 && wrong == 0, "%s: %ld errors, %ld frames differ by path", name,
               errors, wrong);
  v = open_or_fail(path);
  Back b = {t, 0, 0, N - 1, NULL};
  if (v)
    AD_CHECK(ad_video_read_grey_backward(v, 0, N - 1, 64, back_seen, &b, &err) == AD_OK);
  AD_CHECK_MSG(b.calls == N && b.wrong == 0, "%s: backwards %ld of %ld frames, %ld differ",
               name, b.calls, (long)N, b.wrong);
  ad_video_free(v);

  /* damaged copy (MPEG-TS: bytes over its packet headers make the demuxer
   * refuse the file at open, tested elsewhere; HEVC: see test_open_gop) */
  if (!damage) {
    free(t);
    return;
  }
  if (d_mmco < 0 || pos[0] < 0 || pos[1] < 0 || end[0] <= pos[0] || end[1] <= pos[1]) {
    AD_CHECK_MSG(0, "%s: packet positions unknown", name);
    free(t);
    return;
  }
  FILE *f = fopen(path, "r+b");
  unsigned s = 7;
  for (int j = 0; f && j < 2; j++) {
    long a = pos[j] + (end[j] - pos[j]) / 3;
    fseek(f, a, SEEK_SET);
    for (long i = a; i < end[j] - 4; i++) {
      s = s * 1103515245u + 12345u;
      fputc((int)((s >> 16) & 0xff), f);
    }
  }
  if (f)
    fclose(f);
  const long damaged[] = {f_mmco, f_deep, -1};
  long err_seq = 0, err_rand = 0;
  wrong = 0;
  /* in order (quick: around the two damaged frames only — each failed
   * read makes the next one seek) */
  n = 0;
  for (long i = 0; i < N; i++)
    if (!quick || (i >= (memcheck ? 249 : 245) && i < (memcheck ? 257 : 265)) ||
        (i >= (memcheck ? 557 : 552) && i < (memcheck ? 562 : 566)))
      order[n++] = i;
  long n_seq = n;
  err_seq = read_paths(path, t, order, n_seq, damaged, &wrong);
  mt_shuffle(order, N, 5);
  order[0] = f_mmco; /* straight after the open: the seek to 250 */
  order[1] = f_deep;
  err_rand = read_paths(path, t, order, n_random, damaged, &wrong);
  AD_CHECK_MSG(wrong == 0, "%s damaged: %ld frames differ from the clean file", name, wrong);
  printf("  %s damaged at frames %ld and %ld: %ld of %ld reads in order and %ld of %ld random "
         "reads failed, none wrong\n", name, f_mmco, f_deep, err_seq, n_seq, err_rand, n_random);
  free(t);
}

static void test_open_gop(void)
{
  if (!mt_ffmpeg() || !mt_have_encoder("libx264")) {
    printf("SKIP: no ffmpeg with libx264\n");
    return;
  }
  char raw[600];
  AD_CHECK(mt_write_raw(mt_path(raw, sizeof raw, "og.rgb"), W, H, N, 0) == 0);
  check_file("og.mp4", X264, "", memcheck ? 10 : quick ? 24 : 90, 1);
  if (!quick) {
    check_file("og.mkv", X264, "", 60, 1);
    check_file("og.ts", X264, "-f mpegts", 60, 0);
    /* no damaged copy: libav's HEVC decoder reports nothing for random
     * bytes over a packet's slice data (0 of 754 reads fail; 484 frames come
     * out other than the clean file's, some showing another frame's code) */
    if (mt_have_encoder("libx265"))
      check_file("og-hevc.mp4", X265, "", 60, 0);
    else
      printf("  (no libx265: HEVC skipped)\n");
  }
}

int main(int argc, char **argv)
{
  quick = argc > 1 && strcmp(argv[1], "quick") == 0;
  memcheck = quick && getenv("ARMDYN_TRACK_QUICK") != NULL;
  AD_TEST_RUN(test_open_gop);
  mt_cleanup();
  return ad_test_finish();
}
