/* analysis.c — ad_analysis_run(): the stages of one analysis in order
 * (see analysis.h). Each stage lives in its own file; this one only wires
 * them and derives the hand's path.
 *
 * Pipeline position: the whole of DESIGN §1 step 6 after reconstruction.
 */
#include "armdyn/analysis.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/memory.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

AdAnalysisOptions ad_analysis_default_options(void)
{
  AdAnalysisOptions o;
  memset(&o, 0, sizeof o);
  o.sex = AD_SEX_MALE;
  o.anthropometry = AD_ANTHRO_DEMPSTER_WINTER;
  o.side = AD_SIDE_RIGHT;
  o.path = AD_KIN_RTS; /* issue 9: at least as good as raw and consistent */
  o.smooth = ad_smooth_default_options();
  o.solver = AD_SOLVER_FAST;
  o.protocol = ad_protocol_default();
  o.hand_load = ad_ext_load_none();
  o.shoulder = AD_SHOULDER_MOVING;
  o.axes = ad_lab_axes_default();
  o.from_s = -INFINITY;
  o.to_s = INFINITY;
  return o;
}

void ad_analysis_free(AdAnalysis *a)
{
  if (!a)
    return;
  ad_trial_kinematics_free(a->kin);
  free(a->time_s);
  free(a->id);
  free(a->torque);
  free(a->angle);
  free(a->hand_lab);
  free(a->hand_speed);
  free(a->valid);
  free(a->near_singular);
  free(a->moments);
  free(a->seg_check);
  free(a->exclusions);
  free(a->thorax_angle);
  free(a->shoulder_lab);
  free(a->shoulder_speed);
  free(a);
}

static AdAnalysis *alloc_analysis(size_t n, double rate)
{
  AdAnalysis *a = calloc(1, sizeof *a);
  if (!a)
    return NULL;
  a->n_frames = n;
  a->rate_hz = rate;
  a->kin = ad_trial_kinematics_new(n, rate);
  a->time_s = malloc(sizeof(double) * (n + 1));
  a->id = calloc(n + 1, sizeof *a->id);
  a->torque = malloc(sizeof(double) * (n + 1) * AD_NTORQUE);
  a->angle = malloc(sizeof(double) * (n + 1) * AD_N_JOINT_ANGLES);
  a->hand_lab = malloc(sizeof(AdVec3) * (n + 1));
  a->hand_speed = malloc(sizeof(double) * (n + 1));
  a->valid = calloc(n + 1, 1);
  a->near_singular = calloc(n + 1, 1);
  a->moments = calloc(n + 1, sizeof *a->moments);
  a->seg_check = calloc(3 * n + 1, sizeof *a->seg_check);
  a->shoulder_lab = malloc(sizeof(AdVec3) * (n + 1));
  a->shoulder_speed = malloc(sizeof(double) * (n + 1));
  if (!a->moments || !a->seg_check || !a->shoulder_lab || !a->shoulder_speed || !a->kin ||
      !a->time_s || !a->id || !a->torque || !a->angle || !a->hand_lab ||
      !a->hand_speed || !a->valid || !a->near_singular) {
    ad_analysis_free(a);
    return NULL;
  }
  return a;
}

/* The subject's model: anthropometry scaled to the static trial's lengths,
 * its α, gravity along −Z, shoulder at the analysis origin. */
static AdStatus subject_model(AdModel *m, const AdStaticTrial *st, const AdAnalysisOptions *opt,
                              AdError *err)
{
  AdAnthroInput in = {opt->mass_kg, opt->height_m, opt->sex, {0, 0, 0}};
  for (int s = 0; s < 3; s++)
    in.length_m[s] = st->length_m[s];
  AdSegmentParams seg[3];
  AdStatus status = ad_anthropometry_compute(seg, opt->anthropometry, &in, err);
  if (status != AD_OK)
    return status;
  if (opt->anthro_perturb)
    ad_anthro_perturb_apply(seg, opt->anthro_perturb);
  AdBodyParams body[3];
  for (int s = 0; s < 3; s++) {
    body[s].mass = seg[s].mass;
    body[s].a = seg[s].a;
    body[s].b = seg[s].b;
    body[s].Jxx = seg[s].Jxx;
    body[s].Jyy = seg[s].Jyy;
    body[s].Jzz = seg[s].Jzz;
  }
  return ad_model_init(m, body, st->alpha_rad, ad_v3(0, 0, -9.81), ad_v3(0, 0, 0), err);
}

/* The moving shoulder's path (moving_base.h), when asked for and the
 * dynamic trial has the marker; the markers made relative to it. */
static AdStatus shoulder_path(AdShoulderPath **sp, AdAnalysis *a, AdMarkerTrial *mt,
                              const AdTrc *static_trc, const AdTrc *dynamic_trc,
                              const AdStaticTrial *st, const AdAnalysisOptions *opt,
                              AdError *err)
{
  *sp = NULL;
  a->shoulder = AD_SHOULDER_FIXED;
  if (opt->shoulder != AD_SHOULDER_MOVING)
    return AD_OK;
  /* A shoulder marker that is not followed in the dynamic trial (absent, or
   * never seen long enough to smooth: e.g. digitised in the static trial
   * only) leaves the shoulder fixed, and says so. */
  const char *sho = opt->protocol.name[AD_MK_SHOULDER];
  int mk = ad_trc_find(dynamic_trc, sho);
  size_t seen = 0;
  for (size_t f = 0; mk >= 0 && f < dynamic_trc->n_frames; f++)
    seen += (size_t)ad_trc_is_valid(dynamic_trc, f, (size_t)mk);
  AdVec3 ref; /* the marker in the static trial: r_S is its displacement from there */
  if (!ad_trc_marker_mean(static_trc, sho, &ref))
    seen = 0;
  AdStatus status = seen ? ad_shoulder_path_from_trc(sp, dynamic_trc, sho, ref, st, &opt->smooth,
                                                     err)
                         : AD_ERR_DEGENERATE;
  if (status == AD_ERR_DEGENERATE) {
    ad_error_clear(err);
    a->shoulder_marker_missing = 1;
    return AD_OK;
  }
  if (status != AD_OK)
    return status;
  a->shoulder = AD_SHOULDER_MOVING;
  a->n_shoulder_missing = ad_marker_trial_shift(mt, *sp);
  return AD_OK;
}

static AdStatus run_prepared(AdAnalysis **out, const AdTrc *static_trc, const AdTrc *dynamic_trc,
                             const AdAnalysisOptions *opt, const AdMat3 *R, size_t first,
                             AdError *err)
{
  AdStaticTrial st;
  AdStatus status = ad_static_trial_build(&st, static_trc, &opt->protocol, opt->side, err);
  AdScoreResult score;
  memset(&score, 0, sizeof score);
  if (status == AD_OK && opt->protocol.shoulder_method == AD_SHOULDER_CENTRE_SCORE &&
      (status = ad_score_trial(&score, static_trc, dynamic_trc, &opt->protocol, err)) == AD_OK)
    status = ad_static_trial_build_centred(&st, static_trc, &opt->protocol, opt->side,
                                           &score.centre_child, err);
  if (status != AD_OK)
    return status;
  AdModel model;
  status = subject_model(&model, &st, opt, err);
  if (status != AD_OK)
    return status;
  size_t n = dynamic_trc->n_frames;
  AdAnalysis *a = alloc_analysis(n, dynamic_trc->rate_hz);
  if (!a)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
  a->path = opt->path;
  AdMarkerTrial *mt = NULL;
  status = ad_marker_trial_checked(&mt, a->seg_check, dynamic_trc, &opt->protocol, &st, err);
  if (status != AD_OK) {
    ad_analysis_free(a);
    return status;
  }
  a->protocol = opt->protocol;
  a->score = score;
  a->model = model;
  a->static_trial = st;
  for (size_t f = 0; f < n; f++)
    a->time_s[f] = dynamic_trc->time_s[f];
  a->n_rejected = mt->n_rejected;
  a->first_frame = first;
  ad_lab_axes_check(&st, &a->arm_from_up_deg, &a->medial_wrong);
  a->arm_not_hanging = a->arm_from_up_deg > AD_LAB_HANG_MAX_DEG;
  a->static_s = static_trc->rate_hz > 0.0 ? (double)st.n_frames / static_trc->rate_hz : 0.0;
  a->static_short = a->static_s < AD_STATIC_MIN_S;
  AdShoulderPath *sp = NULL;
  status = shoulder_path(&sp, a, mt, static_trc, dynamic_trc, &st, opt, err);
  if (status != AD_OK) {
    ad_marker_trial_free(mt);
    ad_analysis_free(a);
    return status;
  }
  status = opt->path == AD_KIN_RAW ? ad_kinematics_raw(a->kin, &model, &st, mt, &opt->smooth, err)
           : opt->path == AD_KIN_ANGLE_SMOOTHING
               ? ad_kinematics_angle_smoothing(a->kin, &model, &st, mt, &opt->smooth, err)
           : opt->path == AD_KIN_RTS ? ad_kinematics_rts(a->kin, &model, &st, mt, &opt->smooth, err)
               : ad_kinematics_consistent(a->kin, &model, &st, mt, &opt->smooth, err);
  if (status != AD_OK) {
    ad_marker_trial_free(mt);
    /* Say why markers were missing when collinear frames made them so. */
    if (err && a->n_rejected > 0) {
      char why[AD_ERROR_MESSAGE_SIZE];
      snprintf(why, sizeof why, "%s", err->message);
      ad_error_set(err, status, "%s (%zu segment-frames had collinear markers, treated as missing)",
                   why, a->n_rejected);
    }
    ad_analysis_free(a);
    ad_shoulder_path_free(sp);
    return status;
  }
  if (sp)
    ad_kinematics_add_base(a->kin, sp);
  AdInvdynWork work;
  AdExtLoad load = opt->side == AD_SIDE_LEFT ? ad_ext_load_mirrored(&opt->hand_load)
                                             : opt->hand_load;
  a->n_valid = 0;
  for (size_t f = 0; f < n; f++) {
    double *tq = a->torque + f * AD_NTORQUE, *ang = a->angle + f * AD_N_JOINT_ANGLES;
    for (int j = 0; j < AD_NTORQUE; j++)
      tq[j] = NAN;
    for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
      ang[j] = NAN;
    a->hand_lab[f] = ad_v3(NAN, NAN, NAN);
    a->hand_speed[f] = NAN;
    a->shoulder_lab[f] = ad_v3(NAN, NAN, NAN);
    a->shoulder_speed[f] = NAN;
    a->valid[f] = 0;
    if (!a->kin->valid[f])
      continue;
    const double *q = a->kin->q + f * AD_NQ, *qd = a->kin->qd + f * AD_NQ,
                 *qdd = a->kin->qdd + f * AD_NQ;
    int inside;
    AdExtLoad fl = ad_hand_load_frame(opt->hand_series, &load, a->time_s[f], R, &st, &model, q,
                                      &inside);
    a->n_load_outside += (size_t)(opt->hand_series && !inside);
    if (ad_invdyn_load_frame(&a->id[f], &model, &work, opt->solver, q, qd, qdd, &fl, NULL) !=
        AD_OK)
      continue;
    if (opt->path == AD_KIN_RAW) {
      if (ad_fk_angles_from_q(q, model.alpha, ang, NULL, NULL) != AD_OK)
        continue;
    } else {
      memcpy(ang, a->kin->theta + f * AD_N_JOINT_ANGLES, sizeof(double) * AD_N_JOINT_ANGLES);
    }
    memcpy(tq, a->id[f].torque, sizeof a->id[f].torque);
    ad_joint_moments(&a->moments[f], &model, q, &a->id[f]);
    a->near_singular[f] = (unsigned char)a->id[f].near_singular;
    /* Hand end = hand CoM + A3 (−b3, 0, 0); velocity adds ω × that arm. */
    AdQuat e3 = ad_q_eul(q, AD_BODY_HAND);
    ad_quat_normalize(&e3);
    AdVec3 lever = ad_m3_mul_v(ad_quat_to_rot(e3), ad_v3(-model.body[AD_BODY_HAND].b, 0, 0));
    AdVec3 hand = ad_v3_add(ad_q_pos(q, AD_BODY_HAND), lever);
    AdVec3 omega = ad_quat_omega_ground(e3, ad_q_eul(qd, AD_BODY_HAND));
    AdVec3 v = ad_v3_add(ad_q_pos(qd, AD_BODY_HAND), ad_v3_cross(omega, lever));
    a->hand_lab[f] = ad_static_to_lab(&st, hand);
    a->hand_speed[f] = ad_v3_norm(v);
    AdVec3 rs = sp ? sp->pos[f] : ad_v3(0, 0, 0);
    a->shoulder_lab[f] = ad_static_to_lab(&st, rs);
    a->shoulder_speed[f] = sp ? ad_v3_norm(sp->vel[f]) : 0.0;
    a->shoulder_excursion_m = fmax(a->shoulder_excursion_m, ad_v3_norm(rs));
    if (R) {
      a->hand_lab[f] = ad_m3_tmul_v(*R, a->hand_lab[f]);
      a->shoulder_lab[f] = ad_m3_tmul_v(*R, a->shoulder_lab[f]);
    }
    a->valid[f] = 1;
    a->n_valid++;
  }
  ad_shoulder_path_free(sp);
  status = ad_analysis_thorax_angles(a, static_trc, dynamic_trc, err);
  if (status == AD_OK)
    status = ad_analysis_set_neutral(a, opt->neutral, err);
  if (status == AD_OK)
    status = ad_exclusions_find(&a->exclusions, &a->n_exclusions, a->valid, a->kin->valid,
                              a->seg_check, mt, &st, opt->smooth.min_run_frames, n, err);
  ad_marker_trial_free(mt);
  if (status != AD_OK) {
    ad_analysis_free(a);
    return status;
  }
  *out = a;
  return AD_OK;
}

AdStatus ad_analysis_run(AdAnalysis **out, const AdTrc *static_trc, const AdTrc *dynamic_trc,
                         const AdAnalysisOptions *opt, AdError *err)
{
  AD_ASSERT(out && static_trc && dynamic_trc && opt);
  *out = NULL;
  /* The memory this analysis frees kept for the next one (memory.h). */
  ad_memory_keep();
  /* Lab axes and time window first (lab_axes.h): copies when they change anything. */
  AdMat3 R;
  AdStatus status = ad_lab_axes_rotation(&R, &opt->axes, err);
  if (status != AD_OK)
    return status;
  int rot = !ad_lab_axes_is_default(&opt->axes);
  size_t first = 0, n = ad_trc_window(dynamic_trc, opt->from_s, opt->to_s, &first);
  if (n < dynamic_trc->n_frames && n < 8)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "the time window %g to %g s holds %zu frames of the dynamic trial "
                        "(at least 8 are needed)",
                        opt->from_s, opt->to_s, n);
  AdTrc *st2 = rot ? ad_trc_rotated(static_trc, &R, 0, static_trc->n_frames) : NULL;
  AdTrc *dy2 = rot || n < dynamic_trc->n_frames
                   ? ad_trc_rotated(dynamic_trc, rot ? &R : NULL, first, n) : NULL;
  if ((rot && !st2) || ((rot || n < dynamic_trc->n_frames) && !dy2)) {
    ad_trc_free(st2);
    ad_trc_free(dy2);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for the rotated trials");
  }
  status = run_prepared(out, st2 ? st2 : static_trc, dy2 ? dy2 : dynamic_trc, opt,
                        rot ? &R : NULL, first, err);
  ad_trc_free(st2);
  ad_trc_free(dy2);
  return status;
}
