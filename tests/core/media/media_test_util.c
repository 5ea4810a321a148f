/* media_test_util.c — coded frames, scratch folder and test videos for the
 * core/media tests (see media_test_util.h). */
#include "media_test_util.h"


#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned code_of(long index)
{
  unsigned check = (unsigned)((index * 7 + 3) & 15);
  return ((unsigned)index & 0xfffu) | (check << 12);
}

void mt_paint(AdImageRGB *img, long index)
{
  unsigned code = code_of(index);
  int w = img->width, h = img->height;
  for (int y = 0; y < h; y++) {
    int by = y * 4 / h;
    for (int x = 0; x < w; x++) {
      int bx = x * 4 / w;
      int bit = (code >> (by * 4 + bx)) & 1;
      int tex = (int)((x + 2 * y + 3 * index) % 32); /* 0 … 31: texture, moves */
      unsigned char v = (unsigned char)(bit ? 200 + tex : 20 + tex);
      unsigned char *p = img->pixels + 3 * ((size_t)y * (size_t)w + (size_t)x);
      p[0] = v;
      p[1] = (unsigned char)(v - (bit ? 10 : 0));
      p[2] = (unsigned char)(v + (bit ? 0 : 10));
    }
  }
}

long mt_read_grey(const AdImage8 *img)
{
  int w = img->width, h = img->height;
  unsigned code = 0;
  for (int by = 0; by < 4; by++)
    for (int bx = 0; bx < 4; bx++) {
      /* the inner half of the block */
      int x0 = bx * w / 4 + w / 16, x1 = (bx + 1) * w / 4 - w / 16;
      int y0 = by * h / 4 + h / 16, y1 = (by + 1) * h / 4 - h / 16;
      double sum = 0.0;
      long n = 0;
      for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++, n++)
          sum += img->pixels[(size_t)y * (size_t)w + (size_t)x];
      double mean = sum / (double)n;
      if (mean > 90.0 && mean < 170.0)
        return -1; /* neither black nor white: not a clean frame */
      if (mean >= 170.0)
        code |= 1u << (by * 4 + bx);
    }
  long index = (long)(code & 0xfffu);
  return code_of(index) == code ? index : -1;
}

long mt_read_rgb(const AdImageRGB *img)
{
  AdImage8 *g = ad_image8_new(img->width, img->height, 0);
  if (!g)
    return -1;
  ad_image_rgb_to_grey(g, img, NULL);
  long i = mt_read_grey(g);
  ad_image8_free(g);
  return i;
}

long mt_read_xrgb(const unsigned char *buf, int stride, int w, int h)
{
  AdImageRGB *img = ad_image_rgb_new(w, h, 0);
  if (!img)
    return -1;
  for (int y = 0; y < h; y++) {
    const uint32_t *row = (const uint32_t *)(const void *)(buf + (size_t)y * (size_t)stride);
    for (int x = 0; x < w; x++) {
      unsigned char *p = img->pixels + 3 * ((size_t)y * (size_t)w + (size_t)x);
      p[0] = (unsigned char)(row[x] >> 16);
      p[1] = (unsigned char)(row[x] >> 8);
      p[2] = (unsigned char)row[x];
    }
  }
  long i = mt_read_rgb(img);
  ad_image_rgb_free(img);
  return i;
}

static char scratch_dir[512];

const char *mt_scratch(void)
{
  if (scratch_dir[0])
    return scratch_dir;
  const char *t = getenv("TMPDIR");
  snprintf(scratch_dir, sizeof scratch_dir, "%s/armdyn-media-XXXXXX", t && *t ? t : "/tmp");
  if (!mkdtemp(scratch_dir)) {
    perror("mkdtemp");
    exit(1);
  }
  return scratch_dir;
}

void mt_cleanup(void)
{
  if (!scratch_dir[0] || getenv("ARMDYN_KEEP_SCRATCH"))
    return;
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", scratch_dir);
  if (system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", scratch_dir);
  scratch_dir[0] = '\0';
}

const char *mt_path(char *buf, size_t size, const char *name)
{
  snprintf(buf, size, "%s/%s", mt_scratch(), name);
  return buf;
}

int mt_write_video(const char *path, int w, int h, long n, const AdVideoWriterOptions *o)
{
  AdVideoWriter *wr = NULL;
  AdError err;
  if (ad_video_writer_open(path, w, h, o, &wr, &err) != AD_OK) {
    fprintf(stderr, "writer: %s\n", err.message);
    return -1;
  }
  AdImageRGB *img = ad_image_rgb_new(w, h, 0);
  int rc = 0;
  for (long i = 0; i < n && rc == 0; i++) {
    mt_paint(img, i);
    if (ad_video_writer_add_rgb(wr, img, &err) != AD_OK) {
      fprintf(stderr, "writer frame %ld: %s\n", i, err.message);
      rc = -1;
    }
  }
  if (rc == 0 && ad_video_writer_close(wr, &err) != AD_OK) {
    fprintf(stderr, "writer close: %s\n", err.message);
    rc = -1;
  }
  ad_video_writer_free(wr);
  ad_image_rgb_free(img);
  return rc;
}

const char *mt_ffmpeg(void)
{
#ifdef FFMPEG_PROGRAM
  return FFMPEG_PROGRAM[0] ? FFMPEG_PROGRAM : NULL;
#else
  return NULL;
#endif
}

int mt_run_ffmpeg(const char *args)
{
  const char *ff = mt_ffmpeg();
  if (!ff)
    return -1;
  size_t len = strlen(ff) + strlen(args) + 64;
  char *cmd = malloc(len);
  snprintf(cmd, len, "'%s' -nostdin -hide_banner -loglevel error -y %s", ff, args);
  int rc = system(cmd);
  if (rc != 0)
    fprintf(stderr, "failed: %s\n", cmd);
  free(cmd);
  return rc;
}

/* Turns a grey image by `deg` clockwise (0, 90, 180, 270). */
AdImage8 *mt_turn_grey(const AdImage8 *a, int deg)
{
  int q = deg / 90;
  AdImage8 *b = ad_image8_new(q % 2 ? a->height : a->width, q % 2 ? a->width : a->height, 0);
  for (int y = 0; y < a->height; y++)
    for (int x = 0; x < a->width; x++) {
      int u = x, v = y;
      if (q == 1) {
        u = a->height - 1 - y;
        v = x;
      } else if (q == 2) {
        u = a->width - 1 - x;
        v = a->height - 1 - y;
      } else if (q == 3) {
        u = y;
        v = a->width - 1 - x;
      }
      b->pixels[(size_t)v * (size_t)b->width + (size_t)u] =
          a->pixels[(size_t)y * (size_t)a->width + (size_t)x];
    }
  return b;
}

int mt_write_raw(const char *path, int w, int h, long n, long offset)
{
  FILE *f = fopen(path, "wb");
  AdImageRGB *img = ad_image_rgb_new(w, h, 0);
  int rc = f && img ? 0 : -1;
  for (long i = 0; i < n && rc == 0; i++) {
    mt_paint(img, i + offset);
    size_t bytes = (size_t)w * (size_t)h * 3;
    if (fwrite(img->pixels, 1, bytes, f) != bytes)
      rc = -1;
  }
  if (f && fclose(f) != 0)
    rc = -1;
  ad_image_rgb_free(img);
  if (rc != 0)
    fprintf(stderr, "cannot write %s\n", path);
  return rc;
}

int mt_have_encoder(const char *name)
{
  static char *list;
  if (!list) {
    const char *ff = mt_ffmpeg();
    if (!ff)
      return 0;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "'%s' -hide_banner -encoders 2>/dev/null", ff);
    FILE *p = popen(cmd, "r");
    if (!p)
      return 0;
    size_t cap = 1 << 16, len = 0;
    list = calloc(cap, 1);
    char line[512];
    while (list && fgets(line, sizeof line, p)) {
      /* " V....D libx264   description": the second field is the name */
      char flags[16], enc[128];
      if (sscanf(line, " %15s %127s", flags, enc) != 2 || len + strlen(enc) + 3 >= cap)
        continue;
      len += (size_t)snprintf(list + len, cap - len, " %s ", enc);
    }
    pclose(p);
    if (!list)
      return 0;
  }
  char key[160];
  snprintf(key, sizeof key, " %s ", name);
  return strstr(list, key) != NULL;
}

void mt_shuffle(long *order, long n, unsigned seed)
{
  unsigned long long s = seed * 2654435761ull + 1;
  for (long i = 0; i < n; i++)
    order[i] = i;
  for (long i = n - 1; i > 0; i--) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    long j = (long)((s >> 33) % (unsigned long long)(i + 1));
    long t = order[i];
    order[i] = order[j];
    order[j] = t;
  }
}

static long check_order(AdVideo *v, const long *order, long n, long offset, int grey,
                        const char *what)
{
  const AdVideoInfo *in = ad_video_info(v);
  AdImageRGB *rgb = ad_image_rgb_new(in->width, in->height, 0);
  AdImage8 *g = ad_image8_new(in->width, in->height, 0);
  long wrong = 0;
  for (long k = 0; k < n; k++) {
    long i = order[k];
    AdError err;
    AdStatus s = grey ? ad_video_read_grey(v, i, g, &err) : ad_video_read_rgb(v, i, rgb, &err);
    long got = s != AD_OK ? -2 : grey ? mt_read_grey(g) : mt_read_rgb(rgb);
    if (got != i + offset) {
      if (wrong < 5)
        fprintf(stderr, "%s: %s order, frame %ld: code %ld, %ld expected (%s)\n",
                ad_video_path(v), what, i, got, i + offset, s != AD_OK ? err.message : "read");
      wrong++;
    }
  }
  ad_image_rgb_free(rgb);
  ad_image8_free(g);
  return wrong;
}

long mt_check_all_frames(const char *path, long expect_frames, long offset)
{
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK) {
    fprintf(stderr, "open: %s\n", err.message);
    return expect_frames > 0 ? expect_frames : 1;
  }
  long n = ad_video_info(v)->n_frames;
  if (n != expect_frames) {
    fprintf(stderr, "%s: %ld frames, %ld expected\n", path, n, expect_frames);
    ad_video_free(v);
    return expect_frames > 0 ? expect_frames : 1;
  }
  long *order = malloc((size_t)n * sizeof *order);
  long wrong = 0;
  for (long i = 0; i < n; i++)
    order[i] = i;
  wrong += check_order(v, order, n, offset, 0, "forward");
  /* Under the memory checkers (ARMDYN_TRACK_QUICK: scripts/test.sh's
   * valgrind stage; ARMDYN_MEDIA_QUICK_READS: its sanitizer stage) each
   * read path once: in order, one random order (seeks back and ahead,
   * grey), every other frame and the skips of 13 (2.6 reads per frame
   * instead of 4.6); the normal build reads all six orders. */
  int memcheck = getenv("ARMDYN_TRACK_QUICK") != NULL ||
                 getenv("ARMDYN_MEDIA_QUICK_READS") != NULL;
  if (!memcheck) {
    for (long i = 0; i < n; i++)
      order[i] = n - 1 - i;
    wrong += check_order(v, order, n, offset, 1, "backward");
    mt_shuffle(order, n, 7);
    wrong += check_order(v, order, n, offset, 0, "random");
  }
  mt_shuffle(order, n, 11);
  wrong += check_order(v, order, n, offset, 1, "random (grey)");
  /* every other frame forwards, then skips of a GOP and more */
  long m = 0;
  for (long i = 0; i < n; i += 2)
    order[m++] = i;
  wrong += check_order(v, order, m, offset, 0, "every other");
  m = 0;
  for (long i = 0; i < n; i += 13)
    order[m++] = i;
  wrong += check_order(v, order, m, offset, 1, "skips of 13");
  free(order);
  ad_video_free(v);
  return wrong;
}
