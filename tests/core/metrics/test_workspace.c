/* test_workspace.c — the hull of the hand path against formulas: a cube
 * (volume a³, area 6a²) and a densely sampled sphere (4/3 π r³, 4 π r²,
 * approached from below); the margin of points inside and outside
 * (distances to faces, edges and corners by hand); degenerate input; the
 * 2D hulls; the reach by direction and the plane projections of a known
 * point set; an envelope of two trials with different shoulders.
 */
#include "ad_test.h"

#include "armdyn/model.h"
#include "armdyn/workspace.h"

/* A cube [0, a]³ sampled on its corners, faces and inside. */
static size_t cube_points(AdVec3 *p, double a, AdVec3 o)
{
  size_t n = 0;
  for (int i = 0; i <= 4; i++)
    for (int j = 0; j <= 4; j++)
      for (int k = 0; k <= 4; k++)
        p[n++] = ad_v3_add(o, ad_v3(a * i / 4.0, a * j / 4.0, a * k / 4.0));
  return n;
}

static void test_cube(void)
{
  static const double sides[] = {0.05, 0.3, 1.0, 2.5};
  AdVec3 p[125];
  for (int s = 0; s < 4; s++) {
    double a = sides[s];
    size_t n = cube_points(p, a, ad_v3(-0.2, 0.1, 0.4));
    AdHull *h = NULL;
    AdError err;
    AD_CHECK(ad_hull_build(&h, p, NULL, n, &err) == AD_OK);
    if (!h)
      continue;
    AD_CHECK_REL(h->volume_m3, a * a * a, 1e-9, 0);
    AD_CHECK_REL(h->area_m2, 6 * a * a, 1e-9, 0);
    AD_CHECK(h->n_vertices == 8);  /* only the corners are extreme */
    AD_CHECK(h->n_facets == 12);   /* 6 squares, triangulated */
    ad_hull_free(h);
  }
}

static void test_margin(void)
{
  AdVec3 p[125];
  size_t n = cube_points(p, 1.0, ad_v3(0, 0, 0));
  AdHull *h = NULL;
  AD_CHECK(ad_hull_build(&h, p, NULL, n, NULL) == AD_OK);
  if (!h)
    return;
  AD_CHECK_ABS(ad_hull_margin(h, ad_v3(0.5, 0.5, 0.5)), 0.5, 1e-12);
  AD_CHECK_ABS(ad_hull_margin(h, ad_v3(0.1, 0.5, 0.7)), 0.1, 1e-12);
  AD_CHECK_ABS(ad_hull_margin(h, ad_v3(1.2, 0.5, 0.5)), -0.2, 1e-12);     /* face */
  AD_CHECK_ABS(ad_hull_margin(h, ad_v3(1.3, 1.4, 0.5)), -0.5, 1e-12);     /* edge: 3-4-5 */
  AD_CHECK_ABS(ad_hull_margin(h, ad_v3(-1, -2, -2)), -3.0, 1e-12);        /* corner */
  AD_CHECK_ABS(ad_hull_margin(h, ad_v3(1.0, 0.3, 0.3)), 0.0, 1e-12);      /* on a face */
  /* A point outside one face but level with it: the plane distance alone
   * would say 0.3, the true distance is to the edge. */
  AD_CHECK_ABS(ad_hull_margin(h, ad_v3(1.3, 0.5, 1.4)), -0.5, 1e-12);
  ad_hull_free(h);
}

static void test_sphere(void)
{
  static const double radii[] = {0.1, 0.7};
  static const size_t counts[] = {2000, 8000};
  for (int r = 0; r < 2; r++)
    for (int c = 0; c < 2; c++) {
      size_t n = counts[c];
      AdVec3 *p = malloc(sizeof(AdVec3) * n);
      double R = radii[r], golden = AD_PI * (3.0 - sqrt(5.0));
      for (size_t i = 0; i < n; i++) { /* Fibonacci sphere */
        double z = 1.0 - 2.0 * (i + 0.5) / (double)n, rho = sqrt(1 - z * z), t = golden * i;
        p[i] = ad_v3(R * rho * cos(t) + 0.3, R * rho * sin(t) - 0.1, R * z + 1.0);
      }
      AdHull *h = NULL;
      AD_CHECK(ad_hull_build(&h, p, NULL, n, NULL) == AD_OK);
      if (h) {
        double v = 4.0 / 3.0 * AD_PI * R * R * R, a = 4 * AD_PI * R * R;
        /* An inscribed polyhedron: below the sphere, within a few 1/n. */
        double tol = 6.0 / (double)n;
        AD_CHECK_MSG(h->volume_m3 < v && h->volume_m3 > v * (1 - tol), "V %g vs %g", h->volume_m3,
                     v);
        AD_CHECK_MSG(h->area_m2 < a && h->area_m2 > a * (1 - tol), "A %g vs %g", h->area_m2, a);
        AD_CHECK(h->n_vertices == n);
        AD_CHECK_ABS(ad_hull_margin(h, ad_v3(0.3, -0.1, 1.0)), R, R * tol);
        AD_CHECK_ABS(ad_hull_margin(h, ad_v3(0.3, -0.1, 1.0 + 2 * R)), -R, R * tol);
        ad_hull_free(h);
      }
      free(p);
    }
}

static void test_degenerate(void)
{
  AdVec3 flat[30];
  for (int i = 0; i < 30; i++)
    flat[i] = ad_v3(0.01 * i, 0.02 * (i % 5), 0.3);
  AdHull *h = NULL;
  AdError err;
  AD_CHECK(ad_hull_build(&h, flat, NULL, 30, &err) == AD_ERR_DEGENERATE);
  AD_CHECK(h == NULL);
  AD_CHECK(strstr(err.message, "no volume") != NULL);
  AD_CHECK(ad_hull_build(&h, flat, NULL, 3, &err) == AD_ERR_DEGENERATE);
  /* Invalid and NaN points are not used: 4 left of 6 → a tetrahedron. */
  AdVec3 t[6] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {NAN, 0, 0}, {0, 0, 1}, {5, 5, 5}};
  unsigned char ok[6] = {1, 1, 1, 1, 1, 0};
  AD_CHECK(ad_hull_build(&h, t, ok, 6, &err) == AD_OK);
  if (h)
    AD_CHECK_REL(h->volume_m3, 1.0 / 6.0, 1e-12, 0);
  ad_hull_free(h);
}

static void test_hull2d(void)
{
  /* A square of side 2 with points inside and on its edges. */
  double xy[2 * 40], poly[2 * 8], scratch[4 * 40 + 4], area;
  size_t n = 0;
  for (int i = 0; i <= 4; i++)
    for (int j = 0; j <= 4; j++) {
      xy[2 * n] = -1 + 0.5 * i;
      xy[2 * n + 1] = 3 + 0.5 * j;
      n++;
    }
  xy[2 * n] = NAN;
  xy[2 * n + 1] = 0;
  n++;
  size_t k = ad_hull2d(poly, 8, &area, xy, n, scratch);
  AD_CHECK(k == 4);
  AD_CHECK_ABS(area, 4.0, 1e-12);
  double s = 0; /* counter-clockwise: positive signed area */
  for (size_t i = 0; i < k; i++) {
    size_t j = (i + 1) % k;
    s += poly[2 * i] * poly[2 * j + 1] - poly[2 * j] * poly[2 * i + 1];
  }
  AD_CHECK_ABS(0.5 * s, 4.0, 1e-12);
  /* A regular 100-gon, outline cut at 8 vertices, area still the whole. */
  double g[200], sc[404];
  for (int i = 0; i < 100; i++) {
    g[2 * i] = cos(2 * AD_PI * i / 100.0);
    g[2 * i + 1] = sin(2 * AD_PI * i / 100.0);
  }
  k = ad_hull2d(poly, 8, &area, g, 100, sc);
  AD_CHECK(k == 8);
  AD_CHECK_REL(area, 50.0 * sin(2 * AD_PI / 100.0), 1e-12, 0);
}

static void test_reach_and_planes(void)
{
  /* Points on the axes around a shoulder at (1, 2, 3): each direction's
   * reach is known; the frontal projection of a box is its Y–Z rectangle. */
  AdVec3 s = ad_v3(1, 2, 3);
  AdVec3 p[] = {{1.5, 2, 3}, {1, 2.4, 3}, {1, 1.7, 3}, {1, 2, 3.2},  {1, 2, 2.4},
                {1.3, 2, 3.3}, {0.9, 2, 3}, {1.2, 2, 3}, {1.55, 2.05, 3}};
  unsigned char valid[9] = {1, 1, 1, 1, 1, 1, 1, 1, 0};
  AdWorkspaceTrial tr = {p, valid, 9, s};
  AdWorkspaceMetrics w;
  AD_CHECK(ad_workspace_metrics(&w, NULL, &tr, 1, NULL) == AD_OK);
  AD_CHECK(w.n_points == 8);
  AD_CHECK_ABS(w.reach_max_m, 0.6, 1e-12);
  for (int k = 0; k < AD_WS_N_DIRECTIONS; k++) {
    const char *name = ad_workspace_direction_name(k);
    double want = NAN;
    if (strcmp(name, "anterior") == 0)
      want = 0.5;
    else if (strcmp(name, "left") == 0)
      want = 0.4;
    else if (strcmp(name, "right") == 0)
      want = 0.3;
    else if (strcmp(name, "superior") == 0)
      want = 0.2;
    else if (strcmp(name, "inferior") == 0)
      want = 0.6;
    else if (strcmp(name, "anterior-superior") == 0)
      want = sqrt(0.18);
    else if (strcmp(name, "posterior") == 0)
      want = 0.1;
    if (isnan(want))
      AD_CHECK_MSG(isnan(w.reach_m[k]), "%s %g", name, w.reach_m[k]);
    else
      AD_CHECK_ABS(w.reach_m[k], want, 1e-12);
  }
  AD_CHECK_ABS(w.plane[AD_PLANE_FRONTAL].xy_min[0], -0.3, 1e-12);
  AD_CHECK_ABS(w.plane[AD_PLANE_FRONTAL].xy_max[0], 0.4, 1e-12);
  AD_CHECK_ABS(w.plane[AD_PLANE_SAGITTAL].xy_min[1], -0.6, 1e-12);
  AD_CHECK_ABS(w.plane[AD_PLANE_TRANSVERSE].xy_max[0], 0.5, 1e-12);
  /* Frontal hull: the kite (−0.3, 0), (0, −0.6), (0.4, 0), (0, 0.3). */
  AD_CHECK_ABS(w.plane[AD_PLANE_FRONTAL].area_m2, 0.5 * 0.7 * 0.9, 1e-12);
  AD_CHECK(w.volume_m3 > 0);
}

static void test_envelope(void)
{
  /* Two halves of a cube, filmed with different shoulders: the envelope
   * in shoulder-relative coordinates is the whole cube. */
  AdVec3 a[125], b[125];
  size_t na = 0, nb = 0;
  AdVec3 s1 = ad_v3(0, 0, 0), s2 = ad_v3(5, -3, 1);
  for (int i = 0; i <= 4; i++)
    for (int j = 0; j <= 4; j++)
      for (int k = 0; k <= 4; k++) {
        AdVec3 q = ad_v3(0.1 * i, 0.1 * j, 0.1 * k);
        if (i <= 2)
          a[na++] = ad_v3_add(s1, q);
        if (i >= 2)
          b[nb++] = ad_v3_add(s2, q);
      }
  AdWorkspaceTrial tr[2] = {{a, NULL, na, s1}, {b, NULL, nb, s2}};
  AdWorkspaceMetrics w;
  AdHull *h = NULL;
  AD_CHECK(ad_workspace_metrics(&w, &h, tr, 2, NULL) == AD_OK);
  AD_CHECK_REL(w.volume_m3, 0.064, 1e-9, 0);
  AD_CHECK_REL(w.area_m2, 0.96, 1e-9, 0);
  AD_CHECK(h != NULL);
  AD_CHECK_REL(w.reach_max_m, sqrt(3 * 0.16), 1e-12, 0);
  AdWorkspaceMetrics w1;
  AD_CHECK(ad_workspace_metrics(&w1, NULL, tr, 1, NULL) == AD_OK);
  AD_CHECK_REL(w1.volume_m3, 0.032, 1e-9, 0);
  ad_hull_free(h);
  /* Nothing valid: an error, not a crash. */
  unsigned char none[125] = {0};
  AdWorkspaceTrial t0 = {a, none, na, s1};
  AdError err;
  AD_CHECK(ad_workspace_metrics(&w, NULL, &t0, 1, &err) == AD_ERR_BAD_INPUT);
}

int main(void)
{
  AD_TEST_RUN(test_cube);
  AD_TEST_RUN(test_margin);
  AD_TEST_RUN(test_sphere);
  AD_TEST_RUN(test_degenerate);
  AD_TEST_RUN(test_hull2d);
  AD_TEST_RUN(test_reach_and_planes);
  AD_TEST_RUN(test_envelope);
  return ad_test_finish();
}
