/* Cube, view and track CSV tables and the pairing of a view with its cube:
 * duplicated ids, unknown ids, exclusions, frames given twice. Also the
 * shipped default cube file against its definition in the virtual lab. */
#include "ad_test.h"
#include "armdyn/control_points.h"
#include "armdyn/dlt.h"
#include "armdyn/points_io.h"
#include "armdyn/vlab_cameras.h"

#include <unistd.h>

static char tmpdir[64];

static const char *write_tmp(const char *name, const char *text)
{
  static char path[256];
  snprintf(path, sizeof path, "%s/%s", tmpdir, name);
  FILE *f = fopen(path, "w");
  AD_CHECK(f != NULL);
  if (f) {
    fputs(text, f);
    fclose(f);
  }
  return path;
}

static void expect_read_error(int kind, const char *text, const char *needle)
{
  const char *p = write_tmp("bad.csv", text);
  AdError err;
  AdStatus st;
  if (kind == 2) {
    AdTrack *t = NULL;
    st = ad_track_read(p, &t, &err);
    ad_track_free(t);
  } else {
    AdPointTable *t = NULL;
    st = kind ? ad_cube_read(p, &t, &err) : ad_view_read(p, &t, &err);
    AD_CHECK(t == NULL);
  }
  AD_CHECK(st == AD_ERR_PARSE);
  AD_CHECK_MSG(strstr(err.message, needle) != NULL, "'%s' lacks '%s'", err.message, needle);
}

static void test_tables_and_matching(void)
{
  AdError err;
  AdPointTable *cube = NULL, *view = NULL;
  const char *cp = write_tmp("cube.csv", "# a small cube\nid,X,Y,Z\nA,0,0,0\nB,1,0,0\nC,0,1,0\nD,0,0,1\n"
                                         "E,1,1,1\nF,1,1,0\nG,0.5,0.2,0.7\n");
  AD_CHECK_MSG(ad_cube_read(cp, &cube, &err) == AD_OK, "%s", err.message);
  const char *vp = write_tmp("view.csv", "u,v,id\n10,20,C\n11,21,A\n12,22,E\n");
  AD_CHECK_MSG(ad_view_read(vp, &view, &err) == AD_OK, "%s", err.message);
  if (!cube || !view)
    return;
  AD_CHECK(cube->n == 7 && view->n == 3 && ad_point_table_find(cube, "G") == 6);
  AdVec3 X[3];
  double uv[6];
  size_t idx[3], n = 0;
  AD_CHECK(ad_control_match(X, uv, idx, &n, cube, view, NULL, 0, &err) == AD_OK);
  AD_CHECK(n == 3 && idx[0] == 2 && X[0].y == 1.0 && uv[0] == 10 && uv[3] == 21);
  const char *ex[] = {"A"};
  AD_CHECK(ad_control_match(X, uv, idx, &n, cube, view, ex, 1, &err) == AD_OK);
  AD_CHECK(n == 2 && idx[1] == 4);
  const char *ex2[] = {"Q"};
  AD_CHECK(ad_control_match(X, uv, idx, &n, cube, view, ex2, 1, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "excluded point 'Q' is not in the cube") != NULL);
  ad_point_table_free(view);
  vp = write_tmp("view2.csv", "id,u,v\nA,1,2\nZ,3,4\n");
  AD_CHECK(ad_view_read(vp, &view, &err) == AD_OK);
  AD_CHECK(ad_control_match(X, uv, idx, &n, cube, view, NULL, 0, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "view2.csv:3: point 'Z' is not in the cube") != NULL, "%s",
               err.message);
  ad_point_table_free(view);
  ad_point_table_free(cube);

  expect_read_error(1, "id,X,Y,Z\n1,0,0,0\n2,1,0,0\n1,0,1,0\n", "bad.csv:4: point id '1' is used twice (also line 2)");
  expect_read_error(0, "id,u,v\n1,0,x\n", "bad.csv:2: column 3 (v): 'x' is not a number");
  expect_read_error(0, "id,u\n1,0\n", "missing column 'v'");
  expect_read_error(1, "id,X,Y,Z\n", "no points");
  expect_read_error(1, "", "empty");
  expect_read_error(2, "frame,marker,u,v\n0,M1,1,2\n1,M1,1,2\n0,M1,3,4\n",
                    "bad.csv:4: marker 'M1' in frame 0 is given twice (also line 2)");
  expect_read_error(2, "frame,marker,u,v\n-1,M1,1,2\n", "bad.csv:2: frame -1 is negative");
  expect_read_error(2, "frame,marker,u,v\n0.5,M1,1,2\n", "is not an integer");

  AdTrack *t = NULL;
  const char *tp = write_tmp("t.csv", "frame,marker,u,v\n3,HA1,1.5,2.5\n0,UA1,100,200\n");
  AD_CHECK(ad_track_read(tp, &t, &err) == AD_OK);
  if (t) {
    AD_CHECK(t->n == 2 && t->frame[0] == 3 && strcmp(t->marker[1], "UA1") == 0 && t->uv[3] == 200);
    ad_track_free(t);
  }
}

/* data/cubes/cube-1m.csv is the virtual lab's cube, and spans 3D. */
static void test_default_cube_file(void)
{
  AdPointTable *cube = NULL;
  AdError err;
  AD_CHECK_MSG(ad_cube_read(ARMDYN_SOURCE_DIR "/data/cubes/cube-1m.csv", &cube, &err) == AD_OK,
               "%s", err.message);
  if (!cube)
    return;
  AdVec3 X[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(X, ids, 1.0);
  AD_CHECK(cube->n == AD_VLAB_CUBE_POINTS);
  AdVec3 F[AD_VLAB_CUBE_POINTS];
  for (size_t i = 0; i < cube->n && i < AD_VLAB_CUBE_POINTS; i++) {
    char id[16];
    snprintf(id, sizeof id, "%d", ids[i]);
    long r = ad_point_table_find(cube, id);
    AD_CHECK_MSG(r >= 0, "id %s missing", id);
    if (r < 0)
      continue;
    F[i] = ad_v3(cube->xyz[3 * r], cube->xyz[3 * r + 1], cube->xyz[3 * r + 2]);
    AD_CHECK(ad_v3_norm(ad_v3_sub(F[i], X[i])) == 0.0);
    /* every coordinate is 0, 0.5 or 1 m and no point is the centre */
    AD_CHECK(fabs(F[i].x - 0.5) + fabs(F[i].y - 0.5) + fabs(F[i].z - 0.5) > 0.4);
  }
  AD_CHECK(ad_dlt_check_geometry(F, cube->n, 0.01, &err) == AD_OK);
  ad_point_table_free(cube);
}

int main(void)
{
  snprintf(tmpdir, sizeof tmpdir, "/tmp/armdyn-points-XXXXXX");
  if (!mkdtemp(tmpdir))
    return 1;
  AD_TEST_RUN(test_tables_and_matching);
  AD_TEST_RUN(test_default_cube_file);
  const char *files[] = {"cube.csv", "view.csv", "view2.csv", "bad.csv", "t.csv"};
  for (int i = 0; i < 5; i++) {
    char p[256];
    snprintf(p, sizeof p, "%s/%s", tmpdir, files[i]);
    remove(p);
  }
  rmdir(tmpdir);
  return ad_test_finish();
}
