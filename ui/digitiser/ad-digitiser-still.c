/* ad-digitiser-still.c — the still run after an accepted position (see
 * the header: why, and the rule). */
#include "config.h"

#include "ad-digitiser-still.h"

#include "ad-digitiser-geometry.h"

#include "armdyn/track.h"

#include <gio/gio.h>
#include <glib/gi18n.h>
#include <math.h>

/* The blob under the accepted position: its centre within the blob's
 * radius + ANCHOR_SLACK_PX of it (a marker of a merged blob lies off the
 * blob's centre, up to a ball's radius). */
#define ANCHOR_SEARCH_PX 12.0
#define ANCHOR_SLACK_PX 1.0
/* In the following frames the blob is looked for this far around its
 * first centre (a little more than the tolerance, so that a blob that
 * moved is found, and ends the run). */
#define SEARCH_PX 3.0
/* The blob must also keep its size and shape: a ball coming to touch it,
 * or one of a merged pair moving inside it, changes them. */
#define RADIUS_TOL 0.1 /* of its radius */
#define CIRCULARITY_TOL 0.05
/* A blob at least this good (ad_blob_find's quality) is one clean ball,
 * as for the snap of a click. */
#define MIN_QUALITY 0.5
/* … and the marker itself when the accepted position is this close to its
 * centre: on the ball (radius 3 px and more in the demo; a click there
 * snaps to its centre). Farther, it is a neighbour's ball beside a marker
 * hidden or merged — two balls' centres are two radii apart or the balls
 * merge. */
#define ON_BALL_PX 2.0
/* A blob this round (circularity) is one ball; two merged balls are
 * elongated (HA1 and WRR in the demo's static trial, camera 2: 0.35). */
#define ROUND 0.8
/* A point placed by hand where it is hidden: the balls around it that
 * tell whether the posture is held. */
#define MAX_ANCHORS 6
#define HIDDEN_SEARCH_PX 16.0 /* WRU: HA3 12.3 px, WRR and HA1 merged 6.5 px */
#define HIDDEN_TOL_PX 1.0

/* A frame that may be carried: nothing stored there yet. */
static gboolean open_cell(const AdDigCell *cell)
{
  return cell->state == AD_DIG_EMPTY || cell->state == AD_DIG_UNCERTAIN;
}

static gboolean read_frame(AdFrameCache *cache, long vf, AdImage8 *img, GError **error)
{
  AdError err;
  if (ad_frame_cache_get_grey(cache, vf, img, &err) == AD_OK)
    return TRUE;
  g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
  return FALSE;
}

/* The blob nearest to (u, v) within r px, or FALSE. */
static gboolean nearest_blob(const AdImage8 *img, double u, double v, double r, AdBlob *b)
{
  AdBlobOptions opt = ad_blob_default_options();
  int found = 0;
  return ad_blob_snap(b, &found, img, u, v, r, &opt, NULL) == AD_OK && found;
}

/* Another marker's point lies on blob b. */
static gboolean taken_blob(const AdBlob *b, const double *taken_uv, int n_taken)
{
  for (int i = 0; taken_uv && i < n_taken; i++)
    if (isfinite(taken_uv[2 * i]) && isfinite(taken_uv[2 * i + 1]) &&
        hypot(taken_uv[2 * i] - b->u_px, taken_uv[2 * i + 1] - b->v_px) <= b->radius_px + 1.0)
      return TRUE;
  return FALSE;
}

/* The blob in frame img that continues anchor a: within SEARCH_PX of its
 * centre, moved at most AD_DIG_STILL_TOL_PX, of the same size and shape. */
static gboolean still_blob(const AdImage8 *img, const AdBlob *a, AdBlob *b)
{
  return nearest_blob(img, a->u_px, a->v_px, SEARCH_PX, b) &&
         hypot(b->u_px - a->u_px, b->v_px - a->v_px) <= AD_DIG_STILL_TOL_PX &&
         fabs(b->radius_px - a->radius_px) <= RADIUS_TOL * a->radius_px &&
         fabs(b->circularity - a->circularity) <= CIRCULARITY_TOL;
}

/* The same for a ball beside a hidden point placed by hand: only its
 * centre, within HIDDEN_TOL_PX (the demo's static videos change the balls'
 * size and shape at each key frame, every 60 frames, with nothing moving;
 * the arm moving shifts them more). */
static gboolean still_centre(const AdImage8 *img, const AdBlob *a, AdBlob *b)
{
  return nearest_blob(img, a->u_px, a->v_px, SEARCH_PX, b) &&
         hypot(b->u_px - a->u_px, b->v_px - a->v_px) <= HIDDEN_TOL_PX;
}

int ad_dig_still_carry_open(const guint8 *open, int nf, AdFrameCache *cache, int sync_offset,
                            int c, int k, int from, int direction, double u_px, double v_px,
                            const double *taken_uv, int n_taken, gboolean hand,
                            GArray *edits, GCancellable *cancel, GError **error)
{
  if (!open || !cache || !edits || !isfinite(u_px) || !isfinite(v_px))
    return 0;
  const AdVideoInfo *info = ad_frame_cache_info(cache);
  long vf0 = (long)from + sync_offset;
  if (from < 0 || from >= nf || vf0 < 0 || vf0 >= info->n_frames)
    return 0;
  AdImage8 *img = ad_image8_new(info->width, info->height, 0);
  if (!img) {
    g_set_error_literal(error, G_IO_ERROR, G_IO_ERROR_FAILED, _("out of memory for the frame"));
    return -1;
  }
  int n = 0, na = 0;
  AdBlob anchor[MAX_ANCHORS], b;
  gboolean alive[MAX_ANCHORS] = {FALSE};
  gboolean clean = FALSE, hidden = FALSE;
  if (!read_frame(cache, vf0, img, error)) {
    n = -1;
  } else {
    AdBlob b0;
    gboolean on = nearest_blob(img, u_px, v_px, ANCHOR_SEARCH_PX, &b0) &&
                  hypot(b0.u_px - u_px, b0.v_px - v_px) <= b0.radius_px + ANCHOR_SLACK_PX;
    gboolean taken = on && taken_blob(&b0, taken_uv, n_taken);
    /* By hand, a faint blob under the point (quality under MIN_QUALITY:
     * MC5's visible sliver in the demo, gone at a key frame) is no ball
     * of its own: it is hidden. */
    if (on && !taken && !(hand && b0.quality < MIN_QUALITY)) {
      /* Its own ball (clean: its centre) or a merged blob it is part of. */
      anchor[na++] = b0;
      clean = b0.quality >= MIN_QUALITY && hypot(b0.u_px - u_px, b0.v_px - v_px) <= ON_BALL_PX;
    } else if (on && !hand && !(b0.quality >= MIN_QUALITY && b0.circularity >= ROUND)) {
      /* Another marker's clean round ball: this marker is hidden by it (or
       * misplaced), and nothing in the image says whether it stays (HA3
       * beside HA1 in the demo's dynamic trial moved 1-2 px inside HA1's
       * still ball). A merged blob of two balls (elongated) is carried. */
      anchor[na++] = b0;
    } else if (hand) {
      /* Placed by hand where it is hidden (H on a static trial: the
       * posture is held, so is the marker): on another marker's ball or
       * off every ball — the demo's ELM, WRU and MC5, hidden by the arm in
       * camera 2, lie 3.9-6.2 px from ELL's, WRR's and HA2's balls. Held
       * while any ball within HIDDEN_SEARCH_PX stays (WRR and HA1's merged
       * blob splits at a key frame), moved by that ball's shift. */
      size_t found = 0;
      AdBlobOptions opt = ad_blob_default_options();
      if (ad_blob_find(anchor, MAX_ANCHORS, &found, img, u_px, v_px, HIDDEN_SEARCH_PX, &opt,
                       NULL) == AD_OK)
        na = (int)MIN(found, (size_t)MAX_ANCHORS);
      hidden = TRUE;
    }
  }
  for (int i = 0; i < na; i++)
    alive[i] = TRUE;
  direction = direction >= 0 ? 1 : -1;
  for (int f = from + direction; n >= 0 && na > 0 && f >= 0 && f < nf; f += direction) {
    long vf = (long)f + sync_offset;
    if (!open[f] || vf < 0 || vf >= info->n_frames)
      break;
    if (g_cancellable_set_error_if_cancelled(cancel, error) || !read_frame(cache, vf, img, error)) {
      n = -1;
      break;
    }
    /* The first anchor still there gives the shift. */
    int first = -1;
    AdBlob bf = {0};
    for (int i = 0; i < na; i++) {
      if (!alive[i])
        continue;
      alive[i] = hidden ? still_centre(img, &anchor[i], &b) : still_blob(img, &anchor[i], &b);
      if (alive[i] && first < 0) {
        first = i;
        bf = b;
      }
    }
    if (first < 0)
      break;
    /* A clean blob is the marker: its centre. Else the marker keeps its
     * place beside or in it. */
    AdDigEdit e = {c, k, f,
                   {AD_DIG_TRACKED, u_px + bf.u_px - anchor[first].u_px,
                    v_px + bf.v_px - anchor[first].v_px}};
    if (clean)
      e.cell = (AdDigCell){AD_DIG_TRACKED, bf.u_px, bf.v_px};
    g_array_append_val(edits, e);
    n++;
  }
  ad_image8_free(img);
  return n;
}

guint8 *ad_dig_still_open_frames(const AdDigitiserModel *m, int c, int k)
{
  int nf = ad_digitiser_model_n_frames(m);
  guint8 *open = g_malloc0((gsize)MAX(1, nf));
  for (int f = 0; f < nf; f++)
    open[f] = open_cell(ad_digitiser_model_get(m, c, k, f)) ? 1 : 0;
  return open;
}

int ad_dig_still_carry(const AdDigitiserModel *m, AdFrameCache *cache, int sync_offset, int c,
                       int k, int from, int direction, double u_px, double v_px, GArray *edits,
                       GError **error)
{
  if (!m)
    return 0;
  g_autofree guint8 *open = ad_dig_still_open_frames(m, c, k);
  int n_taken = 0;
  g_autofree double *taken = ad_dig_taken_points(m, c, k, from, &n_taken);
  return ad_dig_still_carry_open(open, ad_digitiser_model_n_frames(m), cache, sync_offset, c, k,
                                 from, direction, u_px, v_px, taken, n_taken, FALSE, edits,
                                 NULL, error);
}
