/* bench-digitiser-util.c — helpers of bench-digitiser-step.c (see
 * bench-digitiser.h): the Xvfb process, a process's CPU time, the 1080p
 * test videos. Moved out of bench-digitiser.c to keep it small. */
#include "config.h"

#include "bench-digitiser.h"

#include "armdyn/media.h"

#include <dirent.h>
#include <glib/gstdio.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The X server: the Xvfb process serving $DISPLAY, or 0. */
long bench_xvfb_pid(void)
{
  const char *disp = g_getenv("DISPLAY");
  DIR *d = opendir("/proc");
  long found = 0;
  for (struct dirent *e; d && !found && (e = readdir(d));) {
    long pid = strtol(e->d_name, NULL, 10);
    if (pid <= 0)
      continue;
    g_autofree char *cf = g_strdup_printf("/proc/%ld/cmdline", pid);
    g_autofree char *cmd = NULL;
    gsize n = 0;
    if (!g_file_get_contents(cf, &cmd, &n, NULL) || !strstr(cmd, "Xvfb"))
      continue;
    /* arguments are NUL-separated: look for the display among them */
    for (gsize i = 0; disp && i < n; i += strlen(cmd + i) + 1)
      if (strcmp(cmd + i, disp) == 0)
        found = pid;
  }
  if (d)
    closedir(d);
  return found;
}

/* A process's CPU time in ms from its threads' schedstat (nanoseconds on
 * the CPU); −1 when the kernel has none. /proc/PID/stat counts in clock
 * ticks (10 ms): too coarse for the X server's few ms a step. */
static double schedstat_ms(long pid)
{
  g_autofree char *dir = g_strdup_printf("/proc/%ld/task", pid);
  GDir *d = g_dir_open(dir, 0, NULL);
  if (!d)
    return -1;
  double ns = 0;
  int n = 0;
  const char *t;
  while ((t = g_dir_read_name(d))) {
    g_autofree char *f = g_strdup_printf("%s/%s/schedstat", dir, t);
    g_autofree char *s = NULL;
    unsigned long long v = 0;
    if (g_file_get_contents(f, &s, NULL, NULL) && sscanf(s, "%llu", &v) == 1)
      ns += (double)v, n++;
  }
  g_dir_close(d);
  return n > 0 ? ns / 1e6 : -1;
}

double bench_pid_cpu_ms(long pid)
{
  if (pid <= 0)
    return 0;
  double ms = schedstat_ms(pid);
  if (ms >= 0)
    return ms;
  g_autofree char *sf = g_strdup_printf("/proc/%ld/stat", pid);
  g_autofree char *s = NULL;
  if (!g_file_get_contents(sf, &s, NULL, NULL))
    return 0;
  const char *p = strrchr(s, ')');
  unsigned long ut = 0, stt = 0;
  if (!p || sscanf(p + 2, "%*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lu %lu", &ut, &stt) != 2)
    return 0;
  return (double)(ut + stt) * 1e3 / (double)sysconf(_SC_CLK_TCK);
}

gboolean bench_write_hd_video(const char *path, int n, int phase, int gop)
{
  if (g_file_test(path, G_FILE_TEST_EXISTS))
    return TRUE;
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = 60;
  o.gop = gop;
  o.max_b_frames = 2; /* as phones and camcorders write them */
  AdVideoWriter *w = NULL;
  AdError err;
  if (ad_video_writer_open(path, 1920, 1080, &o, &w, &err) != AD_OK) {
    fprintf(stderr, "bench-digitiser: %s\n", err.message);
    return FALSE;
  }
  AdImageRGB *img = ad_image_rgb_new(1920, 1080, 0);
  for (int f = 0; f < n; f++) {
    for (int j = 0; j < 1080; j++)
      for (int i = 0; i < 1920; i++) {
        unsigned char *p = &img->pixels[((size_t)j * 1920 + (size_t)i) * 3];
        p[0] = (unsigned char)((i + 3 * f + phase) & 0xff);
        p[1] = (unsigned char)((j * 2 + f) & 0xff);
        p[2] = (unsigned char)(((i ^ j) + phase) & 0xff);
      }
    ad_video_writer_add_rgb(w, img, &err);
  }
  ad_video_writer_close(w, &err);
  ad_video_writer_free(w);
  ad_image_rgb_free(img);
  return TRUE;
}

