/* Issue 10, "any number ≥ 3 per segment": clusters beyond the old limit of
 * 8 markers, read from protocol files.
 *
 * Truth: the virtual lab (vlab_trial.h) — a random arm motion, its exact
 * torques, and every extra marker placed on its body by the lab's own
 * forward kinematics (ad_vlab_markers with the marker in a slot of that
 * body), never by the rigid fit under test.
 *  - 12 markers on the upper arm (arm_4 … arm_12 in the protocol file),
 *    dropping in and out: in every 10-frame block half of them are
 *    missing, each for 60 frames at a time (longer than a gap is filled),
 *    the three of the default protocol included. Every frame is analysed
 *    and the torques are those of the lab; the default 3 markers on the
 *    same data lose most frames. A stretch with only 2 seen is excluded as
 *    a gap naming the 10 missing markers (the mask computed here from the
 *    pattern).
 *  - 32 markers on the forearm (the limit): half of them missing for 60
 *    frames, the other half for another 60; a 20-frame stretch with only
 *    markers 31 and 32 seen is a gap whose mask has bits beyond 16 (the
 *    old masks had 16) and whose text names all 30 missing ones.
 *  - bad protocol files (arm_40 and arm_33 beyond the limit, a hole in
 *    arm_4 … arm_12, a leading zero) are refused naming the file and line.
 * The protocol files with 12 and 32 markers are refused by the old reader
 * ("unknown marker role 'arm_9'"), so the test fails against it.
 */
#include "ad_test.h"
#include "armdyn/analysis.h"
#include "armdyn/exclusions.h"
#include "armdyn/pose.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

enum { RATE = 60, NF = 360, NS = 30, N_MAX = AD_SEG_MARKERS_MAX };

static char path[256]; /* the protocol files written and read */

static const char *const seg_role[3] = {"arm", "forearm", "hand"};
static const char *const seg_prefix[3] = {"UA", "FA", "HA"};

/* Marker k ≥ 3 of segment g in its body frame (model.h: x proximal, origin
 * at the CoM): along 15–85 % of the segment, on a helix about its axis at
 * 40–60 mm — no three of them on a line. */
static AdVec3 extra_body(const AdVlabSubject *s, int g, int k)
{
  double a = s->model.body[g].a, len = a + s->model.body[g].b;
  double u = 0.15 + 0.7 * (double)(k % 11) / 10.0;
  double phi = 2.39996 * k, r = 0.04 + 0.002 * (k % 10);
  return ad_v3(a - u * len, r * cos(phi), r * sin(phi));
}

typedef struct {
  AdVlabTrial *t;
  int g, n;       /* segment with n markers (3 default, n − 3 extra) */
  AdTrc *st, *dy; /* static: 16 + extras; dynamic: 9 + extras */
} Lab;

/* The n markers of segment g at joint angles `angle`: the default 3, then
 * the extras, 9 at a time through the lab's dynamic slots. */
static void segment_markers(AdVec3 *out, const AdVlabSubject *s, int g, int n,
                            const double *angle)
{
  AdVec3 m[AD_MK_N_ROLES];
  AD_CHECK(ad_vlab_markers(m, s, angle, NULL) == AD_OK);
  for (int k = 0; k < 3; k++)
    out[k] = m[AD_MK_DYNAMIC + 3 * g + k];
  for (int k0 = 3; k0 < n; k0 += 9) {
    AdVlabSubject s2 = *s;
    for (int j = 0; j < 9 && k0 + j < n; j++) {
      s2.segment[AD_MK_DYNAMIC + j] = s->segment[AD_MK_DYNAMIC + 3 * g];
      s2.marker_body[AD_MK_DYNAMIC + j] = extra_body(s, g, k0 + j);
    }
    AD_CHECK(ad_vlab_markers(m, &s2, angle, NULL) == AD_OK);
    for (int j = 0; j < 9 && k0 + j < n; j++)
      out[k0 + j] = m[AD_MK_DYNAMIC + j];
  }
}

static void marker_name(char *buf, size_t size, int g, int k)
{
  snprintf(buf, size, "%s%d", seg_prefix[g], k + 1);
}

static int lab_make(Lab *lab, int g, int n)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.2, 0.4, 1.1));
  AdMotion mo;
  AD_CHECK(ad_motion_random(&mo, 7, (double)NF / RATE, NULL) == AD_OK);
  lab->t = NULL;
  lab->g = g;
  lab->n = n;
  if (ad_vlab_trial_new(&lab->t, &s, &mo, RATE, NF, NS, NULL) != AD_OK)
    return 0;
  AdProtocol p = ad_protocol_default();
  int nx = n - 3;
  lab->st = ad_trc_new(NS, (size_t)(AD_MK_N_ROLES + nx), RATE);
  lab->dy = ad_trc_new(NF, (size_t)(9 + nx), RATE);
  if (!lab->st || !lab->dy)
    return 0;
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    ad_trc_set_name(lab->st, (size_t)r, p.name[r]);
  for (int k = 0; k < 9; k++)
    ad_trc_set_name(lab->dy, (size_t)k, p.name[AD_MK_DYNAMIC + k]);
  for (int k = 0; k < nx; k++) {
    char name[16];
    marker_name(name, sizeof name, g, 3 + k);
    ad_trc_set_name(lab->st, (size_t)(AD_MK_N_ROLES + k), name);
    ad_trc_set_name(lab->dy, (size_t)(9 + k), name);
  }
  AdVec3 all[AD_MK_N_ROLES], seg[N_MAX];
  const AdVlabSubject *sub = &lab->t->subject;
  AD_CHECK(ad_vlab_markers(all, sub, sub->static_angle, NULL) == AD_OK);
  segment_markers(seg, sub, g, n, sub->static_angle);
  for (size_t f = 0; f < NS; f++) {
    for (int r = 0; r < AD_MK_N_ROLES; r++)
      ad_trc_set_point(lab->st, f, (size_t)r, all[r]);
    for (int k = 0; k < nx; k++)
      ad_trc_set_point(lab->st, f, (size_t)(AD_MK_N_ROLES + k), seg[3 + k]);
  }
  for (size_t f = 0; f < NF; f++) {
    const double *angle = lab->t->angle + 7 * f;
    AD_CHECK(ad_vlab_markers(all, sub, angle, NULL) == AD_OK);
    segment_markers(seg, sub, g, n, angle);
    for (int k = 0; k < 9; k++)
      ad_trc_set_point(lab->dy, f, (size_t)k, all[AD_MK_DYNAMIC + k]);
    for (int k = 0; k < 3; k++) /* the same places by both routes */
      AD_CHECK(ad_v3_norm(ad_v3_sub(seg[k], all[AD_MK_DYNAMIC + 3 * g + k])) < 1e-15);
    for (int k = 0; k < nx; k++)
      ad_trc_set_point(lab->dy, f, (size_t)(9 + k), seg[3 + k]);
  }
  return 1;
}

static void lab_free(Lab *lab)
{
  ad_trc_free(lab->st);
  ad_trc_free(lab->dy);
  ad_vlab_trial_free(lab->t);
}

/* The dynamic-trial column of the lab's segment marker k. */
static size_t column(const Lab *lab, int k)
{
  return k < 3 ? (size_t)(3 * lab->g + k) : (size_t)(9 + k - 3);
}

/* The default protocol's 16 rows (lines 2–17). */
static const char *const base_rows =
    "role,marker\nshoulder_centre,SHO\nelbow_lateral,ELL\nelbow_medial,ELM\n"
    "wrist_radial,WRR\nwrist_ulnar,WRU\nhand_radial,MC2\nhand_ulnar,MC5\narm_1,UA1\n"
    "arm_2,UA2\narm_3,UA3\nforearm_1,FA1\nforearm_2,FA2\nforearm_3,FA3\nhand_1,HA1\n"
    "hand_2,HA2\nhand_3,HA3\n";

/* Reads the protocol of the lab's n markers on segment g from a file. */
static int read_protocol(AdProtocol *p, int g, int n)
{
  static char text[8192];
  size_t len = (size_t)snprintf(text, sizeof text, "%s", base_rows);
  for (int k = 3; k < n; k++) {
    char name[16];
    marker_name(name, sizeof name, g, k);
    len += (size_t)snprintf(text + len, sizeof text - len, "%s_%d,%s\n", seg_role[g], k + 1, name);
  }
  AD_CHECK(ad_test_write_file(path, text));
  AdError err;
  ad_error_clear(&err);
  AdStatus st = ad_protocol_read(p, path, &err);
  AD_CHECK_MSG(st == AD_OK, "%d markers: %s", n, err.message);
  return st == AD_OK;
}

static AdAnalysis *analyse(const Lab *lab, const AdProtocol *p)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.protocol = *p;
  AdAnalysis *a = NULL;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_analysis_run(&a, lab->st, lab->dy, &o, &err) == AD_OK, "%s", err.message);
  return a;
}

/* Worst torque error over the valid frames 0.5 s or more from either end,
 * in % of each component's true range. */
static double worst_valid_error(const AdAnalysis *a, const AdVlabTrial *t)
{
  double range[7], worst = 0.0;
  ml_torque_range(range, t);
  for (size_t f = RATE / 2; a && f + RATE / 2 < NF; f++)
    for (int j = 0; j < 7 && a->valid[f]; j++) {
      double e = fabs(a->torque[f * 7 + (size_t)j] - t->torque[f * 7 + (size_t)j]);
      worst = fmax(worst, 100.0 * e / range[j]);
    }
  return a ? worst : HUGE_VAL;
}

/* 12 markers on the upper arm, half of them missing at any time. */
static void test_twelve_dropping(void)
{
  enum { N = 12 };
  Lab lab;
  AD_CHECK(lab_make(&lab, 0, N));
  AdProtocol p12, p3 = ad_protocol_default();
  if (!read_protocol(&p12, 0, N)) {
    lab_free(&lab);
    return;
  }
  AD_CHECK(ad_protocol_n_markers(&p12, 0) == N && ad_protocol_n_markers(&p12, 1) == 3);
  AD_CHECK(strcmp(ad_protocol_marker(&p12, 0, 11), "UA12") == 0);
  /* Marker k is missing in frame f when ((f / 10 + k) mod 12) < 6: 6 of
   * 12 seen in every frame, each missing for 60 frames at a time. */
  for (size_t f = 0; f < NF; f++)
    for (int k = 0; k < N; k++)
      if ((f / 10 + (size_t)k) % N < 6)
        ad_trc_set_missing(lab.dy, f, column(&lab, k));
  AdAnalysis *a = analyse(&lab, &p12), *a3 = analyse(&lab, &p3);
  double e = worst_valid_error(a, lab.t);
  printf("12 arm markers, 6 seen per frame: %d of %d frames analysed (3 markers: %d), worst "
         "torque error %.5f %% of range\n",
         a ? a->n_valid : -1, NF, a3 ? a3->n_valid : -1, e);
  AD_CHECK(a && a->n_valid == NF && a->n_exclusions == 0);
  AD_CHECK(a && a->static_trial.n_seg_markers[0] == N);
  AD_CHECK_MSG(e < 0.01, "worst torque error %.5f %%", e);
  AD_CHECK(a3 && a3->n_valid < NF / 2);
  ad_analysis_free(a);
  ad_analysis_free(a3);
  /* Frames 300–311: only UA2 and UA4 seen (both seen there by the
   * pattern, UA1 … UA5 are). */
  uint32_t want = 0;
  for (size_t f = 300; f < 312; f++)
    for (int k = 0; k < N; k++) {
      if (k == 1 || k == 3)
        continue;
      ad_trc_set_missing(lab.dy, f, column(&lab, k));
      want |= UINT32_C(1) << k;
    }
  a = analyse(&lab, &p12);
  if (a) {
    printf("  2 seen in frames 300-311: %d frames analysed, %zu stretch(es)\n", a->n_valid,
           a->n_exclusions);
    AD_CHECK_MSG(a->n_exclusions == 1 && a->n_valid == NF - 12, "%zu stretches, %d frames",
                 a->n_exclusions, a->n_valid);
  }
  if (a && a->n_exclusions == 1) {
    const AdExclusion *x = &a->exclusions[0];
    char text[AD_EXCLUSION_TEXT_MAX];
    ad_exclusion_format(text, sizeof text, x, &p12);
    printf("  %s\n", text);
    AD_CHECK(x->first == 300 && x->last == 311 && x->code == AD_EXCL_GAP && x->segment == 0);
    AD_CHECK(x->min_seen == 2 && x->n_markers == N && x->missing == want);
    AD_CHECK_MSG(strcmp(text, "gap arm: UA1 UA3 UA5 UA6 UA7 UA8 UA9 UA10 UA11 UA12 missing "
                              "(2 of 12 seen)") == 0,
                 "%s", text);
  }
  ad_analysis_free(a);
  lab_free(&lab);
}

/* 32 markers on the forearm: the limit. */
static void test_limit(void)
{
  enum { N = N_MAX };
  Lab lab;
  AD_CHECK(lab_make(&lab, 1, N));
  AdProtocol p;
  if (!read_protocol(&p, 1, N)) {
    lab_free(&lab);
    return;
  }
  AD_CHECK(ad_protocol_n_markers(&p, 1) == N && ad_protocol_n_markers(&p, 0) == 3);
  for (size_t f = 100; f < 160; f++)
    for (int k = N / 2; k < N; k++)
      ad_trc_set_missing(lab.dy, f, column(&lab, k));
  for (size_t f = 200; f < 260; f++)
    for (int k = 0; k < N / 2; k++)
      ad_trc_set_missing(lab.dy, f, column(&lab, k));
  AdAnalysis *a = analyse(&lab, &p);
  double e = worst_valid_error(a, lab.t);
  printf("32 forearm markers, 16 seen in frames 100-159 and 200-259: %d of %d frames analysed, "
         "worst torque error %.5f %% of range\n",
         a ? a->n_valid : -1, NF, e);
  AD_CHECK_MSG(e < 0.01, "worst torque error %.5f %%", e);
  AD_CHECK(a && a->n_valid == NF && a->n_exclusions == 0);
  ad_analysis_free(a);
  for (size_t f = 300; f < 320; f++)
    for (int k = 0; k < N - 2; k++)
      ad_trc_set_missing(lab.dy, f, column(&lab, k));
  a = analyse(&lab, &p);
  printf("  2 seen in frames 300-319: %d frames analysed, %zu stretch(es)\n", a ? a->n_valid : -1,
         a ? a->n_exclusions : 0);
  AD_CHECK(a && a->n_valid == NF - 20 && a->n_exclusions == 1);
  if (a && a->n_exclusions == 1) {
    const AdExclusion *x = &a->exclusions[0];
    AD_CHECK(x->first == 300 && x->last == 319 && x->segment == 1 && x->min_seen == 2);
    AD_CHECK_MSG(x->missing == UINT32_C(0x3fffffff), "mask %#x", (unsigned)x->missing);
    char text[AD_EXCLUSION_TEXT_MAX], want[AD_EXCLUSION_TEXT_MAX];
    size_t len = (size_t)snprintf(want, sizeof want, "gap forearm:");
    for (int k = 0; k < N - 2; k++)
      len += (size_t)snprintf(want + len, sizeof want - len, " FA%d", k + 1);
    snprintf(want + len, sizeof want - len, " missing (2 of 32 seen)");
    ad_exclusion_format(text, sizeof text, x, &p);
    AD_CHECK_MSG(strcmp(text, want) == 0, "%s", text);
  }
  ad_analysis_free(a);
  lab_free(&lab);
}

/* Bad files: refused naming the file, the line and the reason. */
static void test_bad_files(void)
{
  static const struct {
    const char *tail, *needle;
  } bad[] = {
      {"arm_40,UA40\n", ":18: role 'arm_40' is beyond the limit of 32 markers per segment"},
      {"arm_4,UA4\nforearm_33,FA33\n", ":19: role 'forearm_33' is beyond the limit of 32"},
      {"hand_4,HA4\nhand_5,HA5\nhand_6,HA6\nhand_8,HA8\nhand_9,HA9\n",
       ":21: role 'hand_8' given without 'hand_7'"},
      {"arm_4,UA4\narm_5,UA5\narm_6,UA6\narm_7,UA7\narm_8,UA8\narm_9,UA9\narm_10,UA10\n"
       "arm_12,UA12\n",
       ":25: role 'arm_12' given without 'arm_11'"},
      {"arm_04,UA4\n", ":18: unknown marker role 'arm_04'"},
      {"arm_4x,UA4\n", ":18: unknown marker role 'arm_4x'"},
      {"arm_99999999999999999999,UA4\n", ":18: role 'arm_99999999999999999999' is beyond"},
  };
  char text[2048];
  for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
    snprintf(text, sizeof text, "%s%s", base_rows, bad[b].tail);
    AD_CHECK(ad_test_write_file(path, text));
    AdProtocol p;
    AdError err;
    ad_error_clear(&err);
    AD_CHECK(ad_protocol_read(&p, path, &err) == AD_ERR_PARSE);
    AD_CHECK_MSG(strstr(err.message, bad[b].needle) != NULL && strstr(err.message, path) &&
                     err.line > 0,
                 "%s", err.message);
  }
  /* arm_32, the last allowed, with all before it. */
  size_t len = (size_t)snprintf(text, sizeof text, "%s", base_rows);
  for (int k = 4; k <= N_MAX; k++)
    len += (size_t)snprintf(text + len, sizeof text - len, "arm_%d,UA%d\n", k, k);
  AD_CHECK(ad_test_write_file(path, text));
  AdProtocol p;
  AD_CHECK(ad_protocol_read(&p, path, NULL) == AD_OK && ad_protocol_n_markers(&p, 0) == N_MAX &&
           strcmp(ad_protocol_marker(&p, 0, N_MAX - 1), "UA32") == 0);
}

int main(void)
{
  snprintf(path, sizeof path, "/tmp/armdyn-many-markers-%d.csv", (int)getpid());
  AD_TEST_RUN(test_bad_files);
  AD_TEST_RUN(test_twelve_dropping);
  AD_TEST_RUN(test_limit);
  remove(path);
  return ad_test_finish();
}
