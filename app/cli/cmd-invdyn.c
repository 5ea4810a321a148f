/* cmd-invdyn.c — `armdyn-cli invdyn`: paper eq. 30 on a K.csv kinematics
 * file, writing the 7 torque components, rcond and the 14 multipliers of
 * every frame (README, core-dynamics section; invdyn.h). */
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/invdyn.h"
#include "armdyn/kinematics_csv.h"

static const char *const torque_names[AD_NTORQUE] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                                     "T21x2", "T32y2", "T32z2"};

static void usage(FILE *out)
{
  fprintf(out, "%s",
          _("usage: armdyn-cli invdyn --kinematics K.csv [--model paper] [--solver dense|fast] "
            "--out T.csv\n\n"
            "Inverse dynamics of the arm (paper eq. 30) for every frame of K.csv.\n"
            "  --kinematics K.csv  t, x_i..e3_i, xd_i..e3d_i, xdd_i..e3dd_i (i = 1..3), by name\n"
            "  --model paper       the paper's Table II arm, alpha = 95 deg (the only model)\n"
            "  --solver dense      21x21 LAPACK LU, rcond of LAPACK (default)\n"
            "  --solver fast       block elimination, same torques, geometric rcond\n"
            "  --out T.csv         t,T10x1,T10y1,T10z1,T12y1,T21x2,T32y2,T32z2,rcond,"
            "lambda1..lambda14\n"));
}

static int write_results(const char *path, const AdKinematics *k, const AdInvdynResult *r)
{
  FILE *f = fopen(path, "w");
  if (!f) {
    ad_cli_error("invdyn", _("%s: cannot create: %s"), path, strerror(errno));
    return 1;
  }
  fputs("t", f);
  for (int c = 0; c < AD_NTORQUE; c++)
    fprintf(f, ",%s", torque_names[c]);
  fputs(",rcond", f);
  for (int c = 0; c < AD_NCONS; c++)
    fprintf(f, ",lambda%d", c + 1);
  fputc('\n', f);
  for (size_t i = 0; i < k->n_frames; i++) {
    fprintf(f, "%.17g", k->t[i]);
    for (int c = 0; c < AD_NTORQUE; c++)
      fprintf(f, ",%.17g", r[i].torque[c]);
    fprintf(f, ",%.6g", r[i].rcond);
    for (int c = 0; c < AD_NCONS; c++)
      fprintf(f, ",%.17g", r[i].lambda[c]);
    fputc('\n', f);
  }
  int bad = ferror(f);
  if (fclose(f) != 0 || bad) {
    ad_cli_error("invdyn", _("%s: write error"), path);
    return 1;
  }
  return 0;
}

int ad_cli_invdyn(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  const char *kin = NULL, *out = NULL, *model = "paper", *solver_name = "dense";
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char **dst = NULL;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(a, "--kinematics") == 0) {
      dst = &kin;
    } else if (strcmp(a, "--out") == 0) {
      dst = &out;
    } else if (strcmp(a, "--model") == 0) {
      dst = &model;
    } else if (strcmp(a, "--solver") == 0) {
      dst = &solver_name;
    } else {
      ad_cli_error("invdyn", _("unknown option %s (see --help)"), a);
      usage(stderr);
      return 2;
    }
    if (!(*dst = ad_cli_value("invdyn", argc, argv, &i)))
      return 2;
  }
  if (!kin || !out) {
    ad_cli_error("invdyn", "%s", _("--kinematics and --out are required"));
    usage(stderr);
    return 2;
  }
  if (strcmp(model, "paper") != 0) {
    ad_cli_error("invdyn", _("unknown model '%s' (known: paper)"), model);
    return 2;
  }
  AdInvdynSolver solver;
  if (ad_invdyn_solver_parse(solver_name, &solver) != AD_OK) {
    ad_cli_error("invdyn", _("unknown solver '%s' (known: dense, fast)"), solver_name);
    return 2;
  }

  AdError err;
  AdKinematics *k = NULL;
  if (ad_kinematics_csv_read(kin, &k, &err) != AD_OK) {
    ad_cli_error("invdyn", "%s", err.message);
    return 1;
  }
  AdModel m;
  ad_model_paper(&m);
  AdInvdynResult *res = calloc(k->n_frames, sizeof *res);
  AdInvdynWork *w = malloc(sizeof *w);
  if (!res || !w) {
    ad_cli_error("invdyn", "%s", _("out of memory"));
    free(res);
    free(w);
    ad_kinematics_free(k);
    return 1;
  }
  int status = 0;
  size_t flagged = 0;
  for (size_t i = 0; i < k->n_frames && status == 0; i++) {
    AdStatus st = ad_invdyn_frame(&res[i], &m, w, solver, k->q + i * AD_NQ, k->qd + i * AD_NQ,
                                  k->qdd + i * AD_NQ, &err);
    if (st != AD_OK) {
      /* TRANSLATORS: file:line: frame number: reason */
      ad_cli_error("invdyn", _("%s:%ld: frame %zu: %s"), kin, k->line[i], i, err.message);
      status = 1;
    } else if (res[i].near_singular) {
      flagged++;
      /* TRANSLATORS: a warning; rcond is the reciprocal condition number */
      ad_cli_error("invdyn", _("%s:%ld: warning: frame %zu is near-singular (rcond %.3g), "
                               "its torques are unreliable"),
                   kin, k->line[i], i, res[i].rcond);
    }
  }
  if (status == 0)
    status = write_results(out, k, res);
  if (status == 0)
    /* TRANSLATORS: summary: frames, solver name, near-singular frames, output file */
    printf(_("%zu frames solved (%s solver), %zu near-singular; written to %s\n"), k->n_frames,
           ad_invdyn_solver_name(solver), flagged, out);
  free(res);
  free(w);
  ad_kinematics_free(k);
  return status;
}
