/* ad-frame-source.h — where a video view's pictures come from.
 *
 * An AdFrameSource is one camera's sequence of pictures of a fixed size:
 * a video through core/media's frame cache (ad-frame-source-media.c), a
 * still image (one frame), or anything a test makes up. The video view
 * (ad-video-view.h) reads frames from it in a worker thread, so `read`
 * must be thread-safe; everything else is immutable after creation.
 *
 * Pixels: frames are delivered in cairo's CAIRO_FORMAT_RGB24 layout
 * (32 bits per pixel, native-endian 0xXXRRGGBB) at the full resolution of
 * the file; pixel column i covers u ∈ [i, i + 1), row j covers
 * v ∈ [j, j + 1) (origin top-left, u right, v down, u = 0.5 the centre of
 * the first column), the convention of core/image.h and dlt.h.
 *
 * Reference counted, thread-safe ref/unref.
 */
#ifndef AD_FRAME_SOURCE_H
#define AD_FRAME_SOURCE_H

#include <gdk-pixbuf/gdk-pixbuf.h>
#include <glib.h>

G_BEGIN_DECLS

typedef struct _AdFrameSource AdFrameSource;

typedef struct {
  /* Decodes frame `index` (0 … n_frames − 1) into `rgb24`, width × height
   * pixels, `stride` bytes per row. Called from worker threads, possibly
   * two at a time: must be thread-safe. FALSE with `error` naming the
   * file, the frame and the reason. */
  gboolean (*read)(gpointer impl, long index, guint8 *rgb24, int stride, GError **error);
  /* Frees `impl` when the last reference goes; may be NULL. */
  void (*free)(gpointer impl);
  /* Optional (NULL: the view reads full frames and reduces them itself):
   * frame `index` at width × height px, scaled while it is converted (the
   * size a view shows it at), same layout as `read`; thread-safe. */
  gboolean (*read_scaled)(gpointer impl, long index, guint8 *rgb24, int stride, int width,
                          int height, GError **error);
} AdFrameSourceFuncs;

/* A source of n_frames (≥ 1) frames of width × height px (> 0) at rate_hz
 * (> 0; 0 for a still). `funcs` is copied; `impl` is passed to them. */
AdFrameSource *ad_frame_source_new(int width, int height, long n_frames, double rate_hz,
                                   const char *name, const AdFrameSourceFuncs *funcs,
                                   gpointer impl);
/* A still picture (PNG, JPEG, PGM, … anything gdk-pixbuf reads) as a
 * one-frame source; NULL with error (the file and the reason). */
AdFrameSource *ad_frame_source_new_for_image(const char *path, GError **error);
/* A video file or image sequence (media.h's ad_video_open paths) through
 * a frame cache with read-ahead. Reads the file's whole packet index: call
 * it from a worker for a long video. NULL with error naming the file and
 * the reason. */
AdFrameSource *ad_frame_source_new_for_video(const char *path, GError **error);
/* As ad_frame_source_new_for_video, and the cache also makes an intra
 * proxy of the video in the background (media.h, AdFrameCacheOptions
 * .proxy_dir, in a thread at nice 19: it takes only the CPU stepping leaves), so
 * that once it is complete a random frame decodes on its own instead of
 * from its key frame — for the digitiser, which jumps around a trial. The
 * proxy (about 1.5 MB per 1080p frame) lives in a folder of its own under
 * the user's cache folder (XDG_CACHE_HOME/armdyn) and is removed with the
 * source; ARMDYN_VIDEO_PROXY=0 in the environment turns it off. Same pixels
 * either way. */
AdFrameSource *ad_frame_source_new_for_video_with_proxy(const char *path, GError **error);
/* ad_frame_source_new_for_video in a worker thread: `done` (on the main
 * context, `owner` as its source object, `data` as its user data) calls
 * ad_frame_source_open_video_finish, which gives the source (transfer
 * full) or NULL with error, and `path` (valid while `res` is). */
void ad_frame_source_open_video(gpointer owner, const char *path, GCancellable *cancel,
                                GAsyncReadyCallback done, gpointer data);
AdFrameSource *ad_frame_source_open_video_finish(GAsyncResult *res, const char **path,
                                                 GError **error);
/* A one-frame source showing `pixbuf` (copied). */
AdFrameSource *ad_frame_source_new_for_pixbuf(GdkPixbuf *pixbuf, const char *name);

AdFrameSource *ad_frame_source_ref(AdFrameSource *s);
void ad_frame_source_unref(AdFrameSource *s); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdFrameSource, ad_frame_source_unref)

int ad_frame_source_get_width(const AdFrameSource *s);   /* px */
int ad_frame_source_get_height(const AdFrameSource *s);  /* px */
long ad_frame_source_get_n_frames(const AdFrameSource *s);
double ad_frame_source_get_rate_hz(const AdFrameSource *s); /* Hz, 0 for a still */
/* What to call it in messages: the file's name. */
const char *ad_frame_source_get_name(const AdFrameSource *s);

/* Thread-safe: decodes frame `index` (see AdFrameSourceFuncs.read);
 * G_IO_ERROR_INVALID_ARGUMENT (naming the file) for an index out of range. */
gboolean ad_frame_source_read(AdFrameSource *s, long index, guint8 *rgb24, int stride,
                              GError **error);

/* TRUE when the source reads frames at another size itself (read_scaled). */
gboolean ad_frame_source_can_scale(const AdFrameSource *s);
/* Thread-safe: frame `index` at width × height px (see
 * AdFrameSourceFuncs.read_scaled), for a source that can
 * (ad_frame_source_can_scale: a programming error otherwise). */
gboolean ad_frame_source_read_scaled(AdFrameSource *s, long index, guint8 *rgb24, int stride,
                                     int width, int height, GError **error);

/* The `impl` a source was made with when its read function is `read`, else
 * NULL (for the file that made it: which kind of source it is). */
gpointer ad_frame_source_get_impl(const AdFrameSource *s,
                                  gboolean (*read)(gpointer, long, guint8 *, int, GError **));
/* TRUE when `s` is a video opened with a proxy and the proxy is complete:
 * frames that need a seek are then decoded from it (ad-frame-source-media.c). */
gboolean ad_frame_source_has_proxy(const AdFrameSource *s);

G_END_DECLS

#endif
