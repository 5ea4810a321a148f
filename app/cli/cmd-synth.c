/* cmd-synth.c — `armdyn-cli synth`: a whole virtual-lab trial on disk
 * (issue 4), which `calibrate`, `reconstruct` and `analyse` take in turn:
 *
 *   armdyn-cli synth --motion lift|reach|random --noise PX --out DIR
 *       [--duration S] [--rate HZ] [--seed N] [--resolution 640x480|1920x1080]
 *       [--distortion] [--video]
 *
 * DIR receives: cube.csv (id,X,Y,Z, m: the default 1 m cube), cam1.csv and
 * cam2.csv (id,u,v: the cube seen by each camera, px), static_cam1.csv,
 * static_cam2.csv, dyn_cam1.csv, dyn_cam2.csv (frame,marker,u,v: the
 * static and dynamic trials' tracks; a missing row is a gap), the truth:
 * truth_static.trc and truth_dyn.trc (exact 3D markers), truth_torques.csv
 * (t and the eq. 27 torques, N·m), truth_angles.csv (t and the 7 joint
 * angles, deg), and README.txt with the commands that analyse the trial.
 * With --video, DIR also receives the videos that the two cameras film
 * (cmd-synth-video.c): cube-cam1.mp4, cube-cam2.mp4, static-cam1.mp4,
 * static-cam2.mp4, dynamic-cam1.mp4, dynamic-cam2.mp4, the truth of each
 * (<take>-camK-truth.csv: frame,marker,u,v,visible) and videos.csv (frames,
 * rate, codec, the frame showing trial frame 0, the clap, camera 2's delay).
 * Subject: the paper's arm (Table II, 65 kg, 1.74 m, α = 95°), right side,
 * shoulder at (0.3, 0.5, 0.9) m in the cube's frame.
 */
#include "cli.h"
#include "cli-synth.h"

#include "armdyn/protocol.h"
#include "armdyn/trc.h"
#include "armdyn/vlab_trial.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void usage(FILE *f)
{
  fprintf(f, "%s",
          _("usage: armdyn-cli synth --motion lift|reach|random --noise PX --out DIR\n"
            "         [--duration S] [--rate HZ] [--seed N] [--resolution 640x480|1920x1080] "
            "[--distortion] [--video]\n"));
}

static FILE *open_in(const char *dir, const char *name, char *path, size_t size)
{
  snprintf(path, size, "%s/%s", dir, name);
  return fopen(path, "w");
}

/* frame,marker,u,v rows of camera c; NaN = not seen = no row. */
static int write_tracks(const char *path, const double *uv, size_t n_frames, size_t n_markers,
                        size_t n_cams, size_t c, const AdProtocol *p, int first_role)
{
  FILE *f = fopen(path, "w");
  if (!f)
    return 0;
  fprintf(f, "frame,marker,u,v\n");
  for (size_t fr = 0; fr < n_frames; fr++)
    for (size_t k = 0; k < n_markers; k++) {
      const double *o = uv + ((fr * n_markers + k) * n_cams + c) * 2;
      if (isfinite(o[0]) && isfinite(o[1]))
        fprintf(f, "%zu,%s,%.4f,%.4f\n", fr, p->name[first_role + (int)k], o[0], o[1]);
    }
  return fclose(f) == 0;
}

static AdStatus write_trc(const char *path, const AdVec3 *pts, size_t n_frames, size_t n_markers,
                          double rate, const AdProtocol *p, int first_role, AdError *err)
{
  AdTrc *t = ad_trc_new(n_frames, n_markers, rate);
  if (!t)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  for (size_t k = 0; k < n_markers; k++)
    ad_trc_set_name(t, k, p->name[first_role + (int)k]);
  for (size_t f = 0; f < n_frames; f++)
    for (size_t k = 0; k < n_markers; k++)
      ad_trc_set_point(t, f, k, pts[f * n_markers + k]);
  AdStatus st = ad_trc_write(path, t, "mm", err);
  ad_trc_free(t);
  return st;
}

int ad_cli_synth(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  const char *cmd = "synth";
  const char *motion_name = NULL, *dir = NULL;
  double noise = NAN, duration = 6.0, rate = 60.0;
  unsigned long long seed = 1;
  AdVlabResolution res = AD_VLAB_VGA;
  int distorted = 0, video = 0;
  for (int i = 1; i < argc; i++) {
    const char *opt = argv[i];
    if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
      usage(stdout);
      return 0;
    }
    if (strcmp(opt, "--distortion") == 0) {
      distorted = 1;
      continue;
    }
    if (strcmp(opt, "--video") == 0) {
      video = 1;
      continue;
    }
    const char *v = ad_cli_value(cmd, argc, argv, &i);
    if (!v) {
      usage(stderr);
      return 2;
    }
    char *end = NULL;
    int ok = 1;
    if (strcmp(opt, "--motion") == 0) {
      motion_name = v;
      ok = strcmp(v, "lift") == 0 || strcmp(v, "reach") == 0 || strcmp(v, "random") == 0;
    } else if (strcmp(opt, "--out") == 0) {
      dir = v;
    } else if (strcmp(opt, "--noise") == 0) {
      noise = strtod(v, &end);
      ok = *end == '\0' && noise >= 0 && noise < 100;
    } else if (strcmp(opt, "--duration") == 0) {
      duration = strtod(v, &end);
      ok = *end == '\0' && duration >= 1.0 && duration <= 600.0;
    } else if (strcmp(opt, "--rate") == 0) {
      rate = strtod(v, &end);
      ok = *end == '\0' && rate >= 10.0 && rate <= 1000.0;
    } else if (strcmp(opt, "--seed") == 0) {
      seed = strtoull(v, &end, 10);
      ok = *v && *end == '\0';
    } else if (strcmp(opt, "--resolution") == 0) {
      ok = strcmp(v, "640x480") == 0 ? (res = AD_VLAB_VGA, 1)
           : strcmp(v, "1920x1080") == 0 ? (res = AD_VLAB_HD, 1) : 0;
    } else {
      ad_cli_error(cmd, _("unknown option %s"), opt);
      usage(stderr);
      return 2;
    }
    if (!ok) {
      ad_cli_error(cmd, _("invalid value '%s' for %s"), v, opt);
      return 2;
    }
  }
  if (!motion_name || !dir || isnan(noise)) {
    ad_cli_error(cmd, "%s", _("--motion, --noise and --out are required"));
    usage(stderr);
    return 2;
  }
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
    ad_cli_error(cmd, _("%s: cannot create the folder (%s)"), dir, strerror(errno));
    return 1;
  }
  AdError err;
  ad_error_clear(&err);
  AdVlabSubject subj;
  ad_vlab_subject_default(&subj, ad_v3(0.3, 0.5, 0.9));
  AdMotion motion;
  AdStatus st;
  if (strcmp(motion_name, "lift") == 0)
    st = ad_motion_lift(&motion, subj.model.alpha, duration, &err);
  else if (strcmp(motion_name, "reach") == 0)
    /* A steering-wheel rim point ahead of the shoulder, slightly medial and low. */
    st = ad_motion_reach(&motion, &subj.model, ad_v3_add(subj.model.shoulder_centre,
                                                         ad_v3(0.40, 0.05, -0.12)),
                         duration, &err);
  else
    st = ad_motion_random(&motion, seed, duration, &err);
  /* 2.5 s of the static posture, over AD_STATIC_MIN_S (issue 9: a shorter static trial turns
   * the arm's axes by its noise, and the analysis warns) */
  size_t n = (size_t)floor(duration * rate + 0.5), n_static = (size_t)ceil(2.5 * rate);
  AdVlabTrial *trial = NULL;
  if (st == AD_OK)
    st = ad_vlab_trial_new(&trial, &subj, &motion, rate, n, n_static, &err);
  if (st != AD_OK) {
    ad_cli_error(cmd, "%s", err.message);
    return 1;
  }
  AdVlabCamera cams[2];
  for (int c = 0; c < 2; c++)
    ad_vlab_camera_default(&cams[c], c, res, distorted);
  AdRng rng;
  ad_rng_seed(&rng, (uint64_t)seed);
  AdProtocol p = ad_protocol_default();
  char path[4096];
  int ok = 1;
  /* The cube and its two views. */
  AdVec3 cube[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(cube, ids, 1.0);
  FILE *f = open_in(dir, "cube.csv", path, sizeof path);
  ok &= f != NULL;
  if (f) {
    fprintf(f, "id,X,Y,Z\n");
    for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++)
      fprintf(f, "%d,%.6f,%.6f,%.6f\n", ids[k], cube[k].x, cube[k].y, cube[k].z);
    ok &= fclose(f) == 0;
  }
  for (int c = 0; c < 2 && ok; c++) {
    double uv[2 * AD_VLAB_CUBE_POINTS];
    ad_vlab_observe(&cams[c], cube, AD_VLAB_CUBE_POINTS, noise, &rng, uv);
    char name[32];
    snprintf(name, sizeof name, "cam%d.csv", c + 1);
    f = open_in(dir, name, path, sizeof path);
    ok &= f != NULL;
    if (!f)
      break;
    fprintf(f, "id,u,v\n");
    for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++)
      if (isfinite(uv[2 * k]))
        fprintf(f, "%d,%.4f,%.4f\n", ids[k], uv[2 * k], uv[2 * k + 1]);
    ok &= fclose(f) == 0;
  }
  /* Tracks of the static and dynamic trials. */
  double *uv_s = malloc(sizeof(double) * n_static * AD_MK_N_ROLES * 4);
  double *uv_d = malloc(sizeof(double) * n * 9 * 4);
  if (!uv_s || !uv_d) {
    free(uv_s);
    free(uv_d);
    ad_vlab_trial_free(trial);
    ad_cli_error(cmd, "%s", _("out of memory"));
    return 1;
  }
  ad_vlab_observe_trial(uv_s, trial->static_markers, n_static, AD_MK_N_ROLES, cams, 2, noise,
                        &rng);
  ad_vlab_observe_trial(uv_d, trial->markers, n, 9, cams, 2, noise, &rng);
  for (size_t c = 0; c < 2 && ok; c++) {
    char name[32];
    snprintf(name, sizeof name, "static_cam%zu.csv", c + 1);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    ok &= write_tracks(path, uv_s, n_static, AD_MK_N_ROLES, 2, c, &p, 0);
    snprintf(name, sizeof name, "dyn_cam%zu.csv", c + 1);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    ok &= write_tracks(path, uv_d, n, 9, 2, c, &p, AD_MK_DYNAMIC);
  }
  free(uv_s);
  free(uv_d);
  /* The truth. */
  if (ok) {
    snprintf(path, sizeof path, "%s/truth_static.trc", dir);
    st = write_trc(path, trial->static_markers, n_static, AD_MK_N_ROLES, rate, &p, 0, &err);
    if (st == AD_OK) {
      snprintf(path, sizeof path, "%s/truth_dyn.trc", dir);
      st = write_trc(path, trial->markers, n, 9, rate, &p, AD_MK_DYNAMIC, &err);
    }
    if (st != AD_OK) {
      ad_cli_error(cmd, "%s", err.message);
      ad_vlab_trial_free(trial);
      return 1;
    }
  }
  f = ok ? open_in(dir, "truth_torques.csv", path, sizeof path) : NULL;
  ok &= f != NULL;
  if (f) {
    fprintf(f, "t,T10x1,T10y1,T10z1,T12y1,T21x2,T32y2,T32z2\n");
    for (size_t i = 0; i < n; i++) {
      fprintf(f, "%.6f", (double)i / rate);
      for (int j = 0; j < AD_NTORQUE; j++)
        fprintf(f, ",%.10g", trial->torque[i * AD_NTORQUE + (size_t)j]);
      fprintf(f, "\n");
    }
    ok &= fclose(f) == 0;
  }
  f = ok ? open_in(dir, "truth_angles.csv", path, sizeof path) : NULL;
  ok &= f != NULL;
  if (f) {
    fprintf(f, "t,shoulder_flexion_deg,shoulder_abduction_deg,shoulder_rotation_deg,"
               "elbow_flexion_deg,pronation_deg,wrist_flexion_deg,wrist_radial_deviation_deg\n");
    for (size_t i = 0; i < n; i++) {
      fprintf(f, "%.6f", (double)i / rate);
      for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
        fprintf(f, ",%.8f", trial->angle[i * AD_N_JOINT_ANGLES + (size_t)j] * 180.0 / AD_PI);
      fprintf(f, "\n");
    }
    ok &= fclose(f) == 0;
  }
  f = ok ? open_in(dir, "README.txt", path, sizeof path) : NULL;
  ok &= f != NULL;
  if (f) {
    fprintf(f,
            "ArmDyn virtual-lab trial: motion %s, %.1f s at %g Hz, pixel noise %g px, "
            "seed %llu, %s cameras%s.\n"
            "Subject: the paper's arm (Table II), 65 kg, 1.74 m, right side, valgus 95 deg.\n\n"
            "armdyn-cli calibrate --cube cube.csv --view cam1.csv --view cam2.csv --out "
            "calib.ini%s\n"
            "armdyn-cli reconstruct --calib calib.ini --track static_cam1.csv --track "
            "static_cam2.csv --rate %g --out static.trc\n"
            "armdyn-cli reconstruct --calib calib.ini --track dyn_cam1.csv --track "
            "dyn_cam2.csv --rate %g --out dyn.trc\n"
            "armdyn-cli analyse --markers dyn.trc --static static.trc --mass 65 --height 1.74 "
            "--anthropometry paper --out torques.csv\n\n"
            "Compare torques.csv with truth_torques.csv (same columns).\n",
            motion_name, duration, rate, noise, seed, res == AD_VLAB_VGA ? "640x480" : "1920x1080",
            distorted ? " with lens distortion" : "", distorted ? " --distortion" : "", rate,
            rate);
    if (video)
      fprintf(f,
              "\nVideos (--video): what the two cameras film, with sound.\n"
              "  cube-cam1.mp4, cube-cam2.mp4        the calibration cube (26 white balls)\n"
              "  static-cam1.mp4, static-cam2.mp4    the static trial (16 markers)\n"
              "  dynamic-cam1.mp4, dynamic-cam2.mp4  the dynamic trial (9 markers)\n"
              "  cam1.mp4, cam2.mp4                  each camera's whole session: the three\n"
              "                      takes one after the other, as a camera left recording\n"
              "                      films them (the pictures are the takes' bit for bit)\n"
              "  <take>-camK-truth.csv  frame,marker,u,v,visible: each marker's projected centre\n"
              "                      (px, origin at the top-left corner, u = 0.5 the centre of\n"
              "                      the first column) and whether 95 %% of it is seen\n"
              "  videos.csv          frames, rate, codec; trial_frame0: the video frame that\n"
              "                      shows trial frame 0; clap_frame: the frame of the hand\n"
              "                      clap on the sound track; delay_frames: camera 2 started\n"
              "                      that many frames after camera 1 (7); take \"session\":\n"
              "                      cam1.mp4 and cam2.mp4, trial_frame0 that of the dynamic\n"
              "                      trial, clap_frame the first clap\n"
              "armdyn-cli sync --video static-cam1.mp4 --video static-cam2.mp4   # offset 7\n"
              "armdyn-cli sync --video cam1.mp4 --video cam2.mp4                 # offset 7\n");
    ok &= fclose(f) == 0;
  }
  if (!ok) {
    ad_vlab_trial_free(trial);
    ad_cli_error(cmd, _("%s: cannot write the file"), path);
    return 1;
  }
  int vst = video ? ad_cli_synth_videos(cmd, dir, trial, cams, seed) : 0;
  ad_vlab_trial_free(trial);
  if (vst != 0)
    return vst;
  /* TRANSLATORS: the trial length in seconds, the sample rate in hertz */
  printf(_("virtual trial '%s': %zu frames (%.1f s at %g Hz), noise %g px, written to %s\n"),
         motion_name, n, duration, rate, noise, dir);
  return 0;
}
