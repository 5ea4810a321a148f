/* track_eval_pair.h — both cameras of a rendered scene (track_scene.h)
 * tracked together from their own images (ad_tracker_pair_step, track.h)
 * and scored per camera against the truth as te_run scores one
 * (track_eval.h); the render-and-seed step of a frame also serves
 * test_tracker_joint.c. Header-only test support. */
#ifndef ARMDYN_TESTS_TRACK_EVAL_PAIR_H
#define ARMDYN_TESTS_TRACK_EVAL_PAIR_H

#include "track_eval.h"

/* Camera k's point of marker m in frame f scored into sc. */
static inline void te_score_point(TeScore *sc, const TsScene *s, size_t m, long f,
                                  const AdTrackPoint *p, const double *truth, const int *st)
{
  double e = hypot(p->u_px - truth[2 * m], p->v_px - truth[2 * m + 1]);
  int tracked = p->state == AD_TRACK_TRACKED;
  if (tracked && !(e <= 3.0)) {
    sc->confident_off++;
    if (st[m] != TS_VISIBLE)
      sc->confident_off_hidden++;
    if (getenv("TRACK_TEST_VERBOSE"))
      printf("    frame %ld marker %zu: tracked %.2f px off (status %d)\n", f, m, e, st[m]);
  }
  if (tracked && st[m] == TS_HIDDEN)
    sc->hidden_tracked++;
  if (st[m] != TS_VISIBLE)
    return;
  sc->visible++;
  sc->good += tracked && e <= 1.0;
  if (m < s->n_arm) {
    sc->visible_arm++;
    sc->good_arm += tracked && e <= 1.0;
  }
  if (tracked)
    sc->worst_px = fmax(sc->worst_px, e);
  sc->uncertain += p->state == AD_TRACK_UNCERTAIN;
  sc->lost += p->state == AD_TRACK_LOST;
}

/* Frame f of both cameras rendered into img[k] (truth[k], st[k]: as
 * ts_render gives them), and each marker seeded in camera k at its first
 * fully visible frame there, 0.6 px off the truth like a click: seeded[k][m]
 * set, seed_now[k][m] set when that is this frame (the caller clears it). */
static inline void te_pair_render_seed(TsScene *s, AdTracker *t[2], long f, AdImage8 *img[2],
                                       double truth[2][2 * TS_MAX_MARKERS],
                                       int st[2][TS_MAX_MARKERS], int seeded[2][TS_MAX_MARKERS],
                                       int seed_now[2][TS_MAX_MARKERS])
{
  for (int k = 0; k < 2; k++) {
    ts_render(s, k, f, img[k], truth[k], st[k]);
    for (size_t m = 0; m < s->n_markers; m++)
      if (st[k][m] == TS_VISIBLE && !seeded[k][m]) {
        ad_tracker_seed(t[k], m, truth[k][2 * m] + 0.6, truth[k][2 * m + 1] - 0.3, NULL);
        seeded[k][m] = seed_now[k][m] = 1;
      }
  }
}

/* Both cameras from their first (backward: last) frame, each marker
 * seeded in each camera at its first fully visible frame there, 0.6 px
 * off the truth like a click; no click after. sc[k]: camera k's score
 * (seconds: the pair's time, in both). */
static inline void te_run_pair(TeScore sc[2], TsScene *s, int backward,
                               const AdTrackerOptions *o, const AdDltCamera dlt[2],
                               AdImage8 *img[2])
{
  memset(sc, 0, 2 * sizeof *sc);
  size_t n = s->n_markers, nf = s->c.n_frames;
  AdTracker *t[2] = {ad_tracker_new(n, o), ad_tracker_new(n, o)};
  AdTrackerPair *pair = t[0] && t[1] ? ad_tracker_pair_new(t[0], t[1]) : NULL;
  if (!pair) {
    ad_tracker_free(t[0]);
    ad_tracker_free(t[1]);
    return;
  }
  for (int k = 0; k < 2; k++) {
    ad_tracker_set_stereo(t[k], &dlt[k], &dlt[1 - k], NULL);
    if (!s->c.no_clusters)
      ad_tracker_set_clusters(t[k], s->cluster, NULL);
  }
  int seeded[2][TS_MAX_MARKERS] = {{0}}, st[2][TS_MAX_MARKERS];
  double truth[2][2 * TS_MAX_MARKERS];
  AdTrackPoint p[2][TS_MAX_MARKERS];
  for (size_t i = 0; i < nf; i++) {
    long f = backward ? (long)(nf - 1 - i) : (long)i;
    int seed_now[2][TS_MAX_MARKERS] = {{0}};
    te_pair_render_seed(s, t, f, img, truth, st, seeded, seed_now);
    const AdImage8 *frame[2] = {img[0], img[1]};
    long idx[2] = {f, f};
    AdTrackPoint *out[2] = {p[0], p[1]};
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    ad_tracker_pair_step(pair, frame, idx, out, NULL);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    for (int k = 0; k < 2; k++) {
      sc[k].seconds += dt;
      sc[k].frames++;
      for (size_t m = 0; m < n; m++)
        if (!seed_now[k][m] && seeded[k][m])
          te_score_point(&sc[k], s, m, f, &p[k][m], truth[k], st[k]);
    }
  }
  ad_tracker_pair_free(pair);
  ad_tracker_free(t[0]);
  ad_tracker_free(t[1]);
}

#endif
