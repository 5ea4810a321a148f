/* ad-frame-source-media.c — a video file (or image sequence) as a frame
 * source, through core/media's frame cache: frame-exact reads, decoded
 * ahead in the cache's own thread while the technician steps. The cache
 * converts straight into cairo's RGB24 at the size the view asks for. */
#include "config.h"

#include "ad-frame-source.h"

#include "armdyn/media.h"

#include <gio/gio.h>
#include <glib/gstdio.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/types.h>
#include <unistd.h>

typedef struct {
  AdFrameCache *cache;
  char *proxy_dir;    /* the intra proxy's own folder, or NULL */
} VideoImpl;

static void video_free(gpointer p)
{
  VideoImpl *v = p;
  ad_frame_cache_free(v->cache); /* removes the proxy file */
  if (v->proxy_dir)
    g_rmdir(v->proxy_dir);
  g_free(v->proxy_dir);
  g_free(v);
}

/* The cache converts the decoded picture straight into the cairo buffer,
 * scaled to the size asked for in the same pass: no intermediate RGB
 * frame, no copy. */
static gboolean video_read_scaled(gpointer impl, long index, guint8 *rgb24, int stride,
                                  int width, int height, GError **error)
{
  VideoImpl *v = impl;
  AdError err;
  if (ad_frame_cache_get_xrgb(v->cache, index, rgb24, stride, width, height, &err) != AD_OK) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
    return FALSE;
  }
  return TRUE;
}

static gboolean video_read(gpointer impl, long index, guint8 *rgb24, int stride, GError **error)
{
  VideoImpl *v = impl;
  const AdVideoInfo *info = ad_frame_cache_info(v->cache);
  return video_read_scaled(impl, index, rgb24, stride, info->width, info->height, error);
}

static const AdFrameSourceFuncs video_funcs = {video_read, video_free, video_read_scaled};

/* Proxy folders are named proxy-PID-XXXXXX: those of processes that are
 * gone (killed, crashed: they could not remove theirs) are removed. */
static void remove_stale_proxies(const char *base)
{
  GDir *d = g_dir_open(base, 0, NULL);
  const char *name;
  while (d && (name = g_dir_read_name(d))) {
    long pid = 0;
    if (sscanf(name, "proxy-%ld-", &pid) != 1 || pid <= 0 || pid == (long)getpid() ||
        kill((pid_t)pid, 0) == 0 || errno != ESRCH)
      continue;
    g_autofree char *dir = g_build_filename(base, name, NULL);
    GDir *sub = g_dir_open(dir, 0, NULL);
    const char *f;
    while (sub && (f = g_dir_read_name(sub))) {
      g_autofree char *file = g_build_filename(dir, f, NULL);
      g_unlink(file);
    }
    if (sub)
      g_dir_close(sub);
    g_rmdir(dir);
  }
  if (d)
    g_dir_close(d);
}

static AdFrameSource *open_video(const char *path, gboolean proxy, GError **error)
{
  AdFrameCacheOptions opt = ad_frame_cache_default_options();
  g_autofree char *proxy_dir = NULL;
  /* ARMDYN_VIDEO_PROXY=0: no proxy (short of disk space, or to compare). */
  if (proxy && g_strcmp0(g_getenv("ARMDYN_VIDEO_PROXY"), "0") != 0) {
    /* A folder of its own: several sources may proxy the same file. */
    g_autofree char *base = g_build_filename(g_get_user_cache_dir(), "armdyn", NULL);
    g_autofree char *leaf = g_strdup_printf("proxy-%ld-XXXXXX", (long)getpid());
    g_autofree char *tmpl = g_build_filename(base, leaf, NULL);
    if (g_mkdir_with_parents(base, 0700) == 0) {
      remove_stale_proxies(base);
      proxy_dir = g_mkdtemp(tmpl) ? g_steal_pointer(&tmpl) : NULL;
    }
    opt.proxy_dir = proxy_dir; /* none when the folder cannot be made: slower, same pixels */
    opt.proxy_nice = 19; /* stepping first: the proxy takes what CPU is left */
    opt.ahead_nice = 5;  /* the frame asked for and the drawing before the read-ahead */
    opt.view_idle_ms = 500; /* a jump: its neighbours from the reduced proxy, full size when idle */
  }
  AdFrameCache *cache = NULL;
  AdError err;
  if (ad_frame_cache_open(path, &opt, &cache, &err) != AD_OK) {
    if (proxy_dir)
      g_rmdir(proxy_dir);
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
    return NULL;
  }
  const AdVideoInfo *info = ad_frame_cache_info(cache);
  VideoImpl *v = g_new0(VideoImpl, 1);
  v->cache = cache;
  v->proxy_dir = g_steal_pointer(&proxy_dir);
  g_autofree char *base = g_path_get_basename(path);
  return ad_frame_source_new(info->width, info->height, info->n_frames, info->rate_hz, base,
                             &video_funcs, v);
}

gboolean ad_frame_source_has_proxy(const AdFrameSource *s)
{
  VideoImpl *v = ad_frame_source_get_impl(s, video_read);
  return v && ad_frame_cache_has_proxy(v->cache);
}

AdFrameSource *ad_frame_source_new_for_video(const char *path, GError **error)
{
  return open_video(path, FALSE, error);
}

AdFrameSource *ad_frame_source_new_for_video_with_proxy(const char *path, GError **error)
{
  return open_video(path, TRUE, error);
}

/* ---- opened in a worker ------------------------------------------------- */

static void open_thread(GTask *task, gpointer obj, gpointer data, GCancellable *c)
{
  GError *error = NULL;
  AdFrameSource *s = open_video(data, FALSE, &error);
  if (s)
    g_task_return_pointer(task, s, (GDestroyNotify)ad_frame_source_unref);
  else
    g_task_return_error(task, error);
}

void ad_frame_source_open_video(gpointer owner, const char *path, GCancellable *cancel,
                                GAsyncReadyCallback done, gpointer data)
{
  GTask *task = g_task_new(owner, cancel, done, data);
  g_task_set_task_data(task, g_strdup(path), g_free);
  g_task_run_in_thread(task, open_thread);
  g_object_unref(task);
}

AdFrameSource *ad_frame_source_open_video_finish(GAsyncResult *res, const char **path,
                                                 GError **error)
{
  if (path)
    *path = g_task_get_task_data(G_TASK(res));
  return g_task_propagate_pointer(G_TASK(res), error);
}
