/* Conformance matrix (issue 11, "videos from other encoders and phones"):
 * files ArmDyn's writer never makes, encoded at test time by the ffmpeg
 * program from raw RGB frames that carry their own index as the block code
 * of media_test_util.h (the files: media_matrix_cases.c) — HEVC, VP8/VP9,
 * AV1 (three encoders), ProRes, DNxHR, FFV1, HuffYUV, Ut Video, CineForm,
 * QuickTime RLE, full-range MJPEG, H.264 profiles (4:2:2, 4:4:4, 10-bit)
 * and GOP structures (open GOP, 16 B-frames with a pyramid, intra refresh,
 * interlaced in MPEG-TS), MPEG-2 in MPEG-PS, DV, Xvid and H.264 with
 * B-frames in AVI (refused, with the reason), WMV, Theora, odd sizes,
 * phone-like MOVs (rotation tags, AAC, an edit list, HDR), variable frame
 * rate, a second video stream, a cover picture, data, subtitle or audio
 * streams before the video. A case whose encoder this ffmpeg lacks is
 * skipped with a message.
 *
 * For each file: the metadata (frames, rate, size, rotation, variable
 * rate, codec) is what ffmpeg was told; frame 0's colours are the painted
 * ones (mean difference of a few levels: a wrong range or matrix is 10+);
 * every frame read forwards, backwards and at random decodes to its own
 * index; the frame cache gives the reader's pixels byte for byte; the
 * intra proxy equals the source byte for byte and its reduced companion
 * (half size) carries the same index frame by frame. Suite `slow`
 * (core-media-matrix); given a file's name, only that case (the
 * core-media-other-* tests of the core suite: one file per fix it led to). */
#include "ad_test.h"
#include "media_private.h"
#include "media_matrix_cases.h"
#include "media_test_util.h"

#include <stdlib.h>

#define N MX_FRAMES
#define RATE MX_RATE

/* Files ArmDyn refuses, with the reason it must give (never wrong frames):
 * AVI stores no presentation times, so B-frames' order is unknown. */
static const char *refusal(const char *name)
{
  if (strcmp(name, "xvid-bf.avi") == 0 || strcmp(name, "h264-bf.avi") == 0)
    return "B-frames in a file that stores no presentation times";
  return NULL;
}

static const char *only_case; /* one case by name (argument), NULL: all */
static char raw_main[600], raw_small[600], png_path[600], srt_path[600];

/* s with each @KEY@ replaced; malloc'd. */
static char *expand(const char *s, const MxCase *k, const char *tmp, const char *out)
{
  int w = k->w ? k->w : 160, h = k->h ? k->h : 120;
  char raw[800], raw2[800], sine[200], png[700], srt[700], tq[700], oq[700];
  snprintf(raw, sizeof raw, "-f rawvideo -pix_fmt rgb24 -s %dx%d -framerate 25 -i '%s'", w, h,
           w == 160 && h == 120 ? raw_main : raw_small); /* raw_small: made per size below */
  snprintf(raw2, sizeof raw2, "-f rawvideo -pix_fmt rgb24 -s 80x60 -framerate 25 -i '%s'",
           raw_small);
  snprintf(sine, sizeof sine, "-f lavfi -i sine=frequency=440:sample_rate=48000:duration=2");
  snprintf(png, sizeof png, "-i '%s'", png_path);
  snprintf(srt, sizeof srt, "-i '%s'", srt_path);
  snprintf(tq, sizeof tq, "'%s'", tmp);
  snprintf(oq, sizeof oq, "'%s'", out);
  const char *keys[] = {"@RAW@", "@RAW2@", "@SINE@", "@PNG@", "@SRT@", "@TMP@", "@OUT@"};
  const char *vals[] = {raw, raw2, sine, png, srt, tq, oq};
  size_t cap = strlen(s) + 1;
  for (int i = 0; i < 7; i++)
    cap += 4 * strlen(vals[i]);
  char *r = malloc(cap);
  size_t len = 0;
  while (*s) {
    int hit = 0;
    for (int i = 0; i < 7 && !hit; i++)
      if (strncmp(s, keys[i], strlen(keys[i])) == 0) {
        len += (size_t)snprintf(r + len, cap - len, "%s", vals[i]);
        s += strlen(keys[i]);
        hit = 1;
      }
    if (!hit)
      r[len++] = *s++;
  }
  r[len] = '\0';
  return r;
}

/* Frame 0 against the painted frame: mean absolute difference (levels). */
static double colour_diff(const AdImageRGB *img, long index)
{
  AdImageRGB *ref = ad_image_rgb_new(img->width, img->height, 0);
  mt_paint(ref, index);
  double s = 0.0;
  size_t n = (size_t)img->width * (size_t)img->height * 3;
  for (size_t p = 0; p < n; p++)
    s += abs((int)img->pixels[p] - (int)ref->pixels[p]);
  ad_image_rgb_free(ref);
  return s / (double)n;
}

static double vfr_time(long i)
{
  return ((double)i + (i % 3 == 1 ? 0.4 : 0.0)) / RATE;
}

/* Frame 0 turned by rotation_deg clockwise is the picture ffmpeg shows
 * (it applies the display matrix itself: the independent truth of what the
 * tag means). */
static void check_rotation(const MxCase *k, AdVideo *v, const char *path)
{
  char shown[700], args[1600];
  snprintf(shown, sizeof shown, "%s.shown.pgm", path);
  snprintf(args, sizeof args, "-i '%s' -frames:v 1 -pix_fmt gray '%s'", path, shown);
  AdImage8 *ref = NULL, *g = ad_image8_new(ad_video_info(v)->width, ad_video_info(v)->height, 0);
  AdError err;
  int rot = ad_video_info(v)->rotation_deg;
  if (mt_run_ffmpeg(args) == 0 && ad_pgm_read(shown, &ref, &err) == AD_OK &&
      ad_video_read_grey(v, 0, g, &err) == AD_OK) {
    AdImage8 *t = mt_turn_grey(g, rot);
    int same = t->width == ref->width && t->height == ref->height;
    double mad = 0.0;
    for (size_t p = 0; same && p < (size_t)t->width * (size_t)t->height; p++)
      mad += fabs((double)t->pixels[p] - (double)ref->pixels[p]);
    mad /= (double)t->width * t->height;
    printf("  %s: tag rotate=%d, rotation_deg %d: turned, %.2f levels from ffmpeg's display\n",
           k->name, k->rotation, rot, same ? mad : -1.0);
    AD_CHECK_MSG(same && mad < 3.0, "%s: rotation_deg %d, ffmpeg shows %d × %d", k->name, rot,
                 ref->width, ref->height);
    ad_image8_free(t);
  } else {
    AD_CHECK_MSG(0, "%s: no picture from ffmpeg to compare", k->name);
  }
  ad_image8_free(ref);
  ad_image8_free(g);
}

static void check_info(const MxCase *k, const char *path, long frames, int w, int h)
{
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(path, NULL, &v, &err) == AD_OK, "%s", err.message);
  if (!v)
    return;
  const AdVideoInfo *in = ad_video_info(v);
  AD_CHECK_MSG(in->n_frames == frames && in->width == w && in->height == h &&
                   (in->rotation_deg != 0) == (k->rotation != 0) && in->variable_rate == k->vfr &&
                   strcmp(in->codec, k->codec) == 0,
               "%s: %ld frames %d × %d rotation %d variable %d codec %s; expected %ld %d × %d "
               "%d %d %s", k->name, in->n_frames, in->width, in->height, in->rotation_deg,
               in->variable_rate, in->codec, frames, w, h, k->rotation, k->vfr, k->codec);
  if (k->vfr) {
    for (long i = 0; i < in->n_frames && i < N; i++)
      AD_CHECK_ABS(ad_video_frame_time_s(v, i), vfr_time(i), 0.0015);
    AD_CHECK_ABS(in->rate_hz, (double)(N - 1) / vfr_time(N - 1), 0.01);
  } else {
    AD_CHECK_MSG(fabs(in->rate_hz - RATE) < 1e-3, "%s: rate %.6f Hz", k->name, in->rate_hz);
    for (long i = 0; i < in->n_frames; i++)
      AD_CHECK_ABS(ad_video_frame_time_s(v, i), (double)i / RATE, 0.0015);
  }
  if (k->rotation)
    check_rotation(k, v, path);
  if (strcmp(in->codec, "h264") == 0) {
    /* key frames that are not IDRs found only in the open-GOP files (as
     * recovery points: intra pictures with the SEI, a seek starts there)
     * and the intra-refresh files (P slices: no start), in MP4/MKV's
     * length-prefixed units as in MPEG-TS's start codes */
    long keys = 0, unclean = 0, recovery = 0;
    for (long d = 0; d < v->n_pk; d++) {
      keys += v->pk[d].key;
      unclean += v->pk[d].key && v->pk[d].open;
      recovery += v->pk[d].key && v->pk[d].recovery;
    }
    int open_gop = strstr(k->name, "opengop") != NULL;
    int refresh = strstr(k->name, "intra-refresh") != NULL;
    AD_CHECK_MSG((open_gop ? recovery > 0 : recovery == 0) &&
                 (refresh ? unclean > 0 : unclean == 0),
                 "%s: of %ld key frames, %ld recovery points and %ld neither IDR nor recovery "
                 "point", k->name, keys, recovery, unclean);
  }
  AdImageRGB *img = ad_image_rgb_new(in->width, in->height, 0);
  if (ad_video_read_rgb(v, 0, img, &err) == AD_OK) {
    double d = colour_diff(img, k->offset);
    double max = k->max_diff > 0 ? k->max_diff : 6.0;
    printf("  %-22s %-10s %3ld frames %3d × %-3d frame 0 %.2f levels from the painted one\n",
           k->name, in->codec, in->n_frames, in->width, in->height, d);
    AD_CHECK_MSG(d < max, "%s: frame 0 is %.2f levels from the painted frame", k->name, d);
  } else {
    AD_CHECK_MSG(0, "%s: %s", k->name, err.message);
  }
  ad_image_rgb_free(img);
  ad_video_free(v);
}

/* Every frame read once in a random order carries its own index; the
 * number that do not. */
static long check_random(const char *path, long frames, long offset)
{
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK || ad_video_info(v)->n_frames != frames) {
    ad_video_free(v);
    return frames;
  }
  AdImageRGB *img = ad_image_rgb_new(ad_video_info(v)->width, ad_video_info(v)->height, 0);
  long order[N], wrong = 0;
  mt_shuffle(order, frames, 29);
  for (long j = 0; j < frames; j++)
    wrong += ad_video_read_rgb(v, order[j], img, &err) != AD_OK ||
             mt_read_rgb(img) != order[j] + offset;
  ad_image_rgb_free(img);
  ad_video_free(v);
  return wrong;
}

/* The cache gives the reader's pixels; the proxy the same bytes; the
 * reduced companion the same frame. */
static void check_cache_and_proxy(const MxCase *k, const char *path, long frames, int w, int h)
{
  AdVideo *v = NULL, *src = NULL;
  AdFrameCache *c = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK)
    return;
  AD_CHECK_MSG(ad_frame_cache_open(path, NULL, &c, &err) == AD_OK, "%s", err.message);
  AdImageRGB *a = ad_image_rgb_new(w, h, 0), *b = ad_image_rgb_new(w, h, 0);
  size_t bytes = (size_t)w * (size_t)h * 3;
  long order[N], bad = 0;
  mt_shuffle(order, frames, 17);
  for (long j = 0; c && j < frames; j++) {
    long i = order[j];
    if (ad_frame_cache_get_rgb(c, i, a, &err) != AD_OK || ad_video_read_rgb(v, i, b, &err) != AD_OK ||
        memcmp(a->pixels, b->pixels, bytes) != 0)
      bad++;
  }
  AD_CHECK_MSG(bad == 0, "%s: %ld frames from the cache differ from the reader's", k->name, bad);
  ad_frame_cache_free(c);

  char ppath[700], rpath[700];
  snprintf(ppath, sizeof ppath, "%s.proxy.mkv", path);
  snprintf(rpath, sizeof rpath, "%s.half.mkv", path);
  AdVideoProxy *p = NULL;
  int done = 0;
  AD_CHECK_MSG(ad_video_open(path, NULL, &src, &err) == AD_OK, "%s", err.message);
  if (src && ad_video_proxy_begin(src, ppath, &p, &err) == AD_OK &&
      ad_video_proxy_add_reduced(p, rpath, w / 2, h / 2, &err) == AD_OK)
    while (!done && ad_video_proxy_step(p, &done, &err) == AD_OK)
      ;
  AD_CHECK_MSG(done, "%s: no proxy: %s", k->name, err.message);
  ad_video_proxy_free(p);
  ad_video_free(src);
  AdVideo *pv = NULL, *rv = NULL;
  if (done && ad_video_open(ppath, NULL, &pv, &err) == AD_OK &&
      ad_video_open(rpath, NULL, &rv, &err) == AD_OK) {
    const AdVideoInfo *ri = ad_video_info(rv);
    AD_CHECK(ad_video_info(pv)->n_frames == frames && ri->n_frames == frames);
    AdImageRGB *r = ad_image_rgb_new(ri->width, ri->height, 0);
    long diff = 0, wrong = 0;
    mt_shuffle(order, frames, 23);
    for (long j = 0; j < frames && ri->n_frames == frames; j++) {
      long i = order[j];
      diff += ad_video_read_rgb(pv, i, a, &err) != AD_OK ||
              ad_video_read_rgb(v, i, b, &err) != AD_OK ||
              memcmp(a->pixels, b->pixels, bytes) != 0;
      wrong += ad_video_read_rgb(rv, i, r, &err) != AD_OK || mt_read_rgb(r) != i + k->offset;
    }
    AD_CHECK_MSG(diff == 0 && wrong == 0,
                 "%s: %ld proxy frames not the source's bytes, %ld reduced frames not their own",
                 k->name, diff, wrong);
    ad_image_rgb_free(r);
  } else if (done) {
    AD_CHECK_MSG(0, "%s: proxy: %s", k->name, err.message);
  }
  ad_video_free(pv);
  ad_video_free(rv);
  ad_image_rgb_free(a);
  ad_image_rgb_free(b);
  ad_video_free(v);
}

static int make_inputs(int w, int h)
{
  mt_path(raw_small, sizeof raw_small, "small.rgb");
  if (w == 160 && h == 120)
    return mt_write_raw(raw_small, 80, 60, N, 2000);
  return mt_write_raw(raw_small, w, h, N, 0);
}

static void test_matrix(void)
{
  const char *only = only_case;
  int ran = 0, skipped = 0;
  for (size_t c = 0; c < mx_n_cases; c++) {
    const MxCase *k = &mx_cases[c];
    if (only && strcmp(only, k->name) != 0)
      continue;
    char need[100], *save = NULL, missing[100] = "";
    snprintf(need, sizeof need, "%s", k->encoders);
    for (char *e = strtok_r(need, " ", &save); e; e = strtok_r(NULL, " ", &save))
      if (!mt_have_encoder(e) && !missing[0])
        snprintf(missing, sizeof missing, "%s", e);
    if (missing[0]) {
      printf("SKIP %s: this ffmpeg has no %s encoder\n", k->name, missing);
      skipped++;
      continue;
    }
    int w = k->w ? k->w : 160, h = k->h ? k->h : 120;
    /* raw_small is the 80 × 60 second stream, or the case's own size */
    if (make_inputs(w, h) != 0)
      continue;
    char out[600], tmp[640];
    mt_path(out, sizeof out, k->name);
    snprintf(tmp, sizeof tmp, "%s.src.mov", out);
    int ok = 1;
    if (k->pre) {
      char *a = expand(k->pre, k, tmp, out);
      ok = mt_run_ffmpeg(a) == 0;
      free(a);
    }
    if (ok) {
      char *a = expand(k->args, k, tmp, out);
      ok = mt_run_ffmpeg(a) == 0;
      free(a);
    }
    if (!ok) {
      AD_CHECK_MSG(0, "%s: ffmpeg could not make it", k->name);
      continue;
    }
    ran++;
    if (refusal(k->name)) {
      AdVideo *v = NULL;
      AdError err;
      AdStatus st = ad_video_open(out, NULL, &v, &err);
      AD_CHECK_MSG(st == AD_ERR_PARSE && strstr(err.message, refusal(k->name)) &&
                       strstr(err.message, out),
                   "%s: not refused as it should be (%s)", k->name,
                   st == AD_OK ? "opened" : err.message);
      printf("  %-22s refused: %s\n", k->name, st == AD_OK ? "(opened)" : err.message);
      ad_video_free(v);
      continue;
    }
    long frames = k->frames ? k->frames : N;
    check_info(k, out, frames, w, h);
    /* under the memory checker (ARMDYN_TRACK_QUICK, scripts/test.sh): one
     * random-order pass instead of the six orders */
    long wrong = getenv("ARMDYN_TRACK_QUICK") ? check_random(out, frames, k->offset)
                                              : mt_check_all_frames(out, frames, k->offset);
    AD_CHECK_MSG(wrong == 0, "%s: %ld reads not their frame", k->name, wrong);
    if (!getenv("ARMDYN_TRACK_QUICK") || strstr(k->name, "odd") || strstr(k->name, "4444"))
      check_cache_and_proxy(k, out, frames, w, h); /* the proxy's fixes, under valgrind too */
  }
  printf("%d files checked, %d skipped (encoder absent)\n", ran, skipped);
  AD_CHECK_MSG(ran + skipped > 0, "no case named %s", only ? only : "");
}

int main(int argc, char **argv)
{
  only_case = argc > 1 ? argv[1] : getenv("ARMDYN_MATRIX_ONLY");
  if (!mt_ffmpeg()) {
    printf("SKIP: the ffmpeg program is not installed\n");
    return AD_TEST_SKIP;
  }
  mt_path(raw_main, sizeof raw_main, "main.rgb");
  mt_path(png_path, sizeof png_path, "cover.png");
  mt_path(srt_path, sizeof srt_path, "sub.srt");
  FILE *f = fopen(srt_path, "w");
  if (!f || mt_write_raw(raw_main, 160, 120, N, 0) != 0)
    return 1;
  fprintf(f, "1\n00:00:00,000 --> 00:00:01,000\nclap\n");
  fclose(f);
  char args[1400];
  snprintf(args, sizeof args,
           "-f rawvideo -pix_fmt rgb24 -s 160x120 -i '%s' -frames:v 1 -vf hflip '%s'", raw_main,
           png_path);
  if (mt_run_ffmpeg(args) != 0)
    return 1;
  AD_TEST_RUN(test_matrix);
  mt_cleanup();
  return ad_test_finish();
}
