/* protocol.h — the marker protocol: which marker names play which role
 * (DESIGN §4), and the static trial that turns them into joint centres,
 * anatomical frames, segment lengths, the valgus angle and the dynamic
 * markers' positions on their segments.
 *
 * Pipeline position: right after the static trial's TRC file is read and
 * before any dynamic trial is analysed; its AdStaticTrial is read-only
 * afterwards and can be shared between threads.
 *
 * Conventions (DESIGN §3–4). Analysis frame: the lab frame (Z up, X
 * anterior, Y = Z × X) translated so that the shoulder centre of the static
 * trial is the origin and, for a left arm, mirrored through the sagittal
 * plane (Y → −Y) so that it is analysed as a right arm. Joint centres:
 * shoulder = SHO, elbow = mid(ELL, ELM), wrist = mid(WRR, WRU), hand end =
 * mid(MC2, MC5). Anatomical frames: x from the distal to the proximal joint
 * centre; y towards medial (arm ELM − ELL, forearm WRU − WRR, hand
 * MC5 − MC2) made orthogonal to x; z = x × y. The valgus angle α is the
 * angle between the arm's y and the forearm's x: 90° = the forearm in line
 * with the arm in the frontal plane (no carrying angle), below 90° = valgus
 * (the forearm deviates laterally, carrying angle 90° − α), 180° = the
 * forearm pointing laterally along the elbow's axis (a 90° varus).
 *
 * Markers per segment (issue 10): each segment has 3 to AD_SEG_MARKERS_MAX
 * (32, more than any cluster a lab puts on one segment) dynamic markers
 * (roles arm_1 … arm_32, forearm_…, hand_…; arm_4 and up optional, without
 * holes; arm_33 and up are refused naming the limit). A marker may play one static role and one
 * dynamic role at once (e.g. MC2 as hand_radial and hand_1); two static or
 * two dynamic roles may not share a marker. Old protocol files (the 16
 * roles) read unchanged.
 */
#ifndef ARMDYN_PROTOCOL_H
#define ARMDYN_PROTOCOL_H

#include "armdyn/status.h"
#include "armdyn/trc.h"
#include "armdyn/vec.h"

/* Marker roles, in the order of data/protocols/default.csv. */
typedef enum {
  AD_MK_SHOULDER = 0, /* SHO: shoulder centre estimate (static only) */
  AD_MK_ELBOW_LAT,    /* ELL: lateral epicondyle (static only) */
  AD_MK_ELBOW_MED,    /* ELM: medial epicondyle (static only) */
  AD_MK_WRIST_RAD,    /* WRR: radial styloid (static only) */
  AD_MK_WRIST_ULN,    /* WRU: ulnar styloid (static only) */
  AD_MK_HAND_RAD,     /* MC2: 2nd metacarpal head (static only) */
  AD_MK_HAND_ULN,     /* MC5: 5th metacarpal head (static only) */
  AD_MK_DYNAMIC,      /* first of the 9 dynamic markers: segment s, k-th = AD_MK_DYNAMIC + 3s + k */
  AD_MK_N_ROLES = AD_MK_DYNAMIC + 9
} AdMarkerRole;

#define AD_MARKER_NAME_MAX 64
#define AD_SEG_MARKERS_MAX 32 /* dynamic markers per segment, at most (bit masks of 32) */

/* Optional thorax markers (ISB, Wu et al. 2005): roles thorax_c7, thorax_t8,
 * thorax_ij, thorax_px. */
enum { AD_THX_C7 = 0, AD_THX_T8, AD_THX_IJ, AD_THX_PX, AD_THX_N };

/* Where the shoulder centre comes from (protocol row `shoulder_method`,
 * its marker column `acromion` or `score`): the acromion marker SHO, or
 * SCoRE from the dynamic trial (shoulder_centre.h). */
typedef enum { AD_SHOULDER_CENTRE_ACROMION = 0, AD_SHOULDER_CENTRE_SCORE } AdShoulderMethod;

typedef struct {
  char name[AD_MK_N_ROLES][AD_MARKER_NAME_MAX]; /* marker name of each role */
  int shoulder_method; /* AdShoulderMethod, default acromion */
  int n_extra[3]; /* dynamic markers of segment s beyond its 3 (0 … AD_SEG_MARKERS_MAX − 3) */
  char extra[3][AD_SEG_MARKERS_MAX - 3][AD_MARKER_NAME_MAX]; /* their names: arm_4 … */
  int have_thorax; /* 1 when the 4 thorax roles are given */
  char thorax[AD_THX_N][AD_MARKER_NAME_MAX];
} AdProtocol;

/* Dynamic markers of segment s (3 + n_extra[s]), and the name of the k-th
 * (k < that count; k < 3 are the AD_MK_DYNAMIC roles). */
int ad_protocol_n_markers(const AdProtocol *p, int segment);
const char *ad_protocol_marker(const AdProtocol *p, int segment, int k);

/* The default protocol of DESIGN §4 (the content of
 * data/protocols/default.csv). */
AdProtocol ad_protocol_default(void);

/* "upper arm", "forearm", "hand" for segment 0, 1, 2 (the dynamic markers
 * AD_MK_DYNAMIC + 3 s …); "unknown" otherwise. For messages. */
const char *ad_protocol_segment_name(int segment);

/* The role names of the protocol file ("shoulder_centre", …, "hand_3"). */
const char *ad_protocol_role_name(AdMarkerRole role);

/* Reads a protocol CSV (columns role, marker; each of the 16 roles exactly
 * once, the optional ones — arm_4 …, thorax_… — at most once; a name used
 * by at most one static and one dynamic role; non-empty, shorter than
 * AD_MARKER_NAME_MAX).
 * Errors name the file and line: AD_ERR_IO, AD_ERR_PARSE. */
AdStatus ad_protocol_read(AdProtocol *out, const char *path, AdError *err);

/* One (role, marker) row of a protocol, from a file or a store; line is
 * what errors name (the file's line, or the row's number). */
typedef struct {
  const char *role, *marker;
  long line;
} AdProtocolRow;

/* The protocol of n_rows rows, by the rules of ad_protocol_read (which
 * calls it); path names the source in errors ("path:line: …"). */
AdStatus ad_protocol_from_rows(AdProtocol *out, const AdProtocolRow *rows, size_t n_rows,
                               const char *path, AdError *err);

typedef enum { AD_SIDE_RIGHT = 0, AD_SIDE_LEFT } AdSide;

/* Everything the static trial measures. Positions in the analysis frame. */
typedef struct {
  AdSide side;
  AdVec3 origin_lab;      /* m, lab frame: the static shoulder centre (the analysis origin) */
  AdVec3 joint[4];        /* m, analysis frame: shoulder, elbow, wrist, hand end */
  AdMat3 R_ground_anat[3];/* anatomical frame of arm, forearm, hand (columns x, y, z) */
  double length_m[3];     /* m, joint-centre lengths a + b: shoulder–elbow, elbow–wrist, wrist–hand end */
  double alpha_rad;       /* rad, valgus angle: acos(arm y · forearm x) */
  double wrist_dot;       /* forearm y · hand z in the static pose (0 for the model's cardan wrist) */
  AdVec3 marker[3][3];    /* m, analysis frame: the 3 markers of each segment the kinematics
                             follows (for 3 markers: them; for more: the 3 spanning the largest
                             triangle, whose positions the pose stage fits from all seen) */
  AdVec3 marker_anat[3][3]; /* m, segment's anatomical frame, origin at its proximal joint centre */
  int n_frames;           /* static frames averaged */
  int n_seg_markers[3];   /* dynamic markers of each segment (protocol) */
  AdVec3 acromion_lab;    /* m, lab frame: SHO's static place (= origin_lab unless the centre
                             was given, ad_static_trial_build_centred) */
  AdVec3 seg_marker[3][AD_SEG_MARKERS_MAX]; /* m, analysis frame: all of them */
  int followed[3][3];     /* marker[s][k] = seg_marker[s][followed[s][k]] */
} AdStaticTrial;

/* Maps a lab-frame point (m) of this subject into the analysis frame, and
 * back. Mirroring applies to left arms only. */
AdVec3 ad_static_to_analysis(const AdStaticTrial *st, AdVec3 p_lab);
AdVec3 ad_static_to_lab(const AdStaticTrial *st, AdVec3 p_analysis);

/* Builds the static trial from trc (every role's marker present in at
 * least one frame; each marker is averaged over the frames where it is
 * present). Errors: AD_ERR_BAD_INPUT naming a marker that is missing from
 * the file or never present; AD_ERR_DEGENERATE for coincident joint
 * centres, epicondyles/styloids/metacarpals on the segment axis, or a
 * segment's dynamic markers collinear. */
AdStatus ad_static_trial_build(AdStaticTrial *out, const AdTrc *trc, const AdProtocol *p,
                               AdSide side, AdError *err);

/* The same with the shoulder centre given (lab frame, m; e.g. by SCoRE)
 * instead of SHO's place; shoulder_lab NULL = ad_static_trial_build. */
AdStatus ad_static_trial_build_centred(AdStaticTrial *out, const AdTrc *trc, const AdProtocol *p,
                                       AdSide side, const AdVec3 *shoulder_lab, AdError *err);

#endif
