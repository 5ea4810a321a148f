/* test_tracker_reacquire.c — automatic re-acquisition of a stopped marker
 * (tracker_reacquire.c): three markers of one rigid cluster (a triangle
 * with 12–14 px sides) drift across a 144 × 72 image, turning in it;
 * marker C is hidden for 6–40 frames and comes back. Drawn here (8 × 8
 * supersampled discs, Gaussian edge blur, a sloping background, noise,
 * 8-bit: track_discs.h). Truth: the drawn centres; the tracker is seeded
 * once, 0.3 px off, on the first frame, and never clicked again.
 *
 * Asserted over the matrix (hidden 6 / 15 / 40 frames × turn 0 / 0.012 rad
 * per frame × noise 0 / 4 × two directions, 24 passes):
 *  - C is TRACKED within 0.5 px again at most relock_frames + 3 frames
 *    after it is back, and in ≥ 95 % of the frames after that;
 *  - where it had stopped (SEARCHING: hidden 15 and 40 frames) its first
 *    relock_frames − 1 visible frames are gaps (LOST), the first TRACKED
 *    one is RELOCKED;
 *  - no TRACKED position more than 1 px off, for any marker, in any pass,
 *    and C never TRACKED while it is hidden;
 *  - a blob of C's size and contrast that is not C — an unseeded fourth
 *    marker of the segment 4.5 px from C's place, while C stays hidden, or
 *    a still spot of the background that C's predicted place sweeps over —
 *    never makes C TRACKED (and no marker is TRACKED > 3 px off);
 *  - without the cluster C is STOPPED and never found again (what the
 *    first bar owes to the cluster's re-acquisition); with relock_frames 0
 *    it is never SEARCHING nor RELOCKED.
 * ARMDYN_TRACK_QUICK=1 (valgrind): the matrix's passes hidden 6 and 40
 * frames, turning, noise 4, both directions (4 of 24: a re-lock with and
 * without SEARCHING each way); the other checks whole. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "track_discs.h"

#define W 144
#define H 72
#define N_FRAMES 90
#define HIDE_FROM 25

static int failures;

#define CHECK(cond, ...)                                                                       \
  do {                                                                                         \
    if (!(cond)) {                                                                             \
      failures++;                                                                              \
      fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond);                \
      fprintf(stderr, __VA_ARGS__);                                                            \
      fputc('\n', stderr);                                                                     \
    }                                                                                          \
  } while (0)

typedef struct {
  int hidden;      /* frames C is hidden from HIDE_FROM (N_FRAMES: for good) */
  double turn;     /* rad per frame */
  double noise;    /* grey levels */
  int dir;         /* ±1: drifting right or left */
  int decoy;       /* 1: an unseeded 4th marker near C; 2: a still background spot */
  int clusters;    /* 0: no cluster set */
  int relock;      /* relock_frames */
} Case;

typedef struct {
  int back_at;     /* first frame C is TRACKED within 0.5 px after it is back, -1 */
  int after, good; /* frames from then on, and TRACKED within 0.5 px among them */
  int off, off3;   /* TRACKED > 1 px, > 3 px off (any marker, any frame) */
  int c_tracked_hidden, searching, stopped, gap_ok, relocked_first;
} Result;

/* The three markers (and the decoy) at frame f. */
static void place(const Case *c, int f, double *uv)
{
  static const double ofs[4][2] = {{0, -8}, {7, 5}, {-7, 5}, {-11.5, 5}};
  double cu = c->dir > 0 ? 30 + 0.8 * f : 114 - 0.8 * f, cv = 34 + 0.05 * f;
  double a = c->turn * f, ca = cos(a), sa = sin(a);
  for (int k = 0; k < 4; k++) {
    uv[2 * k] = cu + ca * ofs[k][0] - sa * ofs[k][1];
    uv[2 * k + 1] = cv + sa * ofs[k][0] + ca * ofs[k][1];
  }
}

static Result run(const Case *c)
{
  Result r = {-1, 0, 0, 0, 0, 0, 0, 0, 1, 0};
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)(c->hidden * 131 + (int)(c->turn * 1e4) * 7 + (int)c->noise * 3 +
                               (c->dir > 0) + 11 * c->decoy));
  AdTrackerOptions o = ad_tracker_default_options();
  o.relock_frames = c->relock;
  AdTracker *t = ad_tracker_new(3, &o);
  if (c->clusters)
    ad_tracker_set_clusters(t, (const int[]){0, 0, 0}, NULL);
  unsigned char px[W * H];
  AdImage8 img = {W, H, px};
  TdScene sc = {W, H, 40, 0.15, 0.1, 150, 0.6, c->noise, 1};
  const double rad[5] = {2.0, 2.0, 2.0, 2.0, 2.0};
  int back = HIDE_FROM + c->hidden;
  for (int f = 0; f < N_FRAMES; f++) {
    double uv[10];
    place(c, f, uv);
    int c_vis = f < HIDE_FROM || f >= back;
    /* Drawn: A, B, C when visible, then the decoy. */
    double d[10];
    size_t n = 0;
    for (int k = 0; k < 3; k++)
      if (k < 2 || c_vis)
        d[2 * n] = uv[2 * k], d[2 * n + 1] = uv[2 * k + 1], n++;
    if (c->decoy == 1 && f >= HIDE_FROM)
      d[2 * n] = uv[6], d[2 * n + 1] = uv[7], n++;
    if (c->decoy == 2) { /* where C's place is at frame HIDE_FROM + 20 */
      double u2[10];
      place(c, HIDE_FROM + 20, u2);
      d[2 * n] = u2[4], d[2 * n + 1] = u2[5], n++;
    }
    td_draw(px, &sc, n, d, rad, &rng);
    if (f == 0)
      for (int k = 0; k < 3; k++)
        ad_tracker_seed(t, (size_t)k, uv[2 * k] + 0.3, uv[2 * k + 1] - 0.2, NULL);
    AdTrackPoint p[3];
    if (ad_tracker_step(t, &img, f, NULL, p, NULL) != AD_OK) {
      r.off++, r.off3++;
      break;
    }
    for (int k = 0; k < 3; k++) {
      double e = hypot(p[k].u_px - uv[2 * k], p[k].v_px - uv[2 * k + 1]);
      if (f > 0 && p[k].state == AD_TRACK_TRACKED && !(e <= 1.0))
        r.off++;
      if (f > 0 && p[k].state == AD_TRACK_TRACKED && !(e <= 3.0))
        r.off3++;
    }
    const AdTrackPoint *q = &p[2];
    double e = hypot(q->u_px - uv[4], q->v_px - uv[5]);
    int good = q->state == AD_TRACK_TRACKED && e <= 0.5;
    r.searching |= (q->flags & AD_TRACK_FLAG_SEARCHING) != 0;
    r.stopped |= (q->flags & AD_TRACK_FLAG_STOPPED) != 0;
    if (!c_vis && q->state == AD_TRACK_TRACKED)
      r.c_tracked_hidden++;
    if (f >= back && r.back_at < 0 && q->state == AD_TRACK_TRACKED) {
      r.relocked_first = (q->flags & AD_TRACK_FLAG_RELOCKED) != 0;
      /* The frames of C back before it: gaps, not positions. */
      r.gap_ok = r.searching ? f - back >= c->relock - 1 : 1;
    }
    if (f >= back && r.back_at < 0 && good)
      r.back_at = f;
    if (r.back_at >= 0) {
      r.after++;
      r.good += good;
    }
  }
  ad_tracker_free(t);
  return r;
}

static void test_matrix(void)
{
  const int hidden[] = {6, 15, 40};
  const double turn[] = {0.0, 0.012}, noise[] = {0.0, 4.0};
  const int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  int passes = 0, back_all = 0, after = 0, good = 0, worst_delay = 0;
  for (int h = 0; h < 3; h++)
    for (int a = 0; a < 2; a++)
      for (int z = 0; z < 2; z++)
        for (int dir = -1; dir <= 1; dir += 2) {
          if (quick && (h == 1 || a == 0 || z == 0))
            continue;
          Case c = {hidden[h], turn[a], noise[z], dir, 0, 1, 4};
          Result r = run(&c);
          passes++;
          int back = HIDE_FROM + c.hidden;
          CHECK(r.back_at >= 0 && r.back_at <= back + c.relock + 3,
                "hidden %d turn %.3f noise %.0f dir %d: C back at frame %d (visible from %d)",
                c.hidden, c.turn, c.noise, dir, r.back_at, back);
          CHECK(r.after > 0 && r.good >= 0.95 * r.after,
                "hidden %d turn %.3f noise %.0f dir %d: %d of %d frames after", c.hidden, c.turn,
                c.noise, dir, r.good, r.after);
          CHECK(r.off == 0, "hidden %d turn %.3f noise %.0f dir %d: %d TRACKED > 1 px off",
                c.hidden, c.turn, c.noise, dir, r.off);
          CHECK(r.c_tracked_hidden == 0, "hidden %d: C TRACKED while hidden", c.hidden);
          if (c.hidden >= 15) {
            CHECK(r.searching && !r.stopped, "hidden %d turn %.3f: C searching %d, stopped %d",
                  c.hidden, c.turn, r.searching, r.stopped);
            CHECK(r.gap_ok && r.relocked_first,
                  "hidden %d turn %.3f noise %.0f dir %d: gaps before the re-lock %d, RELOCKED %d",
                  c.hidden, c.turn, c.noise, dir, r.gap_ok, r.relocked_first);
          }
          back_all += r.back_at >= 0;
          if (r.back_at >= 0 && r.back_at - back > worst_delay)
            worst_delay = r.back_at - back;
          after += r.after;
          good += r.good;
        }
  printf("re-acquisition: C back in %d of %d passes, at most %d frames after it shows again; "
         "%d of %d frames after TRACKED within 0.5 px\n", back_all, passes, worst_delay, good,
         after);
}

static void test_not_c(void)
{
  for (int dir = -1; dir <= 1; dir += 2)
    for (int z = 0; z < 2; z++) {
      /* C hidden for good, an unseeded mate 4.5 px from its place. */
      Case c = {N_FRAMES, 0.006, z * 4.0, dir, 1, 1, 4};
      Result r = run(&c);
      CHECK(r.c_tracked_hidden == 0 && r.off3 == 0,
            "unseeded mate, dir %d noise %d: C TRACKED %d times, %d > 3 px off", dir, z * 4,
            r.c_tracked_hidden, r.off3);
    }
  for (int dir = -1; dir <= 1; dir += 2) {
    /* A still spot of the background swept by C's place. */
    Case s = {N_FRAMES, 0.0, 4.0, dir, 2, 1, 4};
    Result r = run(&s);
    CHECK(r.c_tracked_hidden == 0 && r.off3 == 0,
          "still spot, dir %d: C TRACKED %d times, %d > 3 px off", dir, r.c_tracked_hidden,
          r.off3);
  }
}

static void test_without(void)
{
  /* Without the cluster: STOPPED for good. With relock_frames 0: never
   * SEARCHING (carried by its mates as before, no re-lock). */
  Case a = {15, 0.012, 0.0, 1, 0, 0, 4}, b = {40, 0.012, 0.0, 1, 0, 1, 0};
  Result ra = run(&a), rb = run(&b);
  CHECK(ra.stopped && !ra.searching && ra.back_at < 0, "no cluster: stopped %d back at %d",
        ra.stopped, ra.back_at);
  CHECK(!rb.searching && !rb.relocked_first, "relock 0: searching %d, relocked %d",
        rb.searching, rb.relocked_first);
  CHECK(ra.off == 0 && rb.off == 0, "off %d %d", ra.off, rb.off);
  AdTrackerOptions o = ad_tracker_default_options();
  AdError err = {0};
  o.relock_frames = -1;
  CHECK(ad_tracker_check_options(&o, &err) == AD_ERR_BAD_INPUT, "relock_frames -1 accepted");
}

int main(void)
{
  test_matrix();
  test_not_c();
  test_without();
  if (failures)
    fprintf(stderr, "%d checks failed\n", failures);
  return failures ? 1 : 0;
}
