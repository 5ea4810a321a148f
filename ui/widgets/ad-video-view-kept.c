/* ad-video-view-kept.c — the video view's kept frames (ad-video-view.h):
 * KEPT_SLOTS converted frames, each its full-resolution surface and/or its
 * copy at a scale, the least recently used one reused; whether a kept
 * frame can be shown as it is at the view's scale, and whether the view
 * needs the full-resolution frame at all (zoomed in, or the loupe up).
 * Used by ad-video-view-frames.c (reads, read-ahead) and
 * ad-video-view-rescale.c. */
#include "config.h"

#include "ad-video-view-private.h"

void ad_video_view_clear_ahead(AdVideoView *self)
{
  for (int k = 0; k < KEPT_SLOTS; k++) {
    self->kept[k].index = -1;
    g_clear_pointer(&self->kept[k].full, cairo_surface_destroy);
    g_clear_pointer(&self->kept[k].scaled, cairo_surface_destroy);
  }
}

int ad_video_view_find_kept(AdVideoView *self, long index)
{
  for (int k = 0; k < KEPT_SLOTS; k++)
    if (self->kept[k].index == index && (self->kept[k].full || self->kept[k].scaled))
      return k;
  return -1;
}

/* The full-resolution frame is read too: zoomed in, or the loupe is up. */
gboolean ad_video_view_wants_full(AdVideoView *self)
{
  return self->scale >= 1.0 || (self->loupe_on && self->pointer_in);
}

/* Kept slot k can be shown as it is at the view's scale. */
gboolean ad_video_view_kept_fits(AdVideoView *self, int k)
{
  gboolean same = self->kept[k].scaled && self->kept[k].scale == self->scale;
  if (self->kept[k].full)
    return self->scale >= 1.0 || same || !ad_frame_source_can_scale(self->source);
  return same && !ad_video_view_wants_full(self);
}

void ad_video_view_keep(AdVideoView *self, long index, cairo_surface_t *full,
                        cairo_surface_t *scaled, double scale)
{
  int k = ad_video_view_find_kept(self, index);
  if (k < 0) {
    k = 0;
    for (int i = 1; i < KEPT_SLOTS; i++)
      if (self->kept[i].index < 0 ||
          (self->kept[k].index >= 0 && self->kept[i].used < self->kept[k].used))
        k = i;
  }
  g_clear_pointer(&self->kept[k].full, cairo_surface_destroy);
  g_clear_pointer(&self->kept[k].scaled, cairo_surface_destroy);
  self->kept[k].index = index;
  self->kept[k].full = full ? cairo_surface_reference(full) : NULL;
  self->kept[k].scaled = scaled ? cairo_surface_reference(scaled) : NULL;
  self->kept[k].scale = scale;
  self->kept[k].used = ++self->tick;
}
