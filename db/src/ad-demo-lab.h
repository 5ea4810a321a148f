/* ad-demo-lab.h — private: the virtual-lab measurements of the demo store
 * and its videos. */
#ifndef AD_DEMO_LAB_H
#define AD_DEMO_LAB_H

#include "ad-db.h"

#include "armdyn/vlab_scene.h"
#include "armdyn/vlab_trial.h"

#define AD_DEMO_RATE_HZ 60.0
#define AD_DEMO_SECONDS 4.0
#define AD_DEMO_STATIC_FRAMES 150 /* 2.5 s: over AD_STATIC_MIN_S (analysis.h), no warning */
#define AD_DEMO_DELAY_FRAMES 7 /* camera 2 started this many frames after camera 1 */

/* The demo's recordings (ad-demo-video.c): takes 0 cube, 1 static,
 * 2 dynamic (AdVlabTake order), cameras 0 and 1. */
typedef struct {
  AdVlabCamera cams[2];
  AdVlabTrial *lab;           /* the subject and its lift trial (the truth) */
  gchar *dir;                 /* the videos' folder: <database file>-videos */
  gchar *path[3][2];          /* absolute paths of the videos */
  gchar *sha256[3][2];
  int offset[3][2];           /* video frame showing trial frame 0 (the cube's first) */
  long frames[3];             /* frames of each take's videos */
  int markers[3];             /* balls per frame: 26, 16, 9 */
  AdVlabBallTruth *truth[3];  /* 2 × frames × markers each, as ad_vlab_film gives it */
} AdDemoVideos;

/* Films and encodes the six videos beside db_path (a few seconds).
 * AD_DB_ERROR_IO naming the folder, or saying that no encoder exists. */
gboolean ad_demo_videos_make(AdDemoVideos *v, const char *db_path, GError **error);
void ad_demo_videos_clear(AdDemoVideos *v);
/* The truth of a ball in trial frame f of a take seen by a camera (NULL
 * outside the video). */
const AdVlabBallTruth *ad_demo_videos_truth(const AdDemoVideos *v, int take, int camera,
                                            int trial_frame, int marker);

/* Adds the two cameras (with their image size) and the static and dynamic
 * trials with their videos to `session_id`, inside the caller's
 * transaction; when `digitised`, also the cube calibrations (clicked on the
 * cube videos) and the trials' digitised points. */
gboolean ad_demo_add_measurements(AdDb *db, gint64 session_id, const AdDemoVideos *v,
                                  gboolean digitised, GError **error);

#endif
