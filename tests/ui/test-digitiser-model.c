/* test-digitiser-model.c — the digitiser's write-through model and its
 * geometry, against independent truth:
 *  - 400 random edits (clicks, tracked chunks, occlusions, removals,
 *    review cells, multi-edit steps, runs of several chunks) mixed with
 *    undo and redo, checked after every action against a reference kept
 *    by the test (full snapshots of every cell, its own undo stack): the
 *    model's cells, the store's points (ad_points_get, read back), and a
 *    model opened afresh from the store must all equal it — what is shown
 *    is what is stored, review cells never are;
 *  - ad_points_replace: removals and saves in one transaction;
 *  - the 3D residual (ray gap) of two virtual-lab cameras: 0 for the
 *    projections of one point, and for a mismatched pair the distance of
 *    the two rays computed from the cameras' known centres and the 3D
 *    points (not through the DLT);
 *  - the prediction: constant velocity from two frames, the last position
 *    from one.
 */
#include "config.h"

#include "ad-digitiser-geometry.h"
#include "ad-digitiser-model.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include "armdyn/vlab_cameras.h"

#include <glib/gstdio.h>
#include <math.h>
#include <string.h>

#define NM 4
#define NF 12
#define NCELL (2 * NM * NF)

static gint64 trial_id, cam_id[2];
static const int marker_index[NM] = {0, 3, 5, 8};

static AdDb *make_store(const char *path)
{
  gboolean ok = FALSE;
  AdDb *db = ui_test_make_trial_store(path, "Model Test", NF, cam_id, &trial_id, &ok);
  AD_CHECK(ok);
  return db;
}

static int ci(int c, int k, int f)
{
  return (c * NM + k) * NF + f;
}

static gboolean stored_state(guint8 s)
{
  return s != AD_DIG_EMPTY && s != AD_DIG_UNCERTAIN;
}

/* The model, the store and a fresh model all equal the reference. */
static void check_equal(AdDb *db, AdDigitiserModel *m, const AdDigCell *ref, const char *when)
{
  int bad = 0;
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < NM; k++)
      for (int f = 0; f < NF; f++) {
        const AdDigCell *a = ad_digitiser_model_get(m, c, k, f), *r = &ref[ci(c, k, f)];
        gboolean pos = ad_dig_cell_has_position(r);
        if (a->state != r->state || (pos && (a->u_px != r->u_px || a->v_px != r->v_px)))
          bad++;
      }
  AD_CHECK_MSG(bad == 0, "%s: %d cells of the model differ from the reference", when, bad);
  /* The store, read back. */
  int stored = 0;
  bad = 0;
  for (int c = 0; c < 2; c++) {
    GArray *pts = ad_points_get(db, trial_id, cam_id[c], NULL);
    for (guint i = 0; pts && i < pts->len; i++) {
      const AdPoint *p = &g_array_index(pts, AdPoint, i);
      int k = -1;
      for (int j = 0; j < NM; j++)
        if (marker_index[j] == p->marker_index)
          k = j;
      const AdDigCell *r = &ref[ci(c, k, p->frame)];
      guint8 want = p->occluded ? AD_DIG_OCCLUDED
                    : p->source == AD_POINT_MANUAL  ? AD_DIG_MANUAL
                    : p->source == AD_POINT_TRACKED ? AD_DIG_TRACKED
                                                    : AD_DIG_PREDICTED;
      if (k < 0 || r->state != want || (!p->occluded && (p->u_px != r->u_px || p->v_px != r->v_px)))
        bad++;
      stored++;
    }
    if (pts)
      g_array_unref(pts);
  }
  int want_stored = 0;
  for (int i = 0; i < NCELL; i++)
    want_stored += stored_state(ref[i].state);
  AD_CHECK_MSG(bad == 0 && stored == want_stored,
               "%s: the store holds %d points (%d differ), the reference %d", when, stored, bad,
               want_stored);
  AD_CHECK((int)ad_digitiser_model_n_stored(m) == want_stored);
  /* The uncertain positions are stored too (schema 6), apart from the
   * measurements: exactly the reference's review cells. */
  int uncertain = 0, want_uncertain = 0;
  bad = 0;
  for (int c = 0; c < 2; c++) {
    GArray *pts = ad_points_get_all(db, trial_id, cam_id[c], NULL);
    for (guint i = 0; pts && i < pts->len; i++) {
      const AdPoint *p = &g_array_index(pts, AdPoint, i);
      if (!p->uncertain)
        continue;
      int k = -1;
      for (int j = 0; j < NM; j++)
        if (marker_index[j] == p->marker_index)
          k = j;
      const AdDigCell *r = k >= 0 ? &ref[ci(c, k, p->frame)] : NULL;
      if (!r || r->state != AD_DIG_UNCERTAIN || p->u_px != r->u_px || p->v_px != r->v_px ||
          p->source != AD_POINT_TRACKED || p->occluded)
        bad++;
      uncertain++;
    }
    if (pts)
      g_array_unref(pts);
  }
  for (int i = 0; i < NCELL; i++)
    want_uncertain += ref[i].state == AD_DIG_UNCERTAIN;
  AD_CHECK_MSG(bad == 0 && uncertain == want_uncertain,
               "%s: the store holds %d uncertain points (%d differ), the reference %d", when,
               uncertain, bad, want_uncertain);
  AD_CHECK(ad_points_count_uncertain(db, trial_id, NULL) == want_uncertain);
  /* Opened again from the store: every cell equal, review cells too. */
  AdDigitiserModel *m2 = ad_digitiser_model_new(db, trial_id, cam_id, NM, marker_index, NF, NULL);
  bad = 0;
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < NM; k++)
      for (int f = 0; f < NF; f++) {
        const AdDigCell *a = ad_digitiser_model_get(m2, c, k, f), *r = &ref[ci(c, k, f)];
        guint8 want = r->state;
        if (a->state != want ||
            (want != AD_DIG_EMPTY && want != AD_DIG_OCCLUDED &&
             (a->u_px != r->u_px || a->v_px != r->v_px)))
          bad++;
      }
  AD_CHECK_MSG(bad == 0, "%s: reopened from the store, %d cells differ", when, bad);
  ad_digitiser_model_free(m2);
}

static AdDigEdit random_edit(GRand *rng)
{
  static const guint8 states[] = {AD_DIG_EMPTY,     AD_DIG_MANUAL,   AD_DIG_TRACKED,
                                  AD_DIG_PREDICTED, AD_DIG_OCCLUDED, AD_DIG_UNCERTAIN};
  AdDigEdit e;
  e.camera = g_rand_int_range(rng, 0, 2);
  e.marker = g_rand_int_range(rng, 0, NM);
  e.frame = g_rand_int_range(rng, 0, NF);
  e.cell.state = states[g_rand_int_range(rng, 0, G_N_ELEMENTS(states))];
  gboolean pos = e.cell.state != AD_DIG_EMPTY && e.cell.state != AD_DIG_OCCLUDED;
  e.cell.u_px = pos ? g_rand_double_range(rng, 0, 640) : (double)NAN;
  e.cell.v_px = pos ? g_rand_double_range(rng, 0, 480) : (double)NAN;
  return e;
}

static void test_random_history(const char *dir)
{
  g_autofree char *path = g_build_filename(dir, "model.db", NULL);
  AdDb *db = make_store(path);
  AdDigitiserModel *m = ad_digitiser_model_new(db, trial_id, cam_id, NM, marker_index, NF, NULL);
  AD_CHECK(m != NULL);
  if (!m)
    return;
  /* The reference: the cells now, and snapshots before/after each step. */
  AdDigCell ref[NCELL];
  for (int i = 0; i < NCELL; i++)
    ref[i] = (AdDigCell){AD_DIG_EMPTY, NAN, NAN};
  GArray *undo = g_array_new(FALSE, FALSE, sizeof ref), *redo = g_array_new(FALSE, FALSE, sizeof ref);
  GRand *rng = g_rand_new_with_seed(12);
  int n_undo = 0, n_redo = 0;
  for (int it = 0; it < 400; it++) {
    int what = g_rand_int_range(rng, 0, 10);
    char when[64];
    if (what < 6) { /* one step of 1 … 5 edits (a click is 1, a chunk more) */
      int n = what < 3 ? 1 : g_rand_int_range(rng, 2, 6);
      AdDigEdit e[5];
      for (int i = 0; i < n; i++)
        e[i] = random_edit(rng);
      /* the same cell twice in a step: the last edit wins */
      g_array_append_val(undo, ref);
      g_array_set_size(redo, 0);
      for (int i = 0; i < n; i++)
        ref[ci(e[i].camera, e[i].marker, e[i].frame)] = e[i].cell;
      AD_CHECK(ad_digitiser_model_apply(m, e, (gsize)n, NULL));
      g_snprintf(when, sizeof when, "step %d (%d edits)", it, n);
    } else if (what == 6) { /* a tracking run of three chunks, one step */
      g_array_append_val(undo, ref);
      g_array_set_size(redo, 0);
      ad_digitiser_model_begin_step(m);
      for (int chunk = 0; chunk < 3; chunk++) {
        AdDigEdit e[4];
        for (int i = 0; i < 4; i++) {
          e[i] = random_edit(rng);
          ref[ci(e[i].camera, e[i].marker, e[i].frame)] = e[i].cell;
        }
        AD_CHECK(ad_digitiser_model_apply(m, e, 4, NULL));
        AD_CHECK(!ad_digitiser_model_can_undo(m)); /* not while the run goes */
      }
      ad_digitiser_model_end_step(m);
      g_snprintf(when, sizeof when, "run %d", it);
    } else if (what < 9) {
      gboolean can = undo->len > 0;
      AD_CHECK(ad_digitiser_model_can_undo(m) == can);
      if (!can)
        continue;
      g_array_append_val(redo, ref);
      memcpy(ref, &g_array_index(undo, AdDigCell, (undo->len - 1) * NCELL), sizeof ref);
      g_array_set_size(undo, undo->len - 1);
      AD_CHECK(ad_digitiser_model_undo(m, NULL, NULL));
      n_undo++;
      g_snprintf(when, sizeof when, "undo %d", it);
    } else {
      gboolean can = redo->len > 0;
      AD_CHECK(ad_digitiser_model_can_redo(m) == can);
      if (!can)
        continue;
      g_array_append_val(undo, ref);
      memcpy(ref, &g_array_index(redo, AdDigCell, (redo->len - 1) * NCELL), sizeof ref);
      g_array_set_size(redo, redo->len - 1);
      AD_CHECK(ad_digitiser_model_redo(m, NULL, NULL));
      n_redo++;
      g_snprintf(when, sizeof when, "redo %d", it);
    }
    check_equal(db, m, ref, when);
  }
  AD_CHECK_MSG(n_undo > 30 && n_redo > 5, "%d undos, %d redos", n_undo, n_redo);
  /* Undo everything: the store is empty again. */
  while (ad_digitiser_model_can_undo(m))
    AD_CHECK(ad_digitiser_model_undo(m, NULL, NULL));
  AD_CHECK(ad_points_count(db, trial_id, NULL) == 0);
  /* The review frames: exactly the frames with an uncertain cell. */
  AdDigEdit u[2] = {{0, 1, 7, {AD_DIG_UNCERTAIN, 10, 10}}, {1, 2, 3, {AD_DIG_UNCERTAIN, 5, 5}}};
  AD_CHECK(ad_digitiser_model_apply(m, u, 2, NULL));
  GArray *r = ad_digitiser_model_review_frames(m);
  AD_CHECK(r->len == 2 && g_array_index(r, int, 0) == 3 && g_array_index(r, int, 1) == 7);
  g_array_unref(r);
  /* Stored for review, not as measurements; still listed after a restart. */
  AD_CHECK(ad_points_count(db, trial_id, NULL) == 2);
  AD_CHECK(ad_points_count_uncertain(db, trial_id, NULL) == 2);
  GArray *none = ad_points_get(db, trial_id, cam_id[0], NULL);
  AD_CHECK(none && none->len == 0);
  g_array_unref(none);
  AdDigitiserModel *again = ad_digitiser_model_new(db, trial_id, cam_id, NM, marker_index, NF,
                                                   NULL);
  AD_CHECK(again != NULL);
  r = again ? ad_digitiser_model_review_frames(again) : NULL;
  AD_CHECK(r && r->len == 2 && g_array_index(r, int, 0) == 3 && g_array_index(r, int, 1) == 7);
  AD_CHECK(again && ad_digitiser_model_get(again, 0, 1, 7)->u_px == 10 &&
           ad_digitiser_model_get(again, 1, 2, 3)->state == AD_DIG_UNCERTAIN);
  if (r)
    g_array_unref(r);
  ad_digitiser_model_free(again);
  /* Accepting one (Enter: it becomes tracked) leaves one to review. */
  AdDigEdit acc = {0, 1, 7, {AD_DIG_TRACKED, 10, 10}};
  AD_CHECK(ad_digitiser_model_apply(m, &acc, 1, NULL));
  AD_CHECK(ad_points_count_uncertain(db, trial_id, NULL) == 1);
  /* The store refuses an uncertain point that is not a tracked position. */
  AdPoint wrong = {0, 3, 1.0, 1.0, AD_POINT_MANUAL, FALSE, TRUE};
  GError *werr = NULL;
  AD_CHECK(!ad_points_set(db, trial_id, cam_id[0], &wrong, &werr) &&
           g_error_matches(werr, AD_DB_ERROR, AD_DB_ERROR_INVALID));
  g_clear_error(&werr);
  g_rand_free(rng);
  g_array_unref(undo);
  g_array_unref(redo);
  ad_digitiser_model_free(m);
  ad_db_close(db);
}

static void test_replace(const char *dir)
{
  g_autofree char *path = g_build_filename(dir, "replace.db", NULL);
  AdDb *db = make_store(path);
  AdPoint a[3] = {{0, 1, 1.5, 2.5, AD_POINT_MANUAL, FALSE, FALSE},
                  {0, 2, 3.5, 4.5, AD_POINT_TRACKED, FALSE, FALSE},
                  {3, 2, NAN, NAN, AD_POINT_MANUAL, TRUE, FALSE}};
  AD_CHECK(ad_points_set_many(db, trial_id, cam_id[0], a, 3, NULL));
  AdPoint set[1] = {{5, 9, 7.25, 8.25, AD_POINT_PREDICTED, FALSE, FALSE}};
  AdPoint rm[2] = {{0, 2, 0, 0, AD_POINT_MANUAL, FALSE, FALSE},
                   {3, 2, 0, 0, AD_POINT_MANUAL, FALSE, FALSE}};
  AD_CHECK(ad_points_replace(db, trial_id, cam_id[0], set, 1, rm, 2, NULL));
  GArray *p = ad_points_get(db, trial_id, cam_id[0], NULL);
  AD_CHECK(p && p->len == 2);
  if (p && p->len == 2) {
    AdPoint *x = &g_array_index(p, AdPoint, 0), *y = &g_array_index(p, AdPoint, 1);
    AD_CHECK(x->marker_index == 0 && x->frame == 1 && x->u_px == 1.5);
    AD_CHECK(y->marker_index == 5 && y->frame == 9 && y->v_px == 8.25 &&
             y->source == AD_POINT_PREDICTED);
  }
  if (p)
    g_array_unref(p);
  /* A bad point: nothing of the call is done. */
  AdPoint bad[1] = {{-1, 0, 1, 1, AD_POINT_MANUAL, FALSE, FALSE}};
  GError *error = NULL;
  AD_CHECK(!ad_points_replace(db, trial_id, cam_id[0], bad, 1, rm, 1, &error) && error);
  g_clear_error(&error);
  AD_CHECK(ad_points_count(db, trial_id, NULL) == 2);
  ad_db_close(db);
}

static AdVec3 sub(AdVec3 a, AdVec3 b)
{
  return ad_v3(a.x - b.x, a.y - b.y, a.z - b.z);
}

static AdVec3 cross3(AdVec3 a, AdVec3 b)
{
  return ad_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

static void test_ray_gap(void)
{
  AdVlabCamera vc[2];
  AdDltCamera cams[2];
  for (int c = 0; c < 2; c++) {
    ad_vlab_camera_default(&vc[c], c, AD_VLAB_VGA, 0);
    AD_CHECK(ad_vlab_camera_dlt(&vc[c], &cams[c]) == AD_OK);
  }
  AdVec3 pts[] = {{0.3, 0.5, 0.9}, {0.0, 0.0, 0.0}, {0.5, 0.8, 1.2}, {0.2, 0.6, 0.4}};
  for (gsize i = 0; i < G_N_ELEMENTS(pts); i++) {
    double uv[4];
    ad_vlab_project(&vc[0], pts[i], &uv[0], &uv[1]);
    ad_vlab_project(&vc[1], pts[i], &uv[2], &uv[3]);
    AD_CHECK_ABS(ad_dig_ray_gap_mm(cams, uv), 0.0, 1e-3);
    for (gsize j = 0; j < G_N_ELEMENTS(pts); j++) {
      if (j == i)
        continue;
      /* camera 1 sees point i, camera 2 point j: the rays' distance from
       * the known centres. */
      ad_vlab_project(&vc[1], pts[j], &uv[2], &uv[3]);
      AdVec3 d0 = sub(pts[i], vc[0].centre_m), d1 = sub(pts[j], vc[1].centre_m);
      AdVec3 n = cross3(d0, d1), b = sub(vc[1].centre_m, vc[0].centre_m);
      double want = fabs(b.x * n.x + b.y * n.y + b.z * n.z) /
                    sqrt(n.x * n.x + n.y * n.y + n.z * n.z) * 1000.0;
      AD_CHECK_REL(ad_dig_ray_gap_mm(cams, uv), want, 1e-6, 1e-3);
    }
  }
  double nan_uv[4] = {NAN, 1, 2, 3};
  AD_CHECK(isnan(ad_dig_ray_gap_mm(cams, nan_uv)));
  /* How a residual is shown: 8–9 mm (FA1, UA1 on the demo's frame 1) are
   * marked ⚠; over 10 mm ✕; up to 5 mm (the calibration's acceptable
   * limit) and unknown plain. */
  static const struct {
    double mm;
    int level;
  } shown[] = {{0, 0}, {3.65, 0}, {5.0, 0}, {5.01, 1}, {8.6, 1}, {9.1, 1}, {10.0, 1},
               {10.01, 2}, {40, 2}, {NAN, 0}, {INFINITY, 0}};
  for (gsize i = 0; i < G_N_ELEMENTS(shown); i++)
    AD_CHECK_MSG(ad_dig_residual_level(shown[i].mm) == shown[i].level, "%.2f mm: level %d, want %d",
                 shown[i].mm, ad_dig_residual_level(shown[i].mm), shown[i].level);
}

static void test_predict(const char *dir)
{
  g_autofree char *path = g_build_filename(dir, "predict.db", NULL);
  AdDb *db = make_store(path);
  AdDigitiserModel *m = ad_digitiser_model_new(db, trial_id, cam_id, NM, marker_index, NF, NULL);
  AdDigEdit e[3] = {{0, 1, 4, {AD_DIG_MANUAL, 100, 50}},
                    {0, 1, 5, {AD_DIG_TRACKED, 103, 48}},
                    {0, 1, 9, {AD_DIG_MANUAL, 20, 30}}};
  AD_CHECK(ad_digitiser_model_apply(m, e, 3, NULL));
  double u, v;
  AD_CHECK(ad_dig_predict(m, 0, 1, 6, 1, &u, &v)); /* 2 · (103, 48) − (100, 50) */
  AD_CHECK_ABS(u, 106.0, 1e-12);
  AD_CHECK_ABS(v, 46.0, 1e-12);
  AD_CHECK(ad_dig_predict(m, 0, 1, 3, -1, &u, &v)); /* backwards: 2 · (100, 50) − (103, 48) */
  AD_CHECK_ABS(u, 97.0, 1e-12);
  AD_CHECK_ABS(v, 52.0, 1e-12);
  AD_CHECK(ad_dig_predict(m, 0, 1, 10, 1, &u, &v)); /* one frame only: stays */
  AD_CHECK_ABS(u, 20.0, 1e-12);
  AD_CHECK(!ad_dig_predict(m, 0, 1, 8, 1, &u, &v)); /* frame 7 has nothing */
  AD_CHECK(!ad_dig_predict(m, 1, 1, 6, 1, &u, &v)); /* the other camera has nothing */
  ad_digitiser_model_free(m);
  ad_db_close(db);
}

int main(void)
{
  g_autofree char *dir = g_dir_make_tmp("test-digitiser-XXXXXX", NULL);
  test_random_history(dir);
  test_replace(dir);
  test_ray_gap();
  test_predict(dir);
  return ad_test_finish();
}
