/* track_eval.h — runs the tracker over a rendered scene (track_scene.h)
 * and scores it against the truth: the share of fully visible
 * marker-frames tracked within 1 px with no click after the seeds
 * (DESIGN §6), and the confident positions more than 3 px off (none
 * allowed), counted apart for frames where a marker is hidden or touches
 * another blob. Header-only test support. */
#ifndef ARMDYN_TESTS_TRACK_EVAL_H
#define ARMDYN_TESTS_TRACK_EVAL_H

#include <stdio.h>
#include <time.h>

#include "armdyn/track.h"
#include "track_scene.h"

typedef struct {
  size_t visible;       /* fully visible marker-frames (seed frames excluded) */
  size_t good;          /* of those, TRACKED within 1 px */
  size_t visible_arm, good_arm; /* the same for the 9 arm markers alone (not the crossing pair) */
  size_t uncertain, lost; /* of those */
  size_t confident_off; /* TRACKED more than 3 px off, any frame */
  size_t confident_off_hidden; /* of those, while hidden or touching another blob */
  size_t hidden_tracked;/* TRACKED while fully hidden */
  double worst_px;      /* largest error of a TRACKED visible marker-frame */
  double seconds;       /* time in ad_tracker_step */
  size_t clicks;        /* re-seeds of stopped markers (reseed runs) */
  size_t frames;        /* frames stepped */
} TeScore;

/* Tracks camera k of the scene from its first (backward: last) frame.
 * dlt: NULL, or the two cameras' DLT for stereo help: the tracker is then
 * given the other camera's marker positions (its truth with 0.2 px noise,
 * as a good track of that camera would be: none where the marker is
 * hidden there). Seeds: each marker at its first
 * fully visible frame, 0.6 px off the truth like a click; with reseed,
 * also a marker the tracker stopped, at its next fully visible frame (a
 * click, counted). */
static inline TeScore te_run(TsScene *s, int k, int backward, const AdTrackerOptions *o,
                             const AdDltCamera *dlt, int reseed, AdImage8 *img)
{
  TeScore sc = {0};
  size_t n = s->n_markers, nf = s->c.n_frames;
  AdTracker *t = ad_tracker_new(n, o);
  if (!t)
    return sc;
  if (dlt)
    ad_tracker_set_stereo(t, &dlt[k], &dlt[1 - k], NULL);
  if (!s->c.no_clusters)
    ad_tracker_set_clusters(t, s->cluster, NULL);
  int seeded[TS_MAX_MARKERS] = {0}, st[TS_MAX_MARKERS], st_o[TS_MAX_MARKERS];
  double truth[2 * TS_MAX_MARKERS], other[2 * TS_MAX_MARKERS];
  AdTrackPoint p[TS_MAX_MARKERS];
  for (size_t i = 0; i < nf; i++) {
    long f = backward ? (long)(nf - 1 - i) : (long)i;
    ts_render(s, k, f, img, truth, st);
    if (dlt) {
      ts_render(s, 1 - k, f, NULL, other, st_o);
      for (size_t m = 0; m < n; m++) {
        if (st_o[m] == TS_HIDDEN)
          other[2 * m] = other[2 * m + 1] = NAN;
        other[2 * m] += 0.2 * ad_rng_gauss(&s->rng);
        other[2 * m + 1] += 0.2 * ad_rng_gauss(&s->rng);
      }
    }
    int seed_now[TS_MAX_MARKERS] = {0};
    for (size_t m = 0; m < n; m++)
      if (st[m] == TS_VISIBLE && (!seeded[m] || (reseed && !ad_tracker_active(t, m)))) {
        sc.clicks += seeded[m];
        ad_tracker_seed(t, m, truth[2 * m] + 0.6, truth[2 * m + 1] - 0.3, NULL);
        seeded[m] = seed_now[m] = 1;
      }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    ad_tracker_step(t, img, f, dlt ? other : NULL, p, NULL);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    sc.seconds += (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    sc.frames++;
    for (size_t m = 0; m < n; m++) {
      if (seed_now[m] || !seeded[m])
        continue;
      double e = hypot(p[m].u_px - truth[2 * m], p[m].v_px - truth[2 * m + 1]);
      int tracked = p[m].state == AD_TRACK_TRACKED;
      if (tracked && !(e <= 3.0)) {
        sc.confident_off++;
        if (st[m] != TS_VISIBLE)
          sc.confident_off_hidden++;
        if (getenv("TRACK_TEST_VERBOSE"))
          printf("    frame %ld marker %zu: tracked %.2f px off (status %d)\n", f, m, e, st[m]);
      }
      if (getenv("TRACK_TEST_MARKER") && (int)m == atoi(getenv("TRACK_TEST_MARKER")))
        printf("    frame %ld marker %zu: status %d state %d flags %#x at %.2f %.2f truth %.2f %.2f "
               "pred %.2f %.2f r %.2f q %.2f\n", f, m, st[m], p[m].state, p[m].flags, p[m].u_px,
               p[m].v_px, truth[2 * m], truth[2 * m + 1], p[m].predicted_u_px,
               p[m].predicted_v_px, p[m].radius_px, p[m].quality);
      if (tracked && st[m] == TS_HIDDEN)
        sc.hidden_tracked++;
      if (st[m] != TS_VISIBLE)
        continue;
      sc.visible++;
      if (tracked && e <= 1.0)
        sc.good++;
      if (m < s->n_arm) {
        sc.visible_arm++;
        if (tracked && e <= 1.0)
          sc.good_arm++;
      }
      if (tracked)
        sc.worst_px = fmax(sc.worst_px, e);
      if (p[m].state == AD_TRACK_UNCERTAIN)
        sc.uncertain++;
      if (p[m].state == AD_TRACK_LOST)
        sc.lost++;
      if (getenv("TRACK_TEST_VERBOSE") && !(tracked && e <= 1.0))
        printf("    frame %ld marker %zu: state %d flags %#x err %.2f\n", f, m, p[m].state,
               p[m].flags, e);
    }
  }
  ad_tracker_free(t);
  return sc;
}

static inline double te_share(const TeScore *s)
{
  return s->visible ? (double)s->good / (double)s->visible : 0.0;
}

static inline double te_share_arm(const TeScore *s)
{
  return s->visible_arm ? (double)s->good_arm / (double)s->visible_arm : 0.0;
}

static inline void te_print(const char *label, const TeScore *s)
{
  printf("  %-36s %5zu visible marker-frames: %6.2f %% within 1 px (arm's 9: %6.2f %%), %zu "
         "uncertain, %zu lost, %zu confident > 3 px (%zu hidden/near), worst tracked %.2f px, "
         "%zu clicks\n",
         label, s->visible, 100.0 * te_share(s), 100.0 * te_share_arm(s), s->uncertain, s->lost,
         s->confident_off, s->confident_off_hidden, s->worst_px, s->clicks);
}

#endif
