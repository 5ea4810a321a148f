/* Issue 10, markers: any number of markers per segment, a marker in a
 * static and a dynamic role, and the causes of excluded frames.
 *
 * Truth: the virtual lab (vlab_trial.h) — a random arm motion, its exact
 * torques, and markers placed on the bodies; a 4th marker per segment is
 * placed by the same forward kinematics (ad_vlab_markers with that marker
 * in a slot of its segment), never by the rigid fit under test.
 *  - 4 markers per segment, noise-free: torques as good as with 3;
 *  - gaps (an 11-frame gap of a hand marker, a 30-frame gap of a forearm
 *    marker): with 4 markers every frame is analysed and the torques stay
 *    right; with the same gaps and 3 markers frames are excluded (the test
 *    would fail against the old pose stage);
 *  - with 1 mm noise, 4 markers do no worse than 3;
 *  - MC2 as hand_radial and hand_1 at once;
 *  - planted causes: a 3-marker gap, an outlier marker, collinear markers,
 *    each reported as its own stretch with the right frames, segment,
 *    markers and code;
 *  - the weighted rigid fit against a known rotation (weight 0 = garbage
 *    ignored) and against duplicated markers (weight 2);
 *  - protocol files with arm_4 …, shared static/dynamic names, and the
 *    errors for holes, doubled roles, partial thorax.
 */
#include "ad_test.h"
#include "armdyn/analysis.h"
#include "armdyn/pose.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

enum { RATE = 60, NF = 360, NS = 30 };

static const char *const extra_name[3] = {"UA4", "FA4", "HA4"};

/* The 4th marker of segment g in its body frame (model.h: x proximal,
 * origin at the CoM): 45 mm off the axis, on the posterior-medial side. */
static AdVec3 extra_body(const AdVlabSubject *s, int g)
{
  double a = s->model.body[g].a, len = a + s->model.body[g].b;
  double phi = AD_PI / 3.0, r = g == 2 ? 0.03 : 0.045;
  return ad_v3(a - 0.45 * len, r * cos(phi), r * sin(phi));
}

/* The 16 markers and the 3 extra ones at joint angles `angle`. */
static void markers_at(AdVec3 out[AD_MK_N_ROLES + 3], const AdVlabSubject *s, const double *angle)
{
  AD_CHECK(ad_vlab_markers(out, s, angle, NULL) == AD_OK);
  for (int g = 0; g < 3; g++) {
    AdVlabSubject s2 = *s;
    s2.marker_body[AD_MK_DYNAMIC + 3 * g] = extra_body(s, g);
    AdVec3 tmp[AD_MK_N_ROLES];
    AD_CHECK(ad_vlab_markers(tmp, &s2, angle, NULL) == AD_OK);
    out[AD_MK_N_ROLES + g] = tmp[AD_MK_DYNAMIC + 3 * g];
  }
}

typedef struct {
  AdVlabTrial *t;
  AdTrc *st, *dy; /* static: 16 + 3 extra; dynamic: 9 + 3 extra + MC2 */
} Lab;

static int lab_make_posed(Lab *lab, double sigma_m, uint64_t seed, const double *static_deg)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.2, 0.4, 1.1));
  for (int j = 0; static_deg && j < AD_N_JOINT_ANGLES; j++)
    s.static_angle[j] = static_deg[j] * AD_PI / 180.0;
  AdMotion mo;
  AD_CHECK(ad_motion_random(&mo, 7, (double)NF / RATE, NULL) == AD_OK);
  lab->t = NULL;
  if (ad_vlab_trial_new(&lab->t, &s, &mo, RATE, NF, NS, NULL) != AD_OK)
    return 0;
  AdProtocol p = ad_protocol_default();
  lab->st = ad_trc_new(NS, AD_MK_N_ROLES + 3, RATE);
  lab->dy = ad_trc_new(NF, 9 + 3 + 1, RATE);
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    ad_trc_set_name(lab->st, (size_t)r, p.name[r]);
  for (int k = 0; k < 9; k++)
    ad_trc_set_name(lab->dy, (size_t)k, p.name[AD_MK_DYNAMIC + k]);
  for (int g = 0; g < 3; g++) {
    ad_trc_set_name(lab->st, (size_t)(AD_MK_N_ROLES + g), extra_name[g]);
    ad_trc_set_name(lab->dy, (size_t)(9 + g), extra_name[g]);
  }
  ad_trc_set_name(lab->dy, 12, "MC2");
  AdRng rng;
  ad_rng_seed(&rng, seed);
  AdVec3 mk[AD_MK_N_ROLES + 3];
  markers_at(mk, &lab->t->subject, lab->t->subject.static_angle);
  for (size_t f = 0; f < NS; f++)
    for (int r = 0; r < AD_MK_N_ROLES + 3; r++)
      ad_trc_set_point(lab->st, f, (size_t)r, mk[r]);
  for (size_t f = 0; f < NF; f++) {
    markers_at(mk, &lab->t->subject, lab->t->angle + 7 * f);
    for (int k = 0; k < 13; k++) {
      AdVec3 q = k < 9 ? mk[AD_MK_DYNAMIC + k] : k < 12 ? mk[AD_MK_N_ROLES + k - 9]
                                                         : mk[AD_MK_HAND_RAD];
      if (sigma_m > 0.0)
        q = ad_v3_add(q, ad_v3(sigma_m * ad_rng_gauss(&rng), sigma_m * ad_rng_gauss(&rng),
                               sigma_m * ad_rng_gauss(&rng)));
      ad_trc_set_point(lab->dy, f, (size_t)k, q);
    }
  }
  return lab->st && lab->dy;
}

static int lab_make(Lab *lab, double sigma_m, uint64_t seed)
{
  return lab_make_posed(lab, sigma_m, seed, NULL);
}

static void lab_free(Lab *lab)
{
  ad_trc_free(lab->st);
  ad_trc_free(lab->dy);
  ad_vlab_trial_free(lab->t);
}

static AdProtocol four_markers(void)
{
  AdProtocol p = ad_protocol_default();
  for (int g = 0; g < 3; g++) {
    p.n_extra[g] = 1;
    snprintf(p.extra[g][0], sizeof p.extra[g][0], "%s", extra_name[g]);
  }
  return p;
}

static AdAnalysis *analyse_path(const AdTrc *st, const AdTrc *dy, const AdProtocol *p,
                                AdNeutral neutral, AdKinPath path)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.path = path;
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.protocol = *p;
  o.neutral = neutral;
  AdAnalysis *a = NULL;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  return a;
}

static AdAnalysis *analyse_as(const AdTrc *st, const AdTrc *dy, const AdProtocol *p,
                              AdNeutral neutral)
{
  return analyse_path(st, dy, p, neutral, ad_analysis_default_options().path);
}

static AdAnalysis *analyse(const Lab *lab, const AdProtocol *p)
{
  return analyse_as(lab->st, lab->dy, p, AD_NEUTRAL_ANATOMICAL);
}

static double worst_error(const AdAnalysis *a, const Lab *lab)
{
  double pct[7];
  return a ? ml_torque_error(pct, a, lab->t) : HUGE_VAL;
}

static void test_four_markers_and_gaps(void)
{
  Lab lab;
  AD_CHECK(lab_make(&lab, 0.0, 1));
  AdProtocol p3 = ad_protocol_default(), p4 = four_markers();
  AdAnalysis *a3 = analyse(&lab, &p3), *a4 = analyse(&lab, &p4);
  double e3 = worst_error(a3, &lab), e4 = worst_error(a4, &lab);
  printf("noise-free: worst torque error 3 markers %.4f %%, 4 markers %.4f %% of range\n", e3, e4);
  AD_CHECK_MSG(e4 < 0.2, "4 markers: %.4f %%", e4);
  AD_CHECK(a4 && a4->static_trial.n_seg_markers[1] == 4 && a4->n_exclusions == 0);
  ad_analysis_free(a3);
  ad_analysis_free(a4);
  /* Gaps: HA1 (a followed marker) for 11 frames, FA2 for 30, UA4 for 40. */
  for (size_t f = 120; f < 131; f++)
    ad_trc_set_missing(lab.dy, f, 6);
  for (size_t f = 200; f < 230; f++)
    ad_trc_set_missing(lab.dy, f, 4);
  for (size_t f = 60; f < 100; f++)
    ad_trc_set_missing(lab.dy, f, 9);
  /* The default (rts) fits a frame to the markers present while every
   * segment keeps 2 of its 3 (rts_measure.c): with 3 markers it loses no
   * frame here. */
  a3 = analyse(&lab, &p3);
  double e3g = worst_error(a3, &lab);
  printf("with gaps, default (rts): 3 markers %d of %d frames analysed, worst torque error "
         "%.4f %%\n", a3 ? a3->n_valid : -1, NF, e3g);
  AD_CHECK(a3 && a3->n_valid == NF);
  AD_CHECK_MSG(e3g < 0.2, "3 markers with gaps, rts: %.4f %%", e3g);
  ad_analysis_free(a3);
  /* The consistent path's pose stage (and the raw path's) lose them. */
  a3 = analyse_path(lab.st, lab.dy, &p3, AD_NEUTRAL_ANATOMICAL, AD_KIN_CONSISTENT);
  a4 = analyse(&lab, &p4);
  e4 = worst_error(a4, &lab);
  printf("with gaps of 11, 30, 40 frames: 3 markers %d of %d frames analysed, 4 markers %d, "
         "worst torque error %.4f %%\n",
         a3 ? a3->n_valid : -1, NF, a4 ? a4->n_valid : -1, e4);
  AD_CHECK(a4 && a4->n_valid == NF);
  AD_CHECK_MSG(e4 < 0.2, "4 markers with gaps: %.4f %%", e4);
  /* The consistent path: 3 markers lose the long gaps. */
  AD_CHECK(a3 && a3->n_valid <= NF - 41);
  /* … and says so: the 11-frame HA1 gap and the 30-frame FA2 gap. */
  int saw_hand = 0, saw_fore = 0;
  for (size_t i = 0; a3 && i < a3->n_exclusions; i++) {
    const AdExclusion *e = &a3->exclusions[i];
    char text[256];
    ad_exclusion_format(text, sizeof text, e, &p3);
    printf("  3 markers: frames %zu-%zu %s\n", e->first, e->last, text);
    saw_hand |= e->code == AD_EXCL_GAP && e->segment == 2 && e->first == 120 && e->last == 130 &&
                e->missing == 1u && e->min_seen == 2 && strstr(text, "HA1") != NULL;
    saw_fore |= e->code == AD_EXCL_GAP && e->segment == 1 && e->first == 200 && e->last == 229 &&
                e->missing == 2u;
  }
  AD_CHECK(saw_hand && saw_fore);
  ad_analysis_free(a3);
  ad_analysis_free(a4);
  lab_free(&lab);
}

static void test_noise(void)
{
  double e[2][3];
  for (int seed = 0; seed < 3; seed++) {
    Lab lab;
    AD_CHECK(lab_make(&lab, 0.001, 11 + (uint64_t)seed));
    AdProtocol p3 = ad_protocol_default(), p4 = four_markers();
    AdAnalysis *a3 = analyse(&lab, &p3), *a4 = analyse(&lab, &p4);
    e[0][seed] = worst_error(a3, &lab);
    e[1][seed] = worst_error(a4, &lab);
    ad_analysis_free(a3);
    ad_analysis_free(a4);
    lab_free(&lab);
  }
  double m3 = (e[0][0] + e[0][1] + e[0][2]) / 3, m4 = (e[1][0] + e[1][1] + e[1][2]) / 3;
  printf("1 mm noise, 3 seeds: mean worst torque error 3 markers %.3f %%, 4 markers %.3f %%\n",
         m3, m4);
  AD_CHECK_MSG(m4 <= 1.05 * m3, "4 markers %.3f %% against 3 markers %.3f %%", m4, m3);
}

/* MC2 is the static hand_radial landmark and the dynamic hand_1 marker. */
static void test_static_and_dynamic_role(void)
{
  Lab lab;
  AD_CHECK(lab_make(&lab, 0.0, 1));
  AdProtocol p = ad_protocol_default();
  snprintf(p.name[AD_MK_DYNAMIC + 6], sizeof p.name[0], "MC2");
  AdAnalysis *a = analyse(&lab, &p);
  double e = worst_error(a, &lab);
  printf("MC2 as hand_radial and hand_1: worst torque error %.4f %%\n", e);
  AD_CHECK_MSG(e < 0.2, "%.4f %%", e);
  /* hand_1's static place is MC2's: the hand end ∓ 35 mm along the hand's y. */
  if (a) {
    const AdStaticTrial *st = &a->static_trial;
    AdVec3 mc2 = ad_v3_sub(st->seg_marker[2][0], st->joint[3]);
    AD_CHECK_ABS(ad_v3_dot(mc2, ad_m3_col(st->R_ground_anat[2], 1)), -0.035, 1e-9);
    AD_CHECK(a->n_valid == NF);
  }
  ad_analysis_free(a);
  lab_free(&lab);
}

/* Planted causes, one stretch each. */
static void test_planted_causes(void)
{
  Lab lab;
  AD_CHECK(lab_make(&lab, 0.0, 1));
  AdProtocol p4 = four_markers();
  /* Hand: HA1, HA2, HA4 missing in frames 40–69 (1 of 4 seen). */
  for (size_t f = 40; f < 70; f++) {
    ad_trc_set_missing(lab.dy, f, 6);
    ad_trc_set_missing(lab.dy, f, 7);
    ad_trc_set_missing(lab.dy, f, 11);
  }
  /* Forearm: FA4 50 mm off its place in frames 150–169 (an outlier the
   * fit leaves out), FA1 and FA4 80 mm off in frames 300–319 (no single
   * outlier explains that). */
  for (size_t f = 150; f < 170; f++) {
    AdVec3 q = ad_trc_point(lab.dy, f, 10);
    ad_trc_set_point(lab.dy, f, 10, ad_v3_add(q, ad_v3(0.0, 0.05, 0.0)));
  }
  for (size_t f = 300; f < 320; f++) {
    ad_trc_set_point(lab.dy, f, 3, ad_v3_add(ad_trc_point(lab.dy, f, 3), ad_v3(0.0, 0.08, 0.0)));
    ad_trc_set_point(lab.dy, f, 10, ad_v3_add(ad_trc_point(lab.dy, f, 10), ad_v3(0.0, 0.0, -0.08)));
  }
  /* Arm: all 4 markers on one line in frames 250–265. */
  for (size_t f = 250; f < 266; f++) {
    AdVec3 o = ad_trc_point(lab.dy, f, 0);
    ad_trc_set_point(lab.dy, f, 1, ad_v3_add(o, ad_v3(0.01, 0.02, 0.03)));
    ad_trc_set_point(lab.dy, f, 2, ad_v3_add(o, ad_v3(0.02, 0.04, 0.06)));
    ad_trc_set_point(lab.dy, f, 9, ad_v3_add(o, ad_v3(-0.01, -0.02, -0.03)));
  }
  AdAnalysis *a = analyse(&lab, &p4);
  if (!a) {
    lab_free(&lab);
    return;
  }
  static const struct {
    size_t first, last;
    int code, segment;
  } want[3] = {{40, 69, AD_EXCL_GAP, 2}, {250, 265, AD_EXCL_COLLINEAR, 0},
               {300, 319, AD_EXCL_RESIDUAL, 1}};
  AD_CHECK_MSG(a->n_exclusions == 3, "%zu stretches", a->n_exclusions);
  AD_CHECK(a->n_valid == NF - 30 - 16 - 20);
  /* The outlier: left out, the frames analysed, the torques right. */
  int n_out = 0;
  for (size_t f = 0; f < NF; f++)
    n_out += a->seg_check[3 * f + 1].outlier == 8u;
  AD_CHECK_MSG(n_out == 20, "FA4 left out in %d frames", n_out);
  double worst = 0.0;
  for (size_t f = 150; f < 170; f++)
    for (int j = 0; j < 7; j++)
      worst = fmax(worst, fabs(a->torque[f * 7 + (size_t)j] - lab.t->torque[f * 7 + (size_t)j]));
  printf("outlier FA4 left out in %d frames; torque error there %.2g N m\n", n_out, worst);
  AD_CHECK_MSG(worst < 1e-3, "torque error %.3g N m where FA4 was an outlier", worst);
  for (size_t i = 0; i < a->n_exclusions; i++) {
    char text[256];
    ad_exclusion_format(text, sizeof text, &a->exclusions[i], &p4);
    printf("  planted: frames %zu-%zu %s\n", a->exclusions[i].first, a->exclusions[i].last, text);
  }
  for (int w = 0; w < 3 && a->n_exclusions == 3; w++) {
    const AdExclusion *e = &a->exclusions[w];
    AD_CHECK(e->first == want[w].first && e->last == want[w].last);
    AD_CHECK(e->code == want[w].code && e->segment == want[w].segment);
  }
  if (a->n_exclusions == 3) {
    const AdExclusion *g = &a->exclusions[0], *r = &a->exclusions[2];
    AD_CHECK(g->missing == (1u | 2u | 8u) && g->min_seen == 1 && g->n_markers == 4);
    /* Two of 4 markers 80 mm off: whatever the fit does, the 4 errors
     * cannot all be below 80 mm / 4 ... the RMS is far above 10 mm. */
    AD_CHECK_MSG(r->value_m > 0.02 && r->value_m < 0.08, "residual %.1f mm", r->value_m * 1e3);
    char text[256];
    ad_exclusion_format(text, sizeof text, g, &p4);
    AD_CHECK_MSG(strcmp(text, "gap hand: HA1 HA2 HA4 missing (1 of 4 seen)") == 0, "%s", text);
  }
  /* The segment checks are kept frame by frame. */
  AD_CHECK(a->seg_check[3 * 45 + 2].code == AD_SEG_GAP && a->seg_check[3 * 45 + 2].n_seen == 1);
  AD_CHECK(a->seg_check[3 * 45 + 1].code == AD_SEG_OK);
  AD_CHECK(isfinite(a->seg_check[3 * 45 + 1].residual_m) &&
           a->seg_check[3 * 45 + 1].residual_m < 1e-9);
  ad_analysis_free(a);
  lab_free(&lab);
}

static void test_weighted_fit(void)
{
  AdVec3 ref[5] = {{0.1, 0, 0}, {0, 0.08, 0.01}, {-0.05, -0.02, 0.06}, {0.03, 0.05, -0.04},
                   {0.02, -0.07, 0.03}};
  AdMat3 R = ml_rotvec(ad_v3(0.3, -0.5, 0.9));
  AdVec3 d = ad_v3(0.4, -0.2, 1.0), obs[5];
  for (int i = 0; i < 5; i++)
    obs[i] = ad_v3_add(ad_m3_mul_v(R, ref[i]), d);
  obs[3] = ad_v3(1e3, -7e2, NAN); /* a gap: garbage, weight 0 */
  double w[5] = {1, 2, 0.5, 0, 1};
  AdRigidFit fit;
  AD_CHECK(ad_pose_rigid_fit_weighted(&fit, ref, obs, w, 5, AD_POSE_MIN_SPREAD_M, NULL) == AD_OK);
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      AD_CHECK_ABS(fit.R.m[r][c], R.m[r][c], 1e-12);
  AD_CHECK_ABS(ad_v3_norm(ad_v3_sub(fit.d, d)), 0.0, 1e-12);
  AD_CHECK(fit.n_used == 4 && fit.rms_m < 1e-12);
  /* Weight 2 = the marker twice (noisy markers: an unweighted fit of the
   * duplicated set is the reference). */
  AdVec3 noisy[5], ref6[6], obs6[6];
  for (int i = 0; i < 5; i++)
    noisy[i] = ad_v3_add(ad_m3_mul_v(R, ref[i]), ad_v3_add(d, ad_v3(0.002 * (i - 2), 0.001 * i,
                                                                    -0.0015 * (i % 2))));
  for (int i = 0; i < 5; i++)
    ref6[i] = ref[i], obs6[i] = noisy[i];
  ref6[5] = ref[1], obs6[5] = noisy[1];
  double w2[5] = {1, 2, 1, 1, 1};
  AdRigidFit f2, f6;
  AD_CHECK(ad_pose_rigid_fit_weighted(&f2, ref, noisy, w2, 5, AD_POSE_MIN_SPREAD_M, NULL) ==
           AD_OK);
  AD_CHECK(ad_pose_rigid_fit(&f6, ref6, obs6, NULL, 6, AD_POSE_MIN_SPREAD_M, NULL) == AD_OK);
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      AD_CHECK_ABS(f2.R.m[r][c], f6.R.m[r][c], 1e-12);
  AD_CHECK_ABS(f2.rms_m, f6.rms_m, 1e-12);
  /* Too few weighted markers, too many markers. */
  double w3[5] = {1, 0, 0, 0, 1};
  AD_CHECK(ad_pose_rigid_fit_weighted(&fit, ref, obs, w3, 5, AD_POSE_MIN_SPREAD_M, NULL) ==
           AD_ERR_BAD_INPUT);
  AD_CHECK(ad_pose_rigid_fit_weighted(&fit, ref, obs, w3, AD_POSE_MAX_WEIGHTED + 1,
                                      AD_POSE_MIN_SPREAD_M, NULL) == AD_ERR_RANGE);
}

static void test_protocol_files(void)
{
  static const char *const base =
      "role,marker\nshoulder_centre,SHO\nelbow_lateral,ELL\nelbow_medial,ELM\n"
      "wrist_radial,WRR\nwrist_ulnar,WRU\nhand_radial,MC2\nhand_ulnar,MC5\narm_1,UA1\n"
      "arm_2,UA2\narm_3,UA3\nforearm_1,FA1\nforearm_2,FA2\nforearm_3,FA3\nhand_1,HA1\n"
      "hand_2,HA2\n";
  char path[256], text[2048];
  snprintf(path, sizeof path, "/tmp/armdyn-markers-test-%d.csv", (int)getpid());
  AdProtocol p;
  AdError err;
  /* Good: extra markers, a shared static/dynamic marker, the thorax. */
  snprintf(text, sizeof text,
           "%shand_3,MC5\narm_4,UA4\narm_5,UA5\nhand_4,HA3\nthorax_c7,C7\nthorax_t8,T8\n"
           "thorax_ij,IJ\nthorax_px,PX\n",
           base);
  AD_CHECK(ad_test_write_file(path, text));
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_protocol_read(&p, path, &err) == AD_OK, "%s", err.message);
  AD_CHECK(ad_protocol_n_markers(&p, 0) == 5 && ad_protocol_n_markers(&p, 1) == 3 &&
           ad_protocol_n_markers(&p, 2) == 4);
  AD_CHECK(strcmp(ad_protocol_marker(&p, 0, 4), "UA5") == 0);
  AD_CHECK(strcmp(ad_protocol_marker(&p, 2, 2), "MC5") == 0);
  AD_CHECK(strcmp(ad_protocol_marker(&p, 2, 3), "HA3") == 0);
  AD_CHECK(p.have_thorax && strcmp(p.thorax[AD_THX_PX], "PX") == 0);
  /* The example shipped in data/protocols. */
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_protocol_read(&p, AD_DATA_DIR "/protocols/clusters-thorax.csv", &err) == AD_OK,
               "%s", err.message);
  AD_CHECK(ad_protocol_n_markers(&p, 0) == 4 && ad_protocol_n_markers(&p, 1) == 4 &&
           ad_protocol_n_markers(&p, 2) == 5 && p.have_thorax &&
           p.shoulder_method == AD_SHOULDER_CENTRE_SCORE &&
           strcmp(ad_protocol_marker(&p, 2, 4), "MC5") == 0);
  /* Bad ones: the error names the file, the line and the reason. */
  static const struct {
    const char *tail, *needle;
  } bad[] = {
      {"hand_3,HA3\narm_5,UA5\n", ":18: role 'arm_5' given without 'arm_4'"},
      {"hand_3,HA3\narm_4,UA1\n", ":18: marker 'UA1' already plays role 'arm_1'"},
      {"hand_3,ELL\nhand_4,ELL\n", ":18: marker 'ELL' already plays role 'hand_3'"},
      {"hand_3,HA3\nhand_4,HA4\nhand_4,HA5\n", ":19: role 'hand_4' given twice"},
      {"hand_3,HA3\nthorax_c7,C7\n", "thorax needs all four roles"},
      {"hand_3,HA3\nhand_9,HA9\n", ":18: role 'hand_9' given without 'hand_4'"},
  };
  for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
    snprintf(text, sizeof text, "%s%s", base, bad[b].tail);
    AD_CHECK(ad_test_write_file(path, text));
    ad_error_clear(&err);
    AD_CHECK(ad_protocol_read(&p, path, &err) == AD_ERR_PARSE);
    AD_CHECK_MSG(strstr(err.message, bad[b].needle) != NULL && strstr(err.message, path),
                 "%s", err.message);
  }
  remove(path);
}

/* --neutral static: a static posture with humeral rotation −33°, elbow
 * flexion 25°, wrist flexion −29° (the marker-defined frames at
 * rest). The static posture's angles come out as posed; relative angles
 * are 0 when the static trial itself is analysed and truth − posture
 * along the motion; torques do not change. */
static void test_neutral_static(void)
{
  static const double pose_deg[AD_N_JOINT_ANGLES] = {4.0, 6.0, -33.0, 25.0, 12.0, -29.0, 7.0};
  Lab lab;
  AD_CHECK(lab_make_posed(&lab, 0.0, 1, pose_deg));
  AdProtocol p4 = four_markers();
  AdAnalysis *an = analyse_as(lab.st, lab.dy, &p4, AD_NEUTRAL_ANATOMICAL);
  AdAnalysis *as = analyse_as(lab.st, lab.dy, &p4, AD_NEUTRAL_STATIC);
  /* The static trial as a dynamic one: 30 frames of the static posture. */
  AdTrc *st_dyn = ad_trc_new(NS, 12, RATE);
  for (int k = 0; k < 12; k++) {
    const char *name = k < 9 ? lab.dy->names[k] : extra_name[k - 9];
    int idx = ad_trc_find(lab.st, name);
    ad_trc_set_name(st_dyn, (size_t)k, name);
    for (size_t f = 0; f < NS; f++)
      ad_trc_set_point(st_dyn, f, (size_t)k, ad_trc_point(lab.st, f, (size_t)idx));
  }
  AdAnalysis *a0 = analyse_as(lab.st, st_dyn, &p4, AD_NEUTRAL_STATIC);
  if (an && as && a0) {
    double e_pose = 0.0, e_zero = 0.0, e_rel = 0.0, e_tq = 0.0;
    for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
      e_pose = fmax(e_pose, fabs(as->static_angle[j] * 180.0 / AD_PI - pose_deg[j]));
    for (size_t f = 0; f < NS; f++)
      for (int j = 0; j < AD_N_JOINT_ANGLES && a0->valid[f]; j++)
        e_zero = fmax(e_zero, fabs(a0->angle[f * 7 + (size_t)j]) * 180.0 / AD_PI);
    int n0 = a0->n_valid;
    for (size_t f = 0; f < NF; f++) {
      if (!as->valid[f] || !an->valid[f])
        continue;
      for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
        double want = lab.t->angle[f * 7 + (size_t)j] - pose_deg[j] * AD_PI / 180.0;
        double d = remainder(as->angle[f * 7 + (size_t)j] - want, 2.0 * AD_PI);
        e_rel = fmax(e_rel, fabs(d) * 180.0 / AD_PI);
        e_tq = fmax(e_tq, fabs(as->torque[f * 7 + (size_t)j] - an->torque[f * 7 + (size_t)j]));
      }
    }
    printf("neutral static: posture angles off by %.2g deg, static trial %.2g deg from 0 "
           "(%d of %d frames), motion %.2g deg from truth - posture, torques %.2g N m apart\n",
           e_pose, e_zero, n0, NS, e_rel, e_tq);
    AD_CHECK_MSG(e_pose < 1e-6, "%g deg", e_pose);
    AD_CHECK_MSG(n0 == NS && e_zero < 1e-3, "%g deg", e_zero);
    AD_CHECK_MSG(e_rel < 0.05, "%g deg", e_rel);
    AD_CHECK(e_tq == 0.0);
    AD_CHECK(as->n_valid == NF && an->neutral == AD_NEUTRAL_ANATOMICAL);
  }
  ad_analysis_free(an);
  ad_analysis_free(as);
  ad_analysis_free(a0);
  ad_trc_free(st_dyn);
  lab_free(&lab);
}

/* Bad input: an extra marker missing from either trial is an error that
 * names it and its role; a thorax marker likewise; nothing crashes. */
static void test_missing_extra(void)
{
  Lab lab;
  AD_CHECK(lab_make(&lab, 0.0, 1));
  AdProtocol p4 = four_markers();
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.protocol = p4;
  AdAnalysis *a = NULL;
  AdError err;
  ad_trc_set_name(lab.dy, 10, "FA4X");
  ad_error_clear(&err);
  AD_CHECK(ad_analysis_run(&a, lab.st, lab.dy, &o, &err) == AD_ERR_BAD_INPUT && !a);
  AD_CHECK_MSG(strstr(err.message, "dynamic trial: marker FA4 (forearm_4)") != NULL, "%s",
               err.message);
  ad_trc_set_name(lab.dy, 10, "FA4");
  for (size_t f = 0; f < NS; f++)
    ad_trc_set_missing(lab.st, f, AD_MK_N_ROLES + 2);
  ad_error_clear(&err);
  AD_CHECK(ad_analysis_run(&a, lab.st, lab.dy, &o, &err) == AD_ERR_BAD_INPUT && !a);
  AD_CHECK_MSG(strstr(err.message, "static trial: marker HA4 (hand_4) is missing in every frame"),
               "%s", err.message);
  for (size_t f = 0; f < NS; f++)
    ad_trc_set_point(lab.st, f, AD_MK_N_ROLES + 2, ad_trc_point(lab.st, 0, AD_MK_HAND_RAD));
  o.protocol.have_thorax = 1;
  for (int k = 0; k < AD_THX_N; k++)
    snprintf(o.protocol.thorax[k], sizeof o.protocol.thorax[k], "T%d", k);
  ad_error_clear(&err);
  AD_CHECK(ad_analysis_run(&a, lab.st, lab.dy, &o, &err) == AD_ERR_BAD_INPUT && !a);
  AD_CHECK_MSG(strstr(err.message, "static trial: thorax marker T0 is not in the file"), "%s",
               err.message);
  lab_free(&lab);
}

int main(void)
{
  AD_TEST_RUN(test_missing_extra);
  AD_TEST_RUN(test_neutral_static);
  AD_TEST_RUN(test_weighted_fit);
  AD_TEST_RUN(test_protocol_files);
  AD_TEST_RUN(test_four_markers_and_gaps);
  AD_TEST_RUN(test_static_and_dynamic_role);
  AD_TEST_RUN(test_planted_causes);
  AD_TEST_RUN(test_noise);
  return ad_test_finish();
}
