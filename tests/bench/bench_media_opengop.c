/* bench-media-opengop — seeks in an open-GOP H.264 file with a single IDR
 * (a camcorder's or broadcast recorder's long GOPs: x264 open-gop, keyint
 * 250, scene cuts off), where seeks start at the recovery points
 * (h264_keys.c, video_decode.c) instead of the IDR at frame 0. Makes the
 * file with the ffmpeg program (640 × 480, 30 Hz) unless one is given, then
 * times the first open (the packet index, key kinds included), random
 * reads each after a seek (every read goes to a frame of another group),
 * and one backward pass over the whole file. Wall time and the process's
 * CPU time (libav's frame threads included: the decoder used after a
 * recovery-point seek is single-threaded, the one from the IDR is not).
 * Not a test: it prints.
 *   usage: bench-media-opengop [FILE | FRAMES]   (default 1800 frames, 60 s) */
#include "armdyn/media.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now_s(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double cpu_s(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static AdStatus count_frame(void *user, long index, const AdImage8 *g, AdError *err)
{
  (void)index;
  (void)g;
  (void)err;
  ++*(long *)user;
  return AD_OK;
}

int main(int argc, char **argv)
{
  char path[512];
  long frames = 1800;
  if (argc > 1 && strchr(argv[1], '.')) {
    snprintf(path, sizeof path, "%s", argv[1]);
  } else {
    if (argc > 1)
      frames = atol(argv[1]);
    const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    snprintf(path, sizeof path, "%s/bench-opengop-%ld.mp4", tmp, (long)getpid());
    char cmd[1400];
    snprintf(cmd, sizeof cmd,
             "ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc2=size=640x480:rate=30 "
             "-frames:v %ld -c:v libx264 -preset veryfast -crf 20 -x264-params "
             "open-gop=1:keyint=250:min-keyint=250:scenecut=0:bframes=3 %s", frames, path);
    if (system(cmd) != 0) {
      fprintf(stderr, "bench-media-opengop: ffmpeg could not make %s\n", path);
      return 1;
    }
  }
  AdVideo *v = NULL;
  AdError err;
  double w0 = now_s(), c0 = cpu_s();
  if (ad_video_open(path, NULL, &v, &err) != AD_OK) {
    fprintf(stderr, "bench-media-opengop: %s\n", err.message);
    return 1;
  }
  double open_wall = now_s() - w0, open_cpu = cpu_s() - c0;
  const AdVideoInfo *info = ad_video_info(v);
  long n = info->n_frames, keys = 0;
  for (long i = 0; i < n; i++)
    keys += ad_video_frame_is_key(v, i);
  printf("%s: %ld frames %d × %d, %ld frames a seek can start at\n", path, n, info->width,
         info->height, keys);
  printf("first open (index): %.1f ms wall, %.1f ms CPU\n", 1e3 * open_wall, 1e3 * open_cpu);

  enum { READS = 40 };
  double wall[READS], cpu[READS];
  AdImageRGB *img = ad_image_rgb_new(info->width, info->height, 0);
  unsigned s = 1;
  long failed = 0, prev = -1000;
  for (int r = 0; r < READS; r++) {
    long i;
    do { /* a frame at least 300 frames from the last: always a seek */
      s = s * 1103515245u + 12345u;
      i = (long)((s >> 8) % (unsigned)n);
    } while (labs(i - prev) < 300 && n > 700);
    prev = i;
    w0 = now_s();
    c0 = cpu_s();
    failed += ad_video_read_rgb(v, i, img, &err) != AD_OK;
    wall[r] = 1e3 * (now_s() - w0);
    cpu[r] = 1e3 * (cpu_s() - c0);
  }
  qsort(wall, READS, sizeof *wall, cmp_double);
  qsort(cpu, READS, sizeof *cpu, cmp_double);
  printf("random read after a seek (%d reads, %ld failed): median %.1f ms wall / %.1f ms CPU, "
         "worst %.1f ms wall / %.1f ms CPU\n", READS, failed, wall[READS / 2], cpu[READS / 2],
         wall[READS - 1], cpu[READS - 1]);
  long got = 0;
  w0 = now_s();
  c0 = cpu_s();
  AdStatus st = ad_video_read_grey_backward(v, 0, n - 1, 64, count_frame, &got, &err);
  printf("backward pass over %ld frames (blocks of 64): %.2f s wall, %.2f s CPU%s\n", got,
         now_s() - w0, cpu_s() - c0, st == AD_OK ? "" : " (failed)");
  ad_image_rgb_free(img);
  ad_video_free(v);
  if (argc <= 1 || !strchr(argv[1], '.'))
    remove(path);
  return 0;
}
