/* test_tracker_carry.c — a marker carried through a blob it shares with
 * another in one view by the other view and its rigid segment
 * (tracker_carry.c, AD_TRACK_FLAG_CARRIED), both cameras tracked together
 * (ad_tracker_pair_step).
 *
 * The scene, drawn here (4 × 4 supersampled discs of radius 2.5 px on a
 * flat background, uniform noise of σ = 1): a rigid triangle of three balls A, B, C
 * (6 cm from A to B, C 4 cm above their midpoint) turning about the
 * vertical through that midpoint, 2 m in front of two cameras 90° apart
 * (120 × 90 px, f = 600 px). In camera 1 A and B pass one behind the
 * other — their images meet, one blob for several frames — while camera
 * 2 sees them 13–18 px apart. Each ball seeded once per camera at the
 * run's first frame (the tracker learns the segment's distances while the
 * balls are apart). Truth: the projections of the balls' centres.
 *
 * The matrix: turn 0.7 and 1.0° a frame, B passing level with A or
 * 0.6 px above it in camera 1, forwards and backwards (8 runs).
 * Asserted in every run:
 *   - in camera 1's frames where A's and B's images are less than one
 *     radius apart (one blob), ≥ 60 % of A's and B's positions TRACKED
 *     within 1 px of the truth (measured: 73 % in the worst run; the old
 *     code, which has no carry: 0–43 %, all 8 runs fail);
 *   - no TRACKED position in either camera more than 3 px off (a wrong
 *     confident position is worse than a gap; the partly covered ball's
 *     own centroid is up to 1.4 px off, old code and new), none CARRIED
 *     more than 0.75 px off (measured 0.18 px).
 * And a run that starts on the merged blob (seeded there, as the
 * digitiser's runs start from stored points): taught the segment's
 * distances (ad_tracker_add_distance) it carries the merge at once (≥ 60
 * %), untaught it carries nothing (no distance is known yet).
 * And the whole triangle hidden in camera 1 for a stretch while camera 2
 * sees it, back while A and B are one blob (test_whole_segment), and the
 * same with B hidden in camera 2 too (two rays). And the short taught
 * run and a two-ray run with the DLTs given in other lab frames
 * (test_lab_frames). And A dimmed beside B (test_near).
 * Cost: 8 runs of ≤ 130 frame pairs of 120 × 90 px, 6 of 18 and 12 of
 * ≤ 74, 1.9 s CPU; ARMDYN_TRACK_QUICK=1: 2 runs, 4 short ones and 6
 * hidden, 0.5 s. */
#include "ad_test.h"

#include "armdyn/rng.h"
#include "armdyn/track.h"
#include "armdyn/vlab_cameras.h"
#include "track_pair_rig.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define W 120
#define H 90
#define NM 3
#define R 2.5
#define F_PX 600.0
#define PI 3.14159265358979323846

typedef struct {
  AdVlabCamera cam[2];
  AdDltCamera dlt[2];
  double turn_deg; /* a frame */
  double dz_m;     /* B's height against A's */
  int n_frames;
} Scene;

/* Ball k's centre at frame f, m, ground (Z up). */
static AdVec3 ball(const Scene *s, int k, int f)
{
  double th = (45.0 + s->turn_deg * f) * PI / 180.0, c = cos(th), sn = sin(th);
  double lift = 0.0002 * f; /* the whole triangle rises slowly */
  if (k == 0)
    return (AdVec3){0.03 * c, 0.03 * sn, lift};
  if (k == 1)
    return (AdVec3){-0.03 * c, -0.03 * sn, lift + s->dz_m};
  return (AdVec3){0.02 * c - 0.03 * sn, 0.02 * sn + 0.03 * c, 0.03 + lift};
}

static double cover(int i, int j, double u, double v)
{
  if (fabs(i + 0.5 - u) > R + 1 || fabs(j + 0.5 - v) > R + 1)
    return 0.0;
  int in = 0;
  for (int sy = 0; sy < 4; sy++)
    for (int sx = 0; sx < 4; sx++) {
      double du = i + (sx + 0.5) / 4 - u, dv = j + (sy + 0.5) / 4 - v;
      in += du * du + dv * dv <= R * R;
    }
  return in / 16.0;
}

/* test_near: ball A drawn at DIM_LEVEL of its contrast in camera 1 where
 * its image is NEAR_FROM … NEAR_TO radii from B's (two blobs that do not
 * touch, closer than the confirmation's old 1.5 × the radii). */
static int dim_near;
#define DIM_LEVEL 0.55
#define NEAR_FROM 2.2
#define NEAR_TO 3.0

static int near_dimmed(int k, double uv[NM][2])
{
  double d = hypot(uv[0][0] - uv[1][0], uv[0][1] - uv[1][1]);
  return dim_near && k == 0 && d > NEAR_FROM * R && d < NEAR_TO * R;
}

/* Camera k's frame f: the balls nearest the camera drawn over the others,
 * but for the balls in mask `hidden` (bit b: ball b). */
static void draw(const Scene *s, int k, int f, AdImage8 *img, double uv[NM][2], AdRng *rng,
                 int hidden)
{
  double depth[NM];
  int order[NM] = {0, 1, 2};
  for (int b = 0; b < NM; b++) {
    AdVec3 X = ball(s, b, f);
    ad_vlab_project(&s->cam[k], X, &uv[b][0], &uv[b][1]);
    depth[b] = ad_vlab_depth(&s->cam[k], X);
  }
  for (int a = 0; a < NM; a++) /* farthest first */
    for (int b = a + 1; b < NM; b++)
      if (depth[order[b]] > depth[order[a]]) {
        int x = order[a];
        order[a] = order[b], order[b] = x;
      }
  int dim = near_dimmed(k, uv);
  for (int j = 0; j < H; j++)
    for (int i = 0; i < W; i++) {
      double g = 40;
      for (int o = 0; o < NM; o++) {
        if (hidden & (1 << order[o]))
          continue;
        double cv = cover(i, j, uv[order[o]][0], uv[order[o]][1]);
        g = g * (1 - cv) + (dim && order[o] == 0 ? 40 + DIM_LEVEL * 180 : 220) * cv;
      }
      g += 3.46 * ((double)(ad_rng_next(rng) >> 11) / 9007199254740992.0 - 0.5); /* σ = 1 */
      img->pixels[j * W + i] = (unsigned char)(g < 0 ? 0 : g > 255 ? 255 : lround(g));
    }
}

/* The lab frame the cameras' DLTs are given in (test_lab_frames), the
 * scene and its images unchanged: bit 0 x → −x (a left-handed frame),
 * bit 1 the origin moved to (3, −3, 0) m, behind both cameras. */
static int lab_frame;

/* DLT c refitted (exactly) to lab_frame: X = S X' + O, S = diag(±1, 1, 1),
 * so P' = P [S O; 0 1], scaled back to L12 = 1 (negative when O is
 * behind the camera). */
static void refit(AdDltCamera *c)
{
  double sx = lab_frame & 1 ? -1.0 : 1.0, O[3] = {lab_frame & 2 ? 3.0 : 0.0,
                                                  lab_frame & 2 ? -3.0 : 0.0, 0.0};
  double P[3][4] = {{c->L[0], c->L[1], c->L[2], c->L[3]},
                    {c->L[4], c->L[5], c->L[6], c->L[7]},
                    {c->L[8], c->L[9], c->L[10], 1.0}};
  for (int r = 0; r < 3; r++) {
    P[r][3] += P[r][0] * O[0] + P[r][1] * O[1] + P[r][2] * O[2];
    P[r][0] *= sx;
  }
  double k = P[2][3];
  for (int j = 0; j < 4; j++)
    c->L[j] = P[0][j] / k, c->L[4 + j] = P[1][j] / k;
  for (int j = 0; j < 3; j++)
    c->L[8 + j] = P[2][j] / k;
}

typedef struct {
  int merged, merged_good; /* camera 1's A and B positions where their images meet */
  int back, back_good;     /* camera 1's positions of all three after a stretch hidden */
  int back_ac, back_ac_good; /* of those, A's and C's */
  int carried;
  int near, near_good, near_confirmed; /* camera 1's dimmed A (test_near) */
  int confirmed, confirmed_off;        /* CONFIRMED, both cameras; of those > 1 px off */
  double carried_u, carried_v; /* px: the sums of the CARRIED positions */
  double worst_tracked, worst_carried; /* px */
} Score;

/* One run over frames first … last − 1 of the scene (0, 0: all; backward:
 * from the last frame down);
 * teach: the balls' true 3D distances given to both trackers first
 * (ad_tracker_add_distance, 10 samples each);
 * the whole triangle hidden in camera 1 over the run's frames hide0 …
 * hide1 − 1 (none: 0, 0), scored (back) over hide1 … last − 1, and the
 * balls in mask hide2 hidden in camera 2 from hide0 on. */
static Score run_hidden(double turn_deg, double dz_m, int backward, int first, int last,
                        int teach, int hide0, int hide1, int hide2)
{
  Score r = {0};
  Scene s = {.turn_deg = turn_deg, .dz_m = dz_m, .n_frames = (int)lround(90.0 / turn_deg)};
  const int cluster[NM] = {0, 0, 0};
  TpRig rig;
  int ok = tp_rig_open(&rig, s.cam, s.dlt, W, H, F_PX, 0.02, NM, cluster, refit);
  AD_CHECK(ok);
  if (!ok)
    return r;
  AdTracker *const *t = rig.t;
  for (int k = 0; teach && k < 2; k++)
    for (int a = 0; a < NM; a++)
      for (int b = a + 1; b < NM; b++)
        for (int n = 0; n < 10; n++)
          AD_CHECK(ad_tracker_add_distance(t[k], (size_t)a, (size_t)b,
                                           ad_v3_norm(ad_v3_sub(ball(&s, a, 0), ball(&s, b, 0))),
                                           NULL) == AD_OK);
  AdTrackerPair *pair = rig.pair;
  AdImage8 *img[2] = {ad_image8_new(W, H, 40), ad_image8_new(W, H, 40)};
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)(1000 * turn_deg + 1e4 * dz_m + backward));
  for (int n = first; n < (last > 0 ? last : s.n_frames); n++) {
    int f = backward ? s.n_frames - 1 - n : n;
    double uv[2][NM][2];
    for (int k = 0; k < 2; k++) {
      int mask = k == 0 ? (n >= hide0 && n < hide1 ? 7 : 0) : (n >= hide0 ? hide2 : 0);
      draw(&s, k, f, img[k], uv[k], &rng, mask);
      for (int b = 0; n == first && b < NM; b++)
        AD_CHECK(ad_tracker_seed(t[k], (size_t)b, uv[k][b][0], uv[k][b][1], NULL) == AD_OK);
    }
    AdTrackPoint p[2][NM];
    AdTrackPoint *out[2] = {p[0], p[1]};
    const AdImage8 *frame[2] = {img[0], img[1]};
    long idx[2] = {f, f};
    AD_CHECK(ad_tracker_pair_step(pair, frame, idx, out, NULL) == AD_OK);
    int merged = hypot(uv[0][0][0] - uv[0][1][0], uv[0][0][1] - uv[0][1][1]) < R;
    for (int k = 0; k < 2; k++)
      for (int b = 0; b < NM; b++) {
        double e = hypot(p[k][b].u_px - uv[k][b][0], p[k][b].v_px - uv[k][b][1]);
        int tracked = p[k][b].state == AD_TRACK_TRACKED;
        if (tracked)
          r.worst_tracked = fmax(r.worst_tracked, e);
        if (tracked && (p[k][b].flags & AD_TRACK_FLAG_CARRIED))
          r.carried++, r.worst_carried = fmax(r.worst_carried, e), r.carried_u += p[k][b].u_px,
          r.carried_v += p[k][b].v_px;
        int conf = tracked && (p[k][b].flags & AD_TRACK_FLAG_CONFIRMED);
        r.confirmed += conf, r.confirmed_off += conf && !(e <= 1.0);
        if (k == 0 && b == 0 && near_dimmed(0, uv[0]))
          r.near++, r.near_good += tracked && e <= 1.0, r.near_confirmed += conf;
        if (k == 0 && b < 2 && merged)
          r.merged++, r.merged_good += tracked && e <= 1.0;
        if (k == 0 && hide1 > hide0 && n >= hide1)
          r.back++, r.back_good += tracked && e <= 1.0;
        if (k == 0 && hide1 > hide0 && n >= hide1 && b != 1)
          r.back_ac++, r.back_ac_good += tracked && e <= 1.0;
      }
  }
  for (int k = 0; k < 2; k++)
    ad_image8_free(img[k]);
  tp_rig_close(&rig);
  return r;
}

static Score run_from(double turn_deg, double dz_m, int backward, int first, int last, int teach)
{
  return run_hidden(turn_deg, dz_m, backward, first, last, teach, 0, 0, 0);
}

static Score run(double turn_deg, double dz_m, int backward)
{
  return run_from(turn_deg, dz_m, backward, 0, 0, 0);
}

/* The whole segment lost in camera 1 while camera 2 sees it
 * (tracker_carry_segment.c): the triangle hidden in camera 1 while it
 * turns 14°–36° past the start, back while A and B are one blob there
 * (36°–52°). No mate is TRACKED in both views then, and the merged blob
 * is no marker's clean candidate, so the re-acquisition cannot place A
 * and B; C's ball on its epipolar line anchors the segment. Asserted in
 * each run: ≥ 15 % of camera 1's positions of the three over the frames
 * after the stretch TRACKED within 1 px (measured 20–44 %, all of them
 * CARRIED; the old code: 0 in every run, all 4 fail), none CARRIED > 1 px
 * off (measured 0.06 px), none TRACKED > 3 px off. 4 runs of 52–74
 * frame pairs, ≈ 0.45 s CPU; ARMDYN_TRACK_QUICK=1: 2 runs.
 * two_rays: the same with B hidden in camera 2 from the stretch on, so
 * that the other camera has two of the three markers (A and C), A merged
 * with B in camera 1 (two rays: C's one clean ball on its epipolar line
 * anchors, A on its ray at the learnt distance lands on the merged blob).
 * Asserted: ≥ 58 % of camera 1's A and C positions after the stretch
 * TRACKED within 1 px (measured 62.5–65.6 %; the old code, which carried no
 * segment with two rays: 44–52 %, all 4 fail), none CARRIED > 1 px off
 * (measured 0.59 px), none TRACKED > 3 px off. The same cost. */
static void test_whole_segment(int quick, int two_rays)
{
  const double turns[] = {0.7, 1.0};
  for (int a = quick; a < 2; a++)
    for (int backward = 0; backward < 2; backward++) {
      double tn = turns[a];
      Score r = run_hidden(tn, 0.0, backward, 0, (int)lround(52 / tn), 0, (int)lround(14 / tn),
                           (int)lround(36 / tn), two_rays ? 2 : 0);
      int n = two_rays ? r.back_ac : r.back, good = two_rays ? r.back_ac_good : r.back_good;
      double share = n ? (double)good / n : 0.0;
      printf("hidden in camera 1%s, turn %.1f°/frame, %s: %d of %d %s after it TRACKED "
             "within 1 px; %d CARRIED, worst %.2f px; worst TRACKED %.2f px\n",
             two_rays ? ", B in camera 2" : "", tn, backward ? "backwards" : "forwards", good, n,
             two_rays ? "A and C positions" : "positions", r.carried, r.worst_carried,
             r.worst_tracked);
      AD_CHECK_MSG(n >= (two_rays ? 20 : 30) && share >= (two_rays ? 0.58 : 0.15),
                   "hidden%s, turn %.1f, %s: %d of %d", two_rays ? ", two rays" : "", tn,
                   backward ? "backwards" : "forwards", good, n);
      AD_CHECK(r.worst_carried <= 1.0 && r.worst_tracked <= 3.0);
    }
}

/* A run that starts on the merged blob (seeded there, as the digitiser
 * does from stored points) knows no distances unless taught: nothing
 * carried then; taught, the merge is carried from its first frame. And
 * the taught distance's bad input. */
static void test_taught(void)
{
  Score cold = run_from(1.0, 0.0, 0, 38, 56, 0), taught = run_from(1.0, 0.0, 0, 38, 56, 1);
  printf("started on the merged blob: %d of %d merged positions TRACKED within 1 px untaught, "
         "%d taught\n",
         cold.merged_good, cold.merged, taught.merged_good);
  AD_CHECK_MSG(taught.merged >= 8 && taught.merged_good >= 0.6 * taught.merged,
               "taught: %d of %d", taught.merged_good, taught.merged);
  AD_CHECK(taught.worst_carried <= 0.75 && taught.worst_tracked <= 3.0);
  AD_CHECK_MSG(cold.carried == 0, "untaught: %d carried", cold.carried);
  AdTrackerOptions o = ad_tracker_default_options();
  AdTracker *t = ad_tracker_new(4, &o);
  const int cluster[4] = {0, 0, 1, -1};
  AD_CHECK(ad_tracker_set_clusters(t, cluster, NULL) == AD_OK);
  AdError err;
  AD_CHECK(ad_tracker_add_distance(t, 0, 1, 0.05, &err) == AD_OK);
  AD_CHECK(ad_tracker_add_distance(t, 0, 4, 0.05, &err) == AD_ERR_RANGE);
  AD_CHECK(ad_tracker_add_distance(t, 0, 2, 0.05, &err) == AD_ERR_BAD_INPUT); /* not mates */
  AD_CHECK(ad_tracker_add_distance(t, 3, 3, 0.05, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_tracker_add_distance(t, 0, 1, NAN, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_tracker_add_distance(t, 0, 1, -0.01, &err) == AD_ERR_BAD_INPUT);
  ad_tracker_free(t);
  /* A cluster of 10: each marker leans on its first 8 mates, so markers 9
   * and 10 (indices 8, 9) know nothing of each other — refused, not
   * "stored"; markers 1 and 10 are (10 leans on 1). */
  int big[10] = {0};
  t = ad_tracker_new(10, &o);
  AD_CHECK(ad_tracker_set_clusters(t, big, NULL) == AD_OK);
  AD_CHECK(ad_tracker_add_distance(t, 8, 9, 0.05, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_tracker_add_distance(t, 0, 9, 0.05, &err) == AD_OK);
  ad_tracker_free(t);
}

/* The carry does not depend on the lab frame's handedness or origin
 * (epipolar.c: the rays oriented by the side of each camera's principal
 * plane its triangulated points lie on). The short taught run and the
 * two-ray run (1.0°/frame, forwards), the DLTs refitted to a mirrored
 * frame, an origin behind both cameras, and both: the same positions
 * TRACKED and CARRIED as in the cube's frame (sums within 1e-6 px), and
 * some carried. The taught run also re-acquires through the other
 * camera's ray (tracker_stereo_rigid.c: 8 places). The old code's rays,
 * oriented by sign(det M) (right for a right-handed frame only), carried
 * nothing and placed nothing by the ray in the mirrored frames; the lab
 * origin's side alone (no votes) carried nothing with the origin behind. */
static void test_lab_frames(int quick)
{
  Score ref[2] = {{0}};
  for (lab_frame = 0; lab_frame < 4; lab_frame++) {
    if (quick && (lab_frame == 1 || lab_frame == 2))
      continue; /* both changes at once fail either old rule */
    Score r[2] = {run_from(1.0, 0.0, 0, 38, 56, 1),
                  run_hidden(1.0, 0.0, 0, 0, 52, 0, 14, 36, 2)};
    for (int c = 0; c < 2; c++) {
      if (lab_frame == 0)
        ref[c] = r[c];
      printf("lab frame%s%s, %s run: %d CARRIED (%d in the cube's frame), %d and %d merged and "
             "back positions TRACKED within 1 px (%d and %d)\n",
             lab_frame & 1 ? " mirrored" : "", lab_frame & 2 ? " origin behind" : "",
             c ? "two-ray" : "taught", r[c].carried, ref[c].carried, r[c].merged_good,
             r[c].back_good, ref[c].merged_good, ref[c].back_good);
      AD_CHECK_MSG(r[c].carried > 0 && r[c].carried == ref[c].carried &&
                       r[c].merged_good == ref[c].merged_good &&
                       r[c].back_good == ref[c].back_good &&
                       fabs(r[c].carried_u - ref[c].carried_u) <= 1e-6 &&
                       fabs(r[c].carried_v - ref[c].carried_v) <= 1e-6,
                   "lab frame %d, %s run", lab_frame, c ? "two-ray" : "taught");
    }
  }
  lab_frame = 0;
}

/* An UNCERTAIN position beside another marker's blob, confirmed
 * (tracker_confirm.c): A dimmed in camera 1 (its contrast changed:
 * QUALITY) where its image is 2.2–3 radii from B's, two blobs of their
 * own size, while camera 2 sees all three apart. The confirmation once
 * refused any position with another marker within 1.5 × the radii (7.5
 * px here); now only one on the same blob, unless the blob is bigger than
 * the marker's own (two merged). And a LOST marker's prediction counts:
 * here A, once lost, merges with B, whose bigger blob the old code
 * confirmed 1.85–1.99 px off (A had no position). Asserted, turn 0.7 and
 * 1.0°/frame, forwards and backwards: ≥ 3 of A's dimmed positions
 * CONFIRMED (measured 3–5; the old code 0: all 4 runs fail), none
 * CONFIRMED > 1 px off in the run (the old code: 2 and 1 at 0.7°/frame),
 * none TRACKED > 3 px off. Not in ARMDYN_TRACK_QUICK (valgrind) mode: 4
 * runs of 52–74 frame pairs, 0.3 s CPU. */
static void test_near(void)
{
  const double turns[] = {0.7, 1.0};
  dim_near = 1;
  for (int a = 0; a < 2; a++)
    for (int backward = 0; backward < 2; backward++) {
      Score r = run_hidden(turns[a], 0.0, backward, 0, (int)lround(52 / turns[a]), 0, 0, 0, 0);
      printf("A dimmed beside B in camera 1, turn %.1f°/frame, %s: %d of %d TRACKED within 1 "
             "px (%d CONFIRMED); %d CONFIRMED in the run, %d > 1 px off; worst TRACKED %.2f px\n",
             turns[a], backward ? "backwards" : "forwards", r.near_good, r.near,
             r.near_confirmed, r.confirmed, r.confirmed_off, r.worst_tracked);
      AD_CHECK_MSG(r.near >= 6 && r.near_confirmed >= 3, "near, turn %.1f, %s: %d of %d",
                   turns[a], backward ? "backwards" : "forwards", r.near_confirmed, r.near);
      AD_CHECK(r.confirmed_off == 0 && r.worst_tracked <= 3.0);
    }
  dim_near = 0;
}

int main(void)
{
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  const double turns[] = {0.7, 1.0}, dzs[] = {0.0, 0.002}; /* 2 mm ≈ 0.6 px */
  double worst_share = 1.0, worst_tracked = 0, worst_carried = 0;
  int runs = 0, carried = 0;
  for (int a = quick; a < 2; a++)
    for (int b = 0; b < (quick ? 1 : 2); b++)
      for (int backward = 0; backward < 2; backward++) {
        Score r = run(turns[a], dzs[b], backward);
        double share = r.merged ? (double)r.merged_good / r.merged : 0.0;
        AD_CHECK_MSG(r.merged >= 8 && share >= 0.6,
                     "turn %.1f°/frame, B %+.0f mm, %s: %d of %d merged positions TRACKED "
                     "within 1 px",
                     turns[a], 1e3 * dzs[b], backward ? "backwards" : "forwards", r.merged_good,
                     r.merged);
        AD_CHECK_MSG(r.worst_tracked <= 3.0 && r.worst_carried <= 0.75,
                     "turn %.1f°/frame, B %+.0f mm, %s: TRACKED %.2f px off, CARRIED %.2f px off",
                     turns[a], 1e3 * dzs[b], backward ? "backwards" : "forwards",
                     r.worst_tracked, r.worst_carried);
        worst_share = fmin(worst_share, share);
        worst_tracked = fmax(worst_tracked, r.worst_tracked);
        worst_carried = fmax(worst_carried, r.worst_carried);
        carried += r.carried;
        runs++;
      }
  test_taught();
  test_whole_segment(quick, 0);
  test_whole_segment(quick, 1);
  test_lab_frames(quick);
  if (!quick)
    test_near();
  printf("%d runs: merged positions TRACKED within 1 px: worst %.0f %%; %d CARRIED, worst "
         "%.2f px; worst TRACKED %.2f px\n",
         runs, 100 * worst_share, carried, worst_carried, worst_tracked);
  return ad_test_finish();
}
