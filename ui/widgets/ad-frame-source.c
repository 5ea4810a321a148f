/* ad-frame-source.c — the frame source behind a video view (see the
 * header): the reference-counted shell around a reader, and the still
 * image reader that needs no video decoder. */
#include "config.h"

#include "ad-frame-source.h"

#include <gio/gio.h>
#include <glib/gi18n.h>
#include <string.h>

struct _AdFrameSource {
  gatomicrefcount ref;
  int width, height; /* px */
  long n_frames;
  double rate_hz;
  char *name;
  AdFrameSourceFuncs funcs;
  gpointer impl;
};

AdFrameSource *ad_frame_source_new(int width, int height, long n_frames, double rate_hz,
                                   const char *name, const AdFrameSourceFuncs *funcs,
                                   gpointer impl)
{
  g_return_val_if_fail(width > 0 && height > 0 && n_frames >= 1 && rate_hz >= 0.0, NULL);
  g_return_val_if_fail(funcs && funcs->read, NULL);
  AdFrameSource *s = g_new0(AdFrameSource, 1);
  g_atomic_ref_count_init(&s->ref);
  s->width = width;
  s->height = height;
  s->n_frames = n_frames;
  s->rate_hz = rate_hz;
  s->name = g_strdup(name ? name : "");
  s->funcs = *funcs;
  s->impl = impl;
  return s;
}

AdFrameSource *ad_frame_source_ref(AdFrameSource *s)
{
  g_return_val_if_fail(s, NULL);
  g_atomic_ref_count_inc(&s->ref);
  return s;
}

void ad_frame_source_unref(AdFrameSource *s)
{
  if (!s || !g_atomic_ref_count_dec(&s->ref))
    return;
  if (s->funcs.free)
    s->funcs.free(s->impl);
  g_free(s->name);
  g_free(s);
}

int ad_frame_source_get_width(const AdFrameSource *s)
{
  return s->width;
}

int ad_frame_source_get_height(const AdFrameSource *s)
{
  return s->height;
}

long ad_frame_source_get_n_frames(const AdFrameSource *s)
{
  return s->n_frames;
}

double ad_frame_source_get_rate_hz(const AdFrameSource *s)
{
  return s->rate_hz;
}

const char *ad_frame_source_get_name(const AdFrameSource *s)
{
  return s->name;
}

gboolean ad_frame_source_read(AdFrameSource *s, long index, guint8 *rgb24, int stride,
                              GError **error)
{
  g_return_val_if_fail(s && rgb24 && stride >= 4 * s->width, FALSE);
  if (index < 0 || index >= s->n_frames) {
    /* Translators: file name, frame number, number of frames */
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_INVALID_ARGUMENT,
                _("%s: frame %ld is outside the video (%ld frames)"), s->name, index,
                s->n_frames);
    return FALSE;
  }
  return s->funcs.read(s->impl, index, rgb24, stride, error);
}

gboolean ad_frame_source_can_scale(const AdFrameSource *s)
{
  return s && s->funcs.read_scaled != NULL;
}

gboolean ad_frame_source_read_scaled(AdFrameSource *s, long index, guint8 *rgb24, int stride,
                                     int width, int height, GError **error)
{
  g_return_val_if_fail(s && s->funcs.read_scaled && rgb24 && width > 0 && height > 0 &&
                           stride >= 4 * width,
                       FALSE);
  if (index < 0 || index >= s->n_frames) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_INVALID_ARGUMENT,
                _("%s: frame %ld is outside the video (%ld frames)"), s->name, index,
                s->n_frames);
    return FALSE;
  }
  return s->funcs.read_scaled(s->impl, index, rgb24, stride, width, height, error);
}

/* ---- a still picture ---------------------------------------------------- */

gpointer ad_frame_source_get_impl(const AdFrameSource *s,
                                  gboolean (*read)(gpointer, long, guint8 *, int, GError **))
{
  return s && s->funcs.read == read ? s->impl : NULL;
}

static gboolean pixbuf_read(gpointer impl, long index, guint8 *rgb24, int stride, GError **error)
{
  GdkPixbuf *pb = impl;
  int w = gdk_pixbuf_get_width(pb), h = gdk_pixbuf_get_height(pb);
  int n = gdk_pixbuf_get_n_channels(pb), rs = gdk_pixbuf_get_rowstride(pb);
  const guint8 *src = gdk_pixbuf_read_pixels(pb);
  for (int j = 0; j < h; j++) {
    const guint8 *p = src + (gsize)j * (gsize)rs;
    guint32 *q = (guint32 *)(void *)(rgb24 + (gsize)j * (gsize)stride);
    for (int i = 0; i < w; i++, p += n)
      q[i] = 0xff000000u | ((guint32)p[0] << 16) | ((guint32)p[1] << 8) | p[2];
  }
  return TRUE;
}

static const AdFrameSourceFuncs pixbuf_funcs = {pixbuf_read, g_object_unref, NULL};

AdFrameSource *ad_frame_source_new_for_pixbuf(GdkPixbuf *pixbuf, const char *name)
{
  g_return_val_if_fail(GDK_IS_PIXBUF(pixbuf), NULL);
  GdkPixbuf *copy = gdk_pixbuf_copy(pixbuf);
  return ad_frame_source_new(gdk_pixbuf_get_width(copy), gdk_pixbuf_get_height(copy), 1, 0.0,
                             name, &pixbuf_funcs, copy);
}

AdFrameSource *ad_frame_source_new_for_image(const char *path, GError **error)
{
  GError *local = NULL;
  g_autoptr(GdkPixbuf) pb = gdk_pixbuf_new_from_file(path, &local);
  if (!pb) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s: %s", path, local->message);
    g_error_free(local);
    return NULL;
  }
  g_autofree char *base = g_path_get_basename(path);
  return ad_frame_source_new_for_pixbuf(pb, base);
}
