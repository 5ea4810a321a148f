/* Conformance: the golden vectors of shared/data/vectors (an independent
 * Newton–Euler of the reference arm, cross-checked against RBDL) are
 * reproduced by eq. 30 with both solvers to ≤ 1e-9 relative, component by
 * component (each torque against its own size: the smallest golden
 * component is ≈ 1e-3 N·m, 1000× below the largest, so a floor at the
 * frame's largest torque would let it be wrong by 1e-6 relative). Skips (77)
 * when ARMDYN_CONFORMANCE_DATA is not set. */
#include "ad_test.h"
#include "armdyn/csv.h"
#include "armdyn/invdyn.h"
#include "armdyn/kinematics_csv.h"

static const char *const names[7] = {"T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2"};

int main(void)
{
  char kpath[1024], tpath[1024];
  if (!ad_test_conformance_path(kpath, sizeof kpath, "vectors/invdyn-kinematics.csv") ||
      !ad_test_conformance_path(tpath, sizeof tpath, "vectors/invdyn-torques.csv"))
    return AD_TEST_SKIP;
  AdKinematics *k = NULL;
  AdCsv *tor = NULL;
  AdError err;
  AD_CHECK_MSG(ad_kinematics_csv_read(kpath, &k, &err) == AD_OK, "%s", err.message);
  AD_CHECK_MSG(ad_csv_read(tpath, &tor, &err) == AD_OK, "%s", err.message);
  if (!k || !tor)
    return ad_test_finish();
  AD_CHECK(k->n_frames == 20 && ad_csv_n_rows(tor) == k->n_frames);
  int cols[7], tcol;
  for (int c = 0; c < 7; c++)
    AD_CHECK(ad_csv_require(tor, names[c], &cols[c], &err) == AD_OK);
  AD_CHECK(ad_csv_require(tor, "t", &tcol, &err) == AD_OK);
  AdModel m;
  ad_model_paper(&m);
  AdInvdynWork w;
  double worst[2] = {0, 0};
  for (size_t f = 0; f < k->n_frames && f < ad_csv_n_rows(tor); f++) {
    double ref[7], t;
    AD_CHECK(ad_csv_double(tor, f, (size_t)tcol, &t, &err) == AD_OK);
    AD_CHECK_ABS(t, k->t[f], 1e-15);
    for (int c = 0; c < 7; c++)
      AD_CHECK(ad_csv_double(tor, f, (size_t)cols[c], &ref[c], &err) == AD_OK);
    for (int s = 0; s < 2; s++) {
      AdInvdynResult r;
      AD_CHECK(ad_invdyn_frame(&r, &m, &w, (AdInvdynSolver)s, k->q + f * AD_NQ, k->qd + f * AD_NQ,
                               k->qdd + f * AD_NQ, &err) == AD_OK);
      AD_CHECK(!r.near_singular);
      for (int c = 0; c < 7; c++) {
        /* relative to the component itself; 1e-12 N·m floor for a zero crossing */
        AD_CHECK_REL(r.torque[c], ref[c], 1e-9, 1e-12);
        worst[s] = fmax(worst[s], fabs(r.torque[c] - ref[c]) / fmax(fabs(ref[c]), 1e-12));
      }
    }
  }
  printf("golden vectors: worst relative difference fast %.3g, dense %.3g\n", worst[0], worst[1]);
  ad_kinematics_free(k);
  ad_csv_free(tor);
  return ad_test_finish();
}
