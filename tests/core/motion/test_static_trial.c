/* The marker protocol and the static trial (core/src/pose): a static pose
 * built by hand from known frames, lengths and valgus angle is measured
 * back; a left arm mirrored; the shipped protocol file equals the built-in
 * default; the arm-trial conformance file gives Table II's lengths and
 * α = 95°; bad input names the marker. */
#include "ad_test.h"
#include "armdyn/protocol.h"

#include <math.h>
#include <unistd.h>

#define PI 3.14159265358979323846

static AdMat3 rot_axis(AdVec3 u, double a)
{
  u = ad_v3_unit(u);
  AdMat3 k = ad_m3_skew(u), r = ad_m3_identity();
  AdMat3 k2 = ad_m3_mul(k, k);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r.m[i][j] += sin(a) * k.m[i][j] + (1 - cos(a)) * k2.m[i][j];
  return r;
}

/* A static TRC of a right arm: upper-arm frame R1 (columns x, y, z) at
 * shoulder s, forearm x at angle alpha from the arm's y, hand frame R3. */
static AdTrc *make_static(AdVec3 s, double alpha, const double len[3], AdMat3 r[3], int drop)
{
  AdMat3 r1 = rot_axis(ad_v3(0.3, -0.2, 1.0), 0.4);
  AdVec3 y1 = ad_m3_col(r1, 1);
  /* Forearm x: rotate the arm's y by alpha about the arm's z. */
  AdVec3 x2 = ad_m3_mul_v(rot_axis(ad_m3_col(r1, 2), -alpha), y1);
  AdVec3 y2 = ad_v3_unit(ad_v3_sub(y1, ad_v3_scale(x2, ad_v3_dot(y1, x2))));
  AdMat3 r2 = ad_m3_from_cols(x2, y2, ad_v3_cross(x2, y2));
  AdMat3 r3 = ad_m3_mul(r2, rot_axis(ad_v3(0, 1, 0), 0.3));
  r[0] = r1, r[1] = r2, r[2] = r3;
  AdVec3 e = ad_v3_sub(s, ad_v3_scale(ad_m3_col(r1, 0), len[0]));
  AdVec3 w = ad_v3_sub(e, ad_v3_scale(x2, len[1]));
  AdVec3 h = ad_v3_sub(w, ad_v3_scale(ad_m3_col(r3, 0), len[2]));
  AdVec3 joints[4] = {s, e, w, h};
  double half[3] = {0.035, 0.025, 0.04};
  AdTrc *t = ad_trc_new(5, AD_MK_N_ROLES, 60.0);
  AdProtocol p = ad_protocol_default();
  for (int m = 0; m < AD_MK_N_ROLES; m++)
    ad_trc_set_name(t, (size_t)m, p.name[m]);
  for (size_t f = 0; f < 5; f++) {
    double jitter = 1e-4 * ((double)f - 2.0); /* averages out */
    ad_trc_set_point(t, f, AD_MK_SHOULDER, ad_v3_add(s, ad_v3(jitter, 0, 0)));
    for (int g = 0; g < 3; g++) {
      AdVec3 y = ad_m3_col(r[g], 1);
      ad_trc_set_point(t, f, (size_t)(1 + 2 * g), ad_v3_sub(joints[g + 1], ad_v3_scale(y, half[g])));
      ad_trc_set_point(t, f, (size_t)(2 + 2 * g), ad_v3_add(joints[g + 1], ad_v3_scale(y, half[g])));
      for (int k = 0; k < 3; k++) {
        AdVec3 local = ad_v3(-0.3 * len[g] * (k + 1) / 3.0, 0.03 * cos(2.1 * k), 0.03 * sin(2.1 * k) + 0.04);
        ad_trc_set_point(t, f, (size_t)(AD_MK_DYNAMIC + 3 * g + k),
                         ad_v3_add(joints[g], ad_m3_mul_v(r[g], local)));
      }
    }
  }
  if (drop >= 0)
    for (size_t f = 0; f < 5; f++)
      ad_trc_set_missing(t, f, (size_t)drop);
  return t;
}

static double mat_diff(AdMat3 a, AdMat3 b)
{
  double m = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      m = fmax(m, fabs(a.m[i][j] - b.m[i][j]));
  return m;
}

static void test_known_static_pose(void)
{
  double len[3] = {0.29, 0.25, 0.08}, alpha = 97.0 * PI / 180.0;
  AdMat3 r[3];
  AdVec3 s = ad_v3(0.4, -0.2, 1.3);
  AdTrc *t = make_static(s, alpha, len, r, -1);
  AdProtocol p = ad_protocol_default();
  AdStaticTrial st;
  AdError err;
  AD_CHECK(ad_static_trial_build(&st, t, &p, AD_SIDE_RIGHT, &err) == AD_OK);
  AD_CHECK_ABS(st.alpha_rad, alpha, 1e-12);
  for (int g = 0; g < 3; g++) {
    AD_CHECK_ABS(st.length_m[g], len[g], 1e-12);
    AD_CHECK_ABS(mat_diff(st.R_ground_anat[g], r[g]), 0.0, 1e-12);
    for (int k = 0; k < 3; k++) {
      AdVec3 local = ad_v3(-0.3 * len[g] * (k + 1) / 3.0, 0.03 * cos(2.1 * k), 0.03 * sin(2.1 * k) + 0.04);
      AD_CHECK_ABS(ad_v3_norm(ad_v3_sub(st.marker_anat[g][k], local)), 0.0, 1e-12);
    }
  }
  AD_CHECK_ABS(ad_v3_norm(st.joint[0]), 0.0, 1e-15);
  AD_CHECK_ABS(ad_v3_norm(ad_v3_sub(st.origin_lab, s)), 0.0, 1e-12);
  AD_CHECK(st.n_frames == 5);

  /* The same arm mirrored (a left arm in the lab): analysed as the right one. */
  AdTrc *lt = ad_trc_new(5, AD_MK_N_ROLES, 60.0);
  for (int m = 0; m < AD_MK_N_ROLES; m++) {
    ad_trc_set_name(lt, (size_t)m, p.name[m]);
    for (size_t f = 0; f < 5; f++) {
      AdVec3 q = ad_trc_point(t, f, (size_t)m);
      ad_trc_set_point(lt, f, (size_t)m, ad_v3(q.x, -q.y, q.z));
    }
  }
  AdStaticTrial sl;
  AD_CHECK(ad_static_trial_build(&sl, lt, &p, AD_SIDE_LEFT, &err) == AD_OK);
  AD_CHECK_ABS(sl.alpha_rad, alpha, 1e-12);
  for (int g = 0; g < 3; g++)
    AD_CHECK_ABS(mat_diff(sl.R_ground_anat[g], r[g]), 0.0, 1e-12);
  AdVec3 back = ad_static_to_lab(&sl, sl.joint[2]);
  AdVec3 right = ad_static_to_lab(&st, st.joint[2]);
  AD_CHECK_ABS(ad_v3_norm(ad_v3_sub(back, ad_v3(right.x, -right.y, right.z))), 0.0, 1e-12);
  ad_trc_free(lt);
  ad_trc_free(t);
}

static void test_bad_static(void)
{
  double len[3] = {0.29, 0.25, 0.08};
  AdMat3 r[3];
  AdProtocol p = ad_protocol_default();
  AdStaticTrial st;
  AdError err;
  ad_error_clear(&err);
  AdTrc *t = make_static(ad_v3(0, 0, 0), 1.6, len, r, AD_MK_WRIST_ULN);
  AD_CHECK(ad_static_trial_build(&st, t, &p, AD_SIDE_RIGHT, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "WRU") != NULL, "%s", err.message);
  ad_trc_free(t);
  /* A protocol naming a marker the file does not have. */
  snprintf(p.name[AD_MK_DYNAMIC + 4], sizeof p.name[0], "FA2X");
  t = make_static(ad_v3(0, 0, 0), 1.6, len, r, -1);
  AD_CHECK(ad_static_trial_build(&st, t, &p, AD_SIDE_RIGHT, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "FA2X") != NULL, "%s", err.message);
  /* Collinear dynamic markers on the hand. */
  p = ad_protocol_default();
  for (size_t f = 0; f < 5; f++) {
    AdVec3 a = ad_trc_point(t, f, AD_MK_DYNAMIC + 6), b = ad_trc_point(t, f, AD_MK_DYNAMIC + 7);
    ad_trc_set_point(t, f, AD_MK_DYNAMIC + 8, ad_v3_add(b, ad_v3_sub(b, a)));
  }
  AD_CHECK(ad_static_trial_build(&st, t, &p, AD_SIDE_RIGHT, &err) == AD_ERR_DEGENERATE);
  AD_CHECK_MSG(strstr(err.message, "HA1") != NULL && strstr(err.message, "collinear"), "%s",
               err.message);
  ad_trc_free(t);
}

static void test_protocol_file(void)
{
  AdProtocol file, def = ad_protocol_default();
  AdError err;
  AD_CHECK_MSG(ad_protocol_read(&file, AD_DATA_DIR "/protocols/default.csv", &err) == AD_OK, "%s",
               err.message);
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    AD_CHECK(strcmp(file.name[r], def.name[r]) == 0);
  AD_CHECK(ad_protocol_read(&file, "/nonexistent/p.csv", &err) == AD_ERR_IO);
  /* Bad protocol files: the error names the file and the line. */
  static const struct {
    const char *from, *to, *needle;
  } bad[] = {
      {"hand_3,HA3", "hand_x,HA3", ":22: unknown marker role 'hand_x'"},
      {"hand_3,HA3", "hand_2,HA3", ":22: role 'hand_2' given twice"},
      {"hand_3,HA3", "hand_3,HA1", ":22: marker 'HA1' already plays role 'hand_1'"},
      {"hand_3,HA3\n", "", "role 'hand_3' has no marker"},
  };
  FILE *in = fopen(AD_DATA_DIR "/protocols/default.csv", "r");
  char text[4096];
  size_t len = in ? fread(text, 1, sizeof text - 1, in) : 0;
  if (in)
    fclose(in);
  text[len] = '\0';
  for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++) {
    char out[4096], path[256];
    const char *at = strstr(text, bad[b].from);
    AD_CHECK(at != NULL);
    if (!at)
      continue;
    snprintf(out, sizeof out, "%.*s%s%s", (int)(at - text), text, bad[b].to,
             at + strlen(bad[b].from));
    snprintf(path, sizeof path, "/tmp/armdyn-protocol-test-%d-%zu.csv", (int)getpid(), b);
    FILE *f = fopen(path, "w");
    AD_CHECK(f != NULL);
    if (!f)
      continue;
    fputs(out, f);
    fclose(f);
    ad_error_clear(&err);
    AD_CHECK(ad_protocol_read(&file, path, &err) == AD_ERR_PARSE);
    AD_CHECK_MSG(strstr(err.message, bad[b].needle) != NULL, "%s", err.message);
    remove(path);
  }
}

static void test_arm_trial_static(void)
{
  char path[1024];
  if (!ad_test_conformance_path(path, sizeof path, "vectors/arm-trial/static.trc")) {
    AD_CHECK(1); /* the synthetic tests above still ran */
    return;
  }
  AdTrc *t = NULL;
  AdError err;
  AD_CHECK(ad_trc_read(path, &t, &err) == AD_OK);
  if (!t)
    return;
  AdProtocol p = ad_protocol_default();
  AdStaticTrial st;
  AD_CHECK(ad_static_trial_build(&st, t, &p, AD_SIDE_RIGHT, &err) == AD_OK);
  /* Table II: a + b per segment (the data README: lengths a + b). */
  AD_CHECK_ABS(st.length_m[0], 0.118 + 0.151, 1e-5);
  AD_CHECK_ABS(st.length_m[1], 0.114 + 0.151, 1e-5);
  AD_CHECK_ABS(st.length_m[2], 0.039 + 0.038, 1e-5);
  AD_CHECK_ABS(st.alpha_rad * 180.0 / PI, 95.0, 1e-3);
  AD_CHECK_ABS(st.wrist_dot, 0.0, 1e-5);
  printf("arm-trial static: lengths %.4f %.4f %.4f m, alpha %.3f deg\n", st.length_m[0],
         st.length_m[1], st.length_m[2], st.alpha_rad * 180.0 / PI);
  ad_trc_free(t);
}

int main(void)
{
  AD_TEST_RUN(test_known_static_pose);
  AD_TEST_RUN(test_bad_static);
  AD_TEST_RUN(test_protocol_file);
  AD_TEST_RUN(test_arm_trial_static);
  return ad_test_finish();
}
