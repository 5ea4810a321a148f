/* tracker_internal.h — private to core/src/track: the tracker's state
 * (tracker.c: life cycle, filter, outcome of a frame) shared with its
 * matching stage (tracker_match.c: search windows, blob candidates, the
 * joint assignment and the UNCERTAIN rules). */
#ifndef ARMDYN_TRACK_TRACKER_INTERNAL_H
#define ARMDYN_TRACK_TRACKER_INTERNAL_H

#include "armdyn/track.h"
#include "armdyn/vec.h"
#include "blob_detect.h"

#define MAX_CAND 12 /* candidates kept per marker */
#define MAX_DET 64  /* blobs detected per window */
#define AD_TRK_HIST 256      /* frames of clean positions kept per marker (clusters) */
#define AD_TRK_MAX_ANCHORS 8 /* cluster mates a prediction leans on */
#define AD_TRK_RIGID_VEL_FRAMES 6.0 /* frames the offset's velocity is extrapolated, then held */

typedef struct {
  AdBlob blob;
  double cost; /* d² + ln(S_u S_v), the innovation variance floored at cost_floor */
  double d2;   /* d² with the variance floored at the search floor (gate, JUMP) */
  int id;      /* frame-wide blob id */
  int crowded; /* another blob touches it: its centroid may be pulled */
} Cand;

typedef struct {
  int active, pending;
  double seed_u, seed_v;
  double x[2][3], P[2][3][3]; /* per axis (u, v): state and covariance, px, px/frame … */
  double radius_avg;          /* px, running radius of the matched blobs (0: not known) */
  int lost_run;               /* frames since the last confident update */
  int blind_run;              /* frames since the last position used at all */
  int hidden_run;             /* of those, frames with no blob at all */
  int reacquire_left;
  AdVec3 X[2];                /* m, lab: last triangulated points (stereo) */
  long X_step[2];
  int n_X;
  /* this frame */
  double cu, cv, su, sv, lndet;
  Cand cand[MAX_CAND];
  int n_cand, assigned; /* index in cand, -1: none */
  unsigned flags;
  int seeded_now;
  int fresh;                  /* the first frame after its seed is being judged */
  int stereo_now;             /* the prediction is the other camera's (3D) this frame */
  double contrast_avg;        /* grey levels, running contrast of the matched blobs */
  double contrast_peak;       /* grey levels, the highest contrast_avg so far */
  double background_avg;      /* grey levels, running local background of those blobs */
  int cluster;                /* rigid cluster, -1 none (tracker_rigid.c) */
  int rigid_now;              /* (ru, rv) ± rs: the cluster's prediction this frame */
  int rigid_settled;          /* this frame's match was settled by it */
  double ru, rv, rs;          /* px */
  int pair_now;               /* (pu, pv) ± ps: its share of a blob merged with another
                                 segment's marker this frame */
  double pu, pv, ps;          /* px */
  /* Stopped but searched for (tracker_reacquire.c): not active, its
   * cluster's prediction watched for relock_frames frames of one blob. */
  int dormant;
  int relock_run;             /* consecutive frames of a blob at the prediction */
  long relock_step;           /* step of the last of them */
  double relock_u, relock_v;  /* px, that blob */
  double relock_du, relock_dv;/* px, its offset from the prediction */
  double qu, qv, qs;          /* px, this frame's prediction (NaN: none) */
  int q_next;                 /* it came from the next segment's markers */
  int joint_now;              /* it came from the cluster's joint search (tracker_stereo_joint.c) */
  int relock_joint;           /* the re-lock run's frames came from it */
  int pj_run;                 /* frames in a row placed by the two views' joint search */
  long pj_step;               /* step of the last of them */
  double pj_u, pj_v;          /* px, its blob there */
  double pj_du, pj_dv;        /* px, that blob's offset from the prediction */
  int pj_sphere;              /* those frames placed it on its sphere about a joint centre */
  double pj_vu, pj_vv;        /* px, the offset's change in the last of them */
  int pick_ok;                /* pick: the blob at it this frame */
  AdBlob pick;
  int pick_contest;           /* that blob may be this mate's (index + 1; 0: none) */
  int contest;                /* re-locked on such a blob, not confirmed since: reported
                                 UNCERTAIN (tracker_reacquire.c, ad_trk_contest) */
  /* Stereo (tracker_stereo_rigid.c): its 3D point this frame (TRACKED
   * here and seen by the other camera), m, lab. */
  int X_ok;
  AdVec3 X_now;
  /* Its 3D point in the frame of the previous (0) and the next (1)
   * segment's markers when last seen with them in both views
   * (tracker_next3d.c). */
  double n3_rel[2][3];
  int n3_ok[2];
  double n3_anchor[2][3];     /* the first of the frames in a row where it stayed put there */
  int n3_run[2];              /* their count */
  int n3_now;                 /* this frame's prediction from it: (n3u, n3v) ± n3s, px */
  int shifted;                /* its prediction was moved by its segment's shift this frame */
  double n3u, n3v, n3s;
  /* Both cameras (tracker_lone.c): found again while its segment was lost
   * in both views and not confirmed since (2: confirmed this frame). */
  int lone;
} Marker;

typedef struct AdTrkJointFit AdTrkJointFit;

struct AdTracker {
  AdTrackerOptions o;
  size_t n;
  Marker *m;
  int k;                  /* filter states per axis: 3 or 2 */
  double F[3][3], Q[3][3];
  double Fcv[3][3], Qcv[3][3]; /* the constant-velocity model, for coasting */
  AdBlobScratch scratch;
  AdBlob det[MAX_DET];
  double *uniq_uv;        /* n × MAX_CAND × 2: the frame's distinct blobs */
  int *owner;             /* n × MAX_CAND: marker a blob is assigned to, -1 */
  int n_uniq;
  int width, height;
  long step;
  int stereo;
  AdDltCamera self, other;
  int other_front;        /* the sign of the other camera's projection denominator in
                             front of it (epipolar.c's ad_stereo_ray): votes of the points
                             triangulated from both views (tracker_stereo_rigid.c),
                             clamped to ±FRONT_VOTES; 0 until one is */
  double scale;           /* the frame's size against 640 × 480 (min_search_px / 6) */
  int clusters;           /* 1 when a marker has a cluster */
  double *hist;           /* n × AD_TRK_HIST × 2: clean positions by step (NaN: none) */
  int *rigid_clean;       /* 2 n: scratch of tracker_rigid.c */
  /* The 3D distances of each marker to its cluster mates (tracker_stereo_rigid.c):
   * mate: n × AD_TRK_MAX_ANCHORS indices (-1: none); dist: n × AD_TRK_MAX_ANCHORS × 3
   * (count, sum, sum of squares, m). NULL until clusters are set. */
  int *mate;
  double *dist;
  /* The handedness of each 3-marker cluster against the next segment
   * (tracker_pair_joint.c): per marker index of the cluster's first
   * marker, frames with a positive and a negative sign, and the least
   * |sign| seen. NULL until the pair's joint search runs. */
  double *chir;
  unsigned char *flipped; /* n: one of two labels its cluster's flipped handedness says are
                             swapped, until a frame all seen (tracker_pair_hand.c) */
  /* The joints' fits, 2 n (cluster × side; tracker_joint_centre.c), NULL
   * until learnt. */
  AdTrkJointFit *joint;
};

/* The ball's look (tracker_look.c): learnt from a confident match (its
 * running radius, contrast and background; restart: contrast and
 * background from this blob alone); 1 when blob b's contrast changed:
 * outside [1/1.5, 1.5] × the marker's running contrast, unless the same
 * peak on the marker's running background (a ball in front of something
 * brighter or darker) lies in it and b has the marker's size. */
void ad_trk_look_learn(Marker *m, const AdBlob *b, int restart);
int ad_trk_contrast_changed(const AdTracker *t, const Marker *m, const AdBlob *b);

/* Kalman filter per axis (tracker.c). */
void ad_trk_kf_init(const AdTracker *t, Marker *m, double u, double v);
void ad_trk_kf_predict(const AdTracker *t, Marker *m);
void ad_trk_kf_update(const AdTracker *t, Marker *m, double u, double v, double r2);

/* Matching (tracker_match.c), in the order ad_tracker_step calls them. */
void ad_trk_seed_frame(AdTracker *t, Marker *m, int index, const AdImage8 *img, AdTrackPoint *p);
void ad_trk_search(AdTracker *t, Marker *m, const AdImage8 *img, const double *ouv);
/* The search of ad_trk_search from the filter's predicted state as it is
 * (no new prediction): after tracker_shift.c moved it. */
void ad_trk_search_here(AdTracker *t, Marker *m, const AdImage8 *img, const double *ouv);
/* A segment that started or stopped at once (tracker_shift.c): its
 * markers' predictions moved by the one shift that puts a blob under each;
 * ad_trk_shift_flag marks them JUMP (UNCERTAIN) after the judgement. */
void ad_trk_shift(AdTracker *t, const AdImage8 *img, const double *other_uv);
void ad_trk_shift_flag(AdTracker *t);
void ad_trk_assign(AdTracker *t);
void ad_trk_judge(AdTracker *t);
/* 1 when marker m (index) is UNCERTAIN only for a close neighbour, on a
 * clean blob of its own that is the nearest to its prediction. */
int ad_trk_close_call(const AdTracker *t, const Marker *m, int index);
/* Frame-wide id of a blob seen at (u, v). */
int ad_trk_blob_id(AdTracker *t, double u, double v);
/* The marker the blob seen at (u, v) is assigned to this frame, -1; reads
 * the frame's blob table only (ad_trk_blob_id would add to it). */
int ad_trk_blob_owner(const AdTracker *t, double u, double v);

/* Merged blobs (tracker_merge.c): after ad_trk_judge, a blob shared by 2–3
 * markers split by a fit of one disc each; a good split makes them clean. */
void ad_trk_merge(AdTracker *t, const AdImage8 *img);
/* After the seeds of a frame: two seeds snapped to one blob (two markers
 * merged) keep their clicks instead. */
void ad_trk_seed_merged(AdTracker *t, AdTrackPoint *out);

/* Rigid clusters (tracker_rigid.c): after ad_trk_judge, the cluster's
 * prediction of every unresolved marker, settling it when the blob there
 * is unmistakable; after the outcome, the clean positions recorded. */
void ad_trk_rigid(AdTracker *t, const AdImage8 *img, const AdTrackPoint *out);
void ad_trk_rigid_record(AdTracker *t, const AdTrackPoint *out);
/* Its helpers (tracker_rigid.c's top comment): marker i's offset from the
 * anchors' mean at step; their similarity map from r to `to` applied to
 * i (now_uv: the anchors' positions at `to`, NULL: the history's); the
 * prediction p̂ ± σ of i from anchors matched now. 0 when unknown. */
int ad_trk_offset_at(const AdTracker *t, size_t i, const int *anchor, int n_anchor, long step,
                     double *ou, double *ov);
int ad_trk_similarity_at(const AdTracker *t, size_t i, const int *anchor, int n_anchor, long r,
                         long to, const double *now_uv, double *pu, double *pv);
int ad_trk_predict(const AdTracker *t, size_t i, const int *anchor, int n_anchor,
                   const double *now_uv, double *pu, double *pv, double *sigma);


/* One camera alone (tracker_alone.c): last, a TRACKED position within the
 * two balls' radii of another marker's point of the frame in out (or its
 * prediction while it is followed or searched for) made UNCERTAIN
 * (SHARED); nothing with stereo. */
void ad_trk_alone(AdTracker *t, AdTrackPoint *out);
/* The same before the outcome, on the matches (so that such a match does
 * not update the marker's filter): a clean one made SHARED. */
void ad_trk_alone_match(AdTracker *t, const AdTrackPoint *out);

/* Outcome (tracker_outcome.c): marker i's point of the frame, its filter
 * updated from a confident match only; stereo memory of a match. */
void ad_trk_conclude(AdTracker *t, size_t i, const double *ouv, AdTrackPoint *p);
void ad_trk_remember_3d(AdTracker *t, Marker *m, double u, double v, const double *ouv);

/* The cluster's prediction (u, v) ± s of marker i from its mates TRACKED
 * in out this frame (tracker_rigid.c); 0 when there is none, 2 when none
 * of its mates is and the next segment's markers predicted it. */
int ad_trk_rigid_predict(const AdTracker *t, size_t i, const AdTrackPoint *out, double *u,
                         double *v, double *s);

/* Stereo and rigid clusters (tracker_stereo_rigid.c): the mates' table
 * (after ad_tracker_set_clusters); after the outcome, each marker's 3D
 * point of this frame and the distances learnt from them; the prediction
 * (a TRACKED one whose point breaks its learnt distances made UNCERTAIN,
 * JUMP); the prediction of marker i from the other camera's ray through ouv and its mates'
 * distances (none seen in both views and joint set: its joint's sphere,
 * tracker_joint_centre.c): up to 2 places (uv: 2 × 2 px) ± s, the number returned. */
int ad_trk_stereo_mates(AdTracker *t);
void ad_trk_stereo_now(AdTracker *t, const double *other_uv, AdTrackPoint *out);
int ad_trk_stereo_predict(const AdTracker *t, size_t i, const double *ouv, int joint,
                          double *uv, double *s);
/* The learnt 3D distance of markers i and j (a mate of i): mean and
 * tolerance δ = max(3 %, 3 σ); 0 while unknown (tracker_stereo_rigid.c). */
int ad_trk_learnt_distance(const AdTracker *t, size_t i, size_t j, double *mean, double *tol);
/* The searching markers of cluster c found together through the other
 * camera's rays and their learnt distances (tracker_stereo_joint.c): each
 * one placed gets its prediction (qu, qv) ± qs and joint_now; the number
 * placed, 0 when not unique. */
int ad_trk_stereo_joint(AdTracker *t, int c, const AdImage8 *img, const double *other_uv,
                        const AdTrackPoint *out);
/* Its step 1: marker i's blobs here on the epipolar line of its position
 * ouv in the other view, within max_search_px of the line's point nearest
 * its prediction (qu, qv, else its filter's), of its size and contrast, no
 * other marker's, each triangulated with ouv (X, m, lab); the count, 0
 * when it has none, no ray, or more than AD_TRK_LINE_CAND. */
#define AD_TRK_LINE_CAND 6
typedef struct {
  size_t marker;
  int n;
  double uv[AD_TRK_LINE_CAND][2];
  AdVec3 X[AD_TRK_LINE_CAND];
} AdTrkLineCand;
int ad_trk_line_candidates(AdTracker *t, size_t i, const AdImage8 *img, const double *ouv,
                           const AdTrackPoint *out, AdTrkLineCand *mb);

/* The next segment in 3D (tracker_next3d.c): after ad_trk_stereo_now,
 * each marker seen in both views kept in the frame of its neighbouring
 * segments' markers seen in both views; the prediction (u, v) ± s of marker
 * i from them this frame, 0 when there is none. */
void ad_trk_next3d_record(AdTracker *t);
int ad_trk_next3d_predict(const AdTracker *t, size_t i, double *u, double *v, double *s);
/* The frame of cluster c's first three markers seen in both views: origin
 * o = Y_1, e_1 = (Y_2 − Y_1)/|·|, e_3 = e_1 × (Y_3 − Y_1)/|·|, e_2 = e_3 × e_1;
 * 0 when it has fewer, one is not seen or they are nearly in line
 * (tracker_joint_centre.c). */
int ad_trk_segment_frame(const AdTracker *t, int c, AdVec3 *o, AdVec3 e[3]);

/* The joint between cluster c and its neighbour c − 1 (side 0) or c + 1
 * (side 1) (tracker_joint_centre.c): learnt after every frame of a pair
 * (each camera's tracker, its markers seen in both views); its centre C now (m, lab:
 * from the neighbour seen in both views) and the distances r (m) of c's
 * first three markers from it, within tol (m); 0 while not known. */
void ad_trk_joint_learn(AdTracker *t);
int ad_trk_joint_centre(const AdTracker *t, int c, int side, AdVec3 *C, double r[3],
                        double tol[3]);
/* The same for marker i alone: its sphere |X − C| = r ± tol (m) about its
 * segment's joint on that side, 0 while its distance is not known. */
int ad_trk_joint_sphere(const AdTracker *t, size_t i, int side, AdVec3 *C, double *r,
                        double *tol);

/* Re-acquisition (tracker_reacquire.c): a marker that must stop stops
 * (STOPPED), or — with a cluster to predict it — goes dormant (SEARCHING);
 * after the outcome, each dormant marker's prediction is watched and the
 * marker re-locked on one blob that stays there. */
void ad_trk_stop(AdTracker *t, Marker *m, AdTrackPoint *p);
void ad_trk_reacquire(AdTracker *t, const AdImage8 *img, const double *other_uv,
                      AdTrackPoint *out);
/* Its stages (tracker_reacquire_predict.c, tracker_reacquire_pick.c): of
 * two places of the stereo prediction (uv: 2 × 2 px, ± s), the one with a
 * blob (1, moved to uv[0, 1]; 0 neither, -1 both); the one blob that may
 * be marker i's this frame at its prediction (qu, qv) ± qs (*pick; ≥ 0
 * when one, -1 none; t->det is overwritten). */
int ad_trk_one_place(AdTracker *t, const AdImage8 *img, double *uv, double s);
int ad_trk_pick_blob(AdTracker *t, size_t i, const AdImage8 *img, const double *ouv,
                     const AdTrackPoint *out, AdBlob *pick);
/* Marker i found again on blob b (its last blob before at relock_u, relock_v
 * gives its velocity): TRACKED, RELOCKED in p, followed from here. */
void ad_trk_relock(AdTracker *t, size_t i, const AdBlob *b, const double *ouv, AdTrackPoint *p);
/* After the re-acquisition: a marker re-locked on a contested pick
 * (tracker_reacquire_pick.c) stays UNCERTAIN (REACQUIRED) until it is lost
 * or seeded again; its filter follows the blob. */
void ad_trk_contest(AdTracker *t, AdTrackPoint *out);

/* Both cameras (tracker_pair_joint.c): after both have stepped a frame, a
 * segment searching in both views found by blob pairs on each other's
 * epipolar lines that meet its learnt 3D distances (and, for three
 * markers, the handedness learnt with them); re-locked in out[k] after
 * relock_frames frames of one such assignment. */
void ad_trk_pair_joint(AdTracker *const t[2], const AdImage8 *const img[2],
                       AdTrackPoint *const out[2]);

/* Its step 5 (tracker_pair_relock.c): marker i of camera t placed on blob
 * b (the other view's blob ob; ref: C's image here when placed on its
 * sphere about a joint centre, else NULL) this frame; re-locked in p
 * (1) after relock_frames steady frames, else 0. */
int ad_trk_pair_relock(AdTracker *t, size_t i, const AdBlob *b, const AdBlob *ob,
                       const double *ref, AdTrackPoint *p);

/* Its step 4 (tracker_pair_hand.c): the handedness of three points
 * against R (NAN when degenerate); for cluster c (its three markers idx,
 * camera 1's tracker t0), each reference R now (camera 1's centre, camera
 * 2's, a neighbour's centroid (the previous segment's, the next one's for
 * the first), the joint centres with the previous
 * and the next segment) and the sign learnt against it (±1, 0 while not
 * settled, also when R is not available now); the number settled. */
#define AD_TRK_N_REF 5
double ad_trk_handedness(AdVec3 X0, AdVec3 X1, AdVec3 X2, AdVec3 R);
int ad_trk_pair_hand(AdTracker *t0, int c, const size_t idx[3], AdVec3 R[AD_TRK_N_REF],
                     double sign[AD_TRK_N_REF]);
/* The two markers of a cluster whose handedness turned over (two labels
 * swapped in both views; tracker_pair_hand.c): their TRACKED positions
 * made UNCERTAIN, flag SHARED (CARRIED cleared). */
void ad_trk_hand_flip(AdTracker *const t[2], AdTrackPoint *const out[2]);

/* Both cameras (tracker_confirm.c): last, an UNCERTAIN position whose rays
 * meet the other camera's TRACKED one, whose segment keeps its learnt 3D
 * distances and whose blob no other marker is near made TRACKED (flag
 * CONFIRMED) in out[k] only; scratch: 2 n bytes. */
void ad_trk_confirm(AdTracker *const t[2], AdTrackPoint *const out[2], unsigned char *scratch);
/* A marker's 3D point X (m, lab) from its positions here and there (the
 * other camera's), 0 when the two rays' reprojection RMS exceeds max_px
 * (tracker_confirm.c). */
int ad_trk_meet(const AdTracker *t, const AdTrackPoint *here, const AdTrackPoint *there,
                double max_px, AdVec3 *X);
/* The two rays' reprojection RMS (px) of a marker seen here and there,
 * its 3D point in X; INFINITY when they cannot be triangulated. */
double ad_trk_ray_rms(const AdTracker *t, const AdTrackPoint *here, const AdTrackPoint *there,
                      AdVec3 *X);
#define CONFIRM_RAY_PX 0.5 /* px at 640 × 480: two rays meet (tracker_confirm.c, tracker_doubt.c) */

/* Both cameras (tracker_doubt.c): last, a TRACKED position whose blob the
 * other camera's ray of a cluster mate not placed here explains better
 * than its own (or, carried, as well; or, with no position of its own
 * there, meets, the segment's distances saying the mate's) made
 * UNCERTAIN (flag SHARED) in out[k] only; scratch: 2 n bytes. */
void ad_trk_doubt(AdTracker *const t[2], AdTrackPoint *const out[2], unsigned char *scratch);
/* 1 when the ray of marker i's position here (out[i]) meets the other
 * view's position of a cluster mate j with a reprojection RMS below bar
 * px: the mate's ball, not i's (tracker_doubt.c's doubts; tracker_lone.c's
 * test (a)). The mates asked: those the filter (AD_TRK_MATE_*, or-ed)
 * lets through and, with check, those for which check(t, i, j, X) holds
 * at the two rays' point X (m, lab). */
enum {
  AD_TRK_MATE_ANY = 0,
  AD_TRK_MATE_UNTRACKED_HERE = 1, /* not TRACKED here */
  AD_TRK_MATE_UNPLACED_HERE = 2,  /* no position here */
  AD_TRK_MATE_TRACKED_THERE = 4   /* TRACKED in the other view */
};
typedef int (*AdTrkMateCheck)(const AdTracker *t, size_t i, size_t j, AdVec3 X);
int ad_trk_mate_ray_within(const AdTracker *t, size_t i, const AdTrackPoint *out,
                           const AdTrackPoint *other, double bar, unsigned filter,
                           AdTrkMateCheck check);

/* Both cameras (tracker_carry.c): after the confirmation, a marker not
 * TRACKED in a view but TRACKED in the other, whose 3D point on that
 * view's ray meets every learnt distance of its segment (fixed mates
 * TRACKED in both views) in one way only and images on a blob here, made
 * TRACKED there (flag CARRIED) in out[k] only; scratch: 2 n bytes
 * (mark) and 4 n doubles (uv). */
void ad_trk_carry(AdTracker *const t[2], const AdImage8 *const img[2],
                  AdTrackPoint *const out[2], unsigned char *mark, double *uv);

/* Both cameras (tracker_lone.c): last, a marker found again while no
 * cluster mate was seen in either view stays UNCERTAIN (flag REACQUIRED)
 * in out[k] until the other camera's ray or its mates seen again in this
 * view confirm it; only the views k with have[k] (out[k] is this frame's);
 * scratch: 2 n bytes. ad_trk_is_lone: it is waiting so (its position is
 * not handed to the other camera). */
void ad_trk_lone(AdTracker *const t[2], AdTrackPoint *const out[2], const int have[2],
                 unsigned char *scratch);
int ad_trk_is_lone(const AdTracker *t, size_t i);

#endif
