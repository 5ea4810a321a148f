/* bench-digitiser-why.c — why each review click of bench-digitiser's
 * clicks was needed (see bench-digitiser.h): the positions the tracking
 * runs offered (AdDigTrackJob's offer_func) kept by camera, marker and
 * frame, and a line per click: why the tracker was unsure or stopped,
 * what was offered (how it was made) and how far it was from the
 * reference (over the technician's 1.5 px Enter limit). */
#include "config.h"

#include "bench-digitiser.h"

#include "armdyn/track.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static GHashTable *offers; /* key (c, k, f) → AdDigOffer (the last one offered) */

static gint64 key_of(int c, int k, int f)
{
  return ((gint64)c * 64 + k) * 100000 + f;
}

void bench_why_reset(void)
{
  if (offers)
    g_hash_table_unref(offers);
  offers = g_hash_table_new_full(g_int64_hash, g_int64_equal, g_free, g_free);
}

void bench_why_offer(const AdDigOffer *o, gpointer user)
{
  (void)user;
  gint64 *key = g_new(gint64, 1);
  *key = key_of(o->camera, o->marker, o->frame);
  g_hash_table_replace(offers, key, g_memdup2(o, sizeof *o));
  if (g_getenv("BENCH_DEBUG")) /* every offer: camera, slot, frame, state, flags, how */
    fprintf(stderr,
            "OFFER c%d k%d f%d state %d flags %#x on %d %s tracker %.2f,%.2f offered %.2f,%.2f %s\n",
            o->camera, o->marker, o->frame + 1, o->state, o->flags, o->on_marker,
            o->stopped ? "stop" : "go", o->tracker_uv[0], o->tracker_uv[1], o->offered_uv[0],
            o->offered_uv[1], o->how);
}

/* The tracker's reasons in words. */
static void why(const AdDigOffer *o, const char *const *labels, char *buf, size_t n)
{
  static const struct {
    unsigned flag;
    const char *word;
  } words[] = {{AD_TRACK_FLAG_AMBIGUOUS, "two blobs"},  {AD_TRACK_FLAG_SHARED, "shared blob"},
               {AD_TRACK_FLAG_QUALITY, "size/contrast"}, {AD_TRACK_FLAG_JUMP, "jump"},
               {AD_TRACK_FLAG_EPIPOLAR, "off epipolar"}, {AD_TRACK_FLAG_REACQUIRED, "re-found"},
               {AD_TRACK_FLAG_STOPPED, "lost too long"}, {AD_TRACK_FLAG_RIGID, "cluster"},
               {AD_TRACK_FLAG_NO_BLOB, "no blob"}};
  buf[0] = '\0';
  if (o->on_marker >= 0)
    g_snprintf(buf, n, "on %s's point; ", labels[o->on_marker]);
  for (size_t i = 0; i < G_N_ELEMENTS(words); i++)
    if (o->flags & words[i].flag) {
      g_strlcat(buf, words[i].word, n);
      g_strlcat(buf, " ", n);
    }
  g_strlcat(buf, o->stopped ? "(stopped)" : "(went on)", n);
}

void bench_why_click(int c, int k, int f, double ref_u, double ref_v, const char *const *labels)
{
  gint64 key = key_of(c, k, f);
  const AdDigOffer *o = offers ? g_hash_table_lookup(offers, &key) : NULL;
  if (!o) {
    printf("  camera %d %s frame %d: no offer recorded\n", c + 1, labels[k], f + 1);
    return;
  }
  char w[160];
  why(o, labels, w, sizeof w);
  printf("  camera %d %s frame %d: %s; offered %s %.2f px off", c + 1, labels[k], f + 1, w,
         o->how, hypot(o->offered_uv[0] - ref_u, o->offered_uv[1] - ref_v));
  if (isfinite(o->tracker_uv[0]) && strcmp(o->how, "tracker") != 0)
    printf(" (tracker's %.2f px)", hypot(o->tracker_uv[0] - ref_u, o->tracker_uv[1] - ref_v));
  printf("\n");
}
