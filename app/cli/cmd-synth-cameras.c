/* cmd-synth-cameras.c — `armdyn-cli synth-cameras`: a virtual-lab session
 * for the measuring chain: the default cube, what the two default cameras
 * see of it (with pixel noise), tracks of a few moving points, their 3D
 * truth and rendered frames (grey, and in colour as vlab_scene.h renders the
 * workshop) — so that anyone can try `calibrate` and `reconstruct` and
 * compare with the truth (DESIGN §5). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "armdyn/calib_io.h"
#include "armdyn/image.h"
#include "armdyn/rng.h"
#include "armdyn/trc.h"
#include "armdyn/vlab_cameras.h"
#include "armdyn/vlab_render.h"
#include "armdyn/vlab_scene.h"

#define CMD "synth-cameras"

static void usage(FILE *out)
{
  fprintf(out, "%s",
          _("usage: armdyn-cli synth-cameras --out DIR [OPTIONS]\n"
            "\n"
            "Writes DIR/cube.csv, DIR/cam1.csv, DIR/cam2.csv (the cube's points seen by two\n"
            "virtual cameras), DIR/track1.csv, DIR/track2.csv (3 moving points, P2 hidden from\n"
            "camera 2 in frames 100-119), DIR/truth.trc (their 3D truth), DIR/truth-calib.ini\n"
            "(the cameras' true linear DLT), DIR/cam1.pgm, DIR/cam2.pgm (rendered frames) and\n"
            "DIR/cam1.ppm, DIR/cam2.ppm (the same in colour, as the cameras see the workshop).\n"
            "\n"
            "  --resolution R  640x480 (default) or 1920x1080\n"
            "  --noise PX      Gaussian pixel noise, standard deviation (default 0.5)\n"
            "  --seed N        seed of the noise (default 1)\n"
            "  --distortion    give the lenses a realistic distortion\n"
            "  --frames N      frames of the tracks (default 240)\n"
            "  --rate HZ       frame rate (default 60)\n"));
}

static FILE *open_out(const char *dir, const char *name, char *path, size_t size)
{
  snprintf(path, size, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f)
    ad_cli_error(CMD, _("%s: cannot create: %s"), path, strerror(errno));
  return f;
}

static int close_out(FILE *f, const char *path)
{
  int bad = ferror(f);
  if (fclose(f) != 0 || bad) {
    ad_cli_error(CMD, _("%s: write error"), path);
    return -1;
  }
  return 0;
}

static int parse_positive(const char *opt, const char *v, double *x)
{
  char *end = NULL;
  *x = strtod(v, &end);
  if (end == v || *end != '\0' || !isfinite(*x) || *x < 0) {
    ad_cli_error(CMD, _("%s %s: a number of at least 0 is expected"), opt, v);
    return -1;
  }
  return 0;
}

int ad_cli_synth_cameras(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  const char *dir = NULL;
  AdVlabResolution res = AD_VLAB_VGA;
  double noise = 0.5, rate = 60.0, frames_d = 240, seed_d = 1;
  int distorted = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = NULL;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(a, "--out") == 0) {
      if (!(dir = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
    } else if (strcmp(a, "--resolution") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      if (strcmp(v, "640x480") == 0) {
        res = AD_VLAB_VGA;
      } else if (strcmp(v, "1920x1080") == 0) {
        res = AD_VLAB_HD;
      } else {
        ad_cli_error(CMD, _("--resolution %s: 640x480 or 1920x1080"), v);
        return 2;
      }
    } else if (strcmp(a, "--noise") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)) || parse_positive(a, v, &noise) != 0)
        return 2;
    } else if (strcmp(a, "--seed") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)) || parse_positive(a, v, &seed_d) != 0)
        return 2;
      if (seed_d != floor(seed_d) || seed_d > 9007199254740992.0) { /* 2^53: exact, castable */
        ad_cli_error(CMD, _("--seed %s: a whole number from 0 to 2^53"), v);
        return 2;
      }
    } else if (strcmp(a, "--frames") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)) || parse_positive(a, v, &frames_d) != 0)
        return 2;
      if (frames_d < 1 || frames_d > 1e6 || frames_d != floor(frames_d)) {
        ad_cli_error(CMD, _("--frames %s: a whole number from 1 to 1000000"), v);
        return 2;
      }
    } else if (strcmp(a, "--rate") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)) || parse_positive(a, v, &rate) != 0)
        return 2;
      if (rate <= 0) {
        ad_cli_error(CMD, _("--rate %s: a frame rate in Hz, greater than 0"), v);
        return 2;
      }
    } else if (strcmp(a, "--distortion") == 0) {
      distorted = 1;
    } else {
      ad_cli_error(CMD, _("unknown option %s"), a);
      usage(stderr);
      return 2;
    }
  }
  if (!dir) {
    ad_cli_error(CMD, "%s", _("--out DIR is required"));
    usage(stderr);
    return 2;
  }
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
    ad_cli_error(CMD, _("%s: cannot create the folder: %s"), dir, strerror(errno));
    return 1;
  }

  int status = 1;
  char path[4096];
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)seed_d);
  AdVlabCamera cams[2];
  AdCalib truth;
  ad_calib_init(&truth);
  truth.n_cameras = 2;
  for (int c = 0; c < 2; c++) {
    ad_vlab_camera_default(&cams[c], c, res, distorted);
    if (ad_vlab_camera_dlt(&cams[c], &truth.cameras[c]) != AD_OK) {
      ad_cli_error(CMD, "%s", _("the virtual camera cannot be expressed as a DLT"));
      return 1;
    }
  }
  AdVec3 X[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(X, ids, 1.0);

  FILE *f = open_out(dir, "cube.csv", path, sizeof path);
  if (!f)
    return 1;
  fprintf(f, "# The default 1 m calibration cube (virtual lab), metres\nid,X,Y,Z\n");
  for (int i = 0; i < AD_VLAB_CUBE_POINTS; i++)
    fprintf(f, "%d,%.17g,%.17g,%.17g\n", ids[i], X[i].x, X[i].y, X[i].z);
  if (close_out(f, path) != 0)
    return 1;

  size_t nf = (size_t)frames_d, nm = 3;
  AdTrc *trc = ad_trc_new(nf, nm, rate);
  AdImage8 *img = NULL;
  if (!trc || ad_vlab_demo_points(trc) != AD_OK) {
    ad_cli_error(CMD, "%s", _("out of memory"));
    goto done;
  }
  for (int c = 0; c < 2; c++) {
    char name[32];
    double uv[2 * AD_VLAB_CUBE_POINTS];
    ad_vlab_observe(&cams[c], X, AD_VLAB_CUBE_POINTS, noise, &rng, uv);
    snprintf(name, sizeof name, "cam%d.csv", c + 1);
    if (!(f = open_out(dir, name, path, sizeof path)))
      goto done;
    fprintf(f, "id,u,v\n");
    for (int i = 0; i < AD_VLAB_CUBE_POINTS; i++)
      if (isfinite(uv[2 * i]))
        fprintf(f, "%d,%.4f,%.4f\n", ids[i], uv[2 * i], uv[2 * i + 1]);
    if (close_out(f, path) != 0)
      goto done;
    snprintf(name, sizeof name, "track%d.csv", c + 1);
    if (!(f = open_out(dir, name, path, sizeof path)))
      goto done;
    fprintf(f, "frame,marker,u,v\n");
    for (size_t fr = 0; fr < nf; fr++)
      for (size_t m = 0; m < nm; m++) {
        if (c == 1 && m == 1 && fr >= 100 && fr < 120)
          continue; /* an occlusion: P2 hidden from camera 2 */
        AdVec3 P = ad_trc_point(trc, fr, m);
        double p[2];
        if (ad_vlab_observe(&cams[c], &P, 1, noise, &rng, p) == 1)
          fprintf(f, "%zu,%s,%.4f,%.4f\n", fr, trc->names[m], p[0], p[1]);
      }
    if (close_out(f, path) != 0)
      goto done;
    /* The frame a technician would click: cube and the markers of frame 0. */
    img = ad_image8_new(cams[c].width_px, cams[c].height_px, AD_VLAB_BACKGROUND);
    if (!img) {
      ad_cli_error(CMD, "%s", _("out of memory"));
      goto done;
    }
    ad_vlab_render_cube(img, &cams[c], 1.0, 0.012);
    AdVec3 m0[3];
    for (size_t m = 0; m < nm; m++)
      m0[m] = ad_trc_point(trc, 0, m);
    ad_vlab_render_markers(img, &cams[c], m0, nm, 0.008);
    snprintf(path, sizeof path, "%s/cam%d.pgm", dir, c + 1);
    AdError err;
    if (ad_pgm_write(path, img, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      goto done;
    }
    ad_image8_free(img);
    img = NULL;
    /* The same frame in colour: the cube in the workshop, the points as balls. */
    AdVlabSceneOptions so = ad_vlab_scene_default_options();
    so.seed = (uint64_t)seed_d;
    AdVlabScene *sc = NULL;
    AdImageRGB *rgb = ad_image_rgb_new(cams[c].width_px, cams[c].height_px, 0);
    double r[3] = {0.008, 0.008, 0.008};
    AdVlabSceneFrame fr = {NULL, m0, r, nm, NULL, NULL, (uint64_t)seed_d};
    snprintf(path, sizeof path, "%s/cam%d.ppm", dir, c + 1);
    AdStatus st = rgb ? ad_vlab_scene_new(&sc, &cams[c], &so, &err) : AD_ERR_NOMEM;
    for (int k = 0; st == AD_OK && k < AD_VLAB_CUBE_POINTS + (int)nm; k++) {
      double u, v; /* no distractor near a ball */
      if (ad_vlab_project(&cams[c], k < AD_VLAB_CUBE_POINTS ? X[k] : m0[k - AD_VLAB_CUBE_POINTS],
                          &u, &v) == 0)
        ad_vlab_scene_keep_clear(sc, u, v, 20.0);
    }
    if (st == AD_OK)
      st = ad_vlab_scene_render(sc, rgb, &fr, NULL, &err);
    if (st == AD_OK)
      st = ad_ppm_write(path, rgb, &err);
    ad_vlab_scene_free(sc);
    ad_image_rgb_free(rgb);
    if (st != AD_OK) {
      ad_cli_error(CMD, "%s", st == AD_ERR_NOMEM && !rgb ? _("out of memory") : err.message);
      goto done;
    }
  }
  AdError err;
  snprintf(path, sizeof path, "%s/truth.trc", dir);
  if (ad_trc_write(path, trc, "mm", &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  snprintf(path, sizeof path, "%s/truth-calib.ini", dir);
  if (ad_calib_write(path, &truth, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  if (distorted)
    /* TRANSLATORS: folder, image size in pixels, noise in pixels */
    printf(_("wrote the virtual lab to %s: 2 cameras %dx%d with distorted lenses, noise %.2f px\n"),
           dir, cams[0].width_px, cams[0].height_px, noise);
  else
    /* TRANSLATORS: folder, image size in pixels, noise in pixels */
    printf(_("wrote the virtual lab to %s: 2 cameras %dx%d, noise %.2f px\n"), dir,
           cams[0].width_px, cams[0].height_px, noise);
  printf(_("try: armdyn-cli calibrate --cube %s/cube.csv --view %s/cam1.csv --view %s/cam2.csv "
           "--out %s/calib.ini\n"), dir, dir, dir, dir);
  printf(_("then: armdyn-cli reconstruct --calib %s/calib.ini --track %s/track1.csv --track "
           "%s/track2.csv --out %s/markers.trc (compare with %s/truth.trc)\n"),
         dir, dir, dir, dir, dir);
  status = 0;
done:
  ad_image8_free(img);
  ad_trc_free(trc);
  return status;
}
