/* ad-demo-video.c — the demo store's videos (issue 11): the virtual lab's
 * subject and its 4 s "lift" trial filmed by the two default VGA cameras —
 * the calibration cube, the static and the dynamic trial — encoded into a
 * folder beside the database file, hashed for the store, with the truth of
 * every marker (which ones the arm hides; written beside each video as
 * <video>-truth.csv) so that the demo's digitised points agree with what
 * the videos show; and each camera's whole session in one file (cam1.mp4,
 * cam2.mp4: the three takes joined, as a camera left recording films them),
 * for a technician who starts a session from two recordings. See
 * ad-demo-lab.h.
 */
#include "ad-db-private.h"
#include "ad-demo-lab.h"
#include "ad-trial.h"

#include <errno.h>
#include <glib/gstdio.h>
#include <string.h>

#include "armdyn/protocol.h"
#include "armdyn/vlab_video.h"

static const char *const take_file[3] = {"cube", "static", "dynamic"};

void ad_demo_videos_clear(AdDemoVideos *v)
{
  for (int t = 0; t < 3; t++) {
    for (int c = 0; c < 2; c++) {
      g_free(v->path[t][c]);
      g_free(v->sha256[t][c]);
    }
    g_free(v->truth[t]);
  }
  g_free(v->dir);
  ad_vlab_trial_free(v->lab);
  memset(v, 0, sizeof *v);
}

/* The timeline of each take (vlab_film.h): short lead-ins, so that the demo
 * is quick to make, with the clap and camera 2's late start in them. */
static AdVlabFilmOptions film_options(int take)
{
  AdVlabFilmOptions o = ad_vlab_film_default_options();
  o.seed = 20261212;
  o.delay_frames = AD_DEMO_DELAY_FRAMES;
  o.lead_frames = take == AD_VLAB_TAKE_CUBE ? 16 : 20;
  o.clap_frame = take == AD_VLAB_TAKE_CUBE ? 8 : 10;
  o.tail_frames = take == AD_VLAB_TAKE_CUBE ? 0 : 5;
  o.cube_frames = 4;
  return o;
}

/* <video>-truth.csv beside the video (as `synth --video` writes it): where
 * each marker is in each frame and whether it is seen, to check a
 * tracking of the demo against. */
static gboolean write_truth(const AdDemoVideos *v, int t, int c, GError **error)
{
  AdProtocol p = ad_protocol_default();
  char ids[AD_VLAB_CUBE_POINTS][16];
  const char *names[AD_VLAB_CUBE_POINTS];
  for (int m = 0; m < v->markers[t]; m++) {
    g_snprintf(ids[m], sizeof ids[m], "%d", m + 1);
    names[m] = t == AD_VLAB_TAKE_CUBE     ? ids[m]
               : t == AD_VLAB_TAKE_STATIC ? p.name[m]
                                          : p.name[AD_MK_DYNAMIC + m];
  }
  gchar *base = g_strndup(v->path[t][c], strlen(v->path[t][c]) - 4); /* without ".mp4" */
  gchar *path = g_strconcat(base, "-truth.csv", NULL);
  AdError e;
  gboolean ok = ad_vlab_truth_write_csv(path, v->truth[t] + (size_t)c * (size_t)v->frames[t] *
                                                              (size_t)v->markers[t],
                                        v->frames[t], v->markers[t], names, &e) == AD_OK;
  if (!ok)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("The demo videos cannot be made: %s"),
                e.message);
  g_free(path);
  g_free(base);
  return ok;
}

/* One take's two videos, as a thread's work. */
typedef struct {
  AdDemoVideos *v;
  int take;
  AdVlabFilmOptions film;
  AdStatus st;
  AdError err;
} Job;

static gpointer film_job(gpointer data)
{
  Job *j = data;
  AdVlabVideoOptions vo = ad_vlab_video_default_options();
  const char *const paths[2] = {j->v->path[j->take][0], j->v->path[j->take][1]};
  j->st = ad_vlab_video_write(paths, (AdVlabTake)j->take, j->v->lab, j->v->cams, &j->film, &vo,
                              j->v->truth[j->take], &j->err);
  return NULL;
}

gboolean ad_demo_videos_make(AdDemoVideos *v, const char *db_path, GError **error)
{
  memset(v, 0, sizeof *v);
  AdError e;
  ad_error_clear(&e);
  for (int c = 0; c < 2; c++)
    ad_vlab_camera_default(&v->cams[c], c, AD_VLAB_VGA, 0);
  AdVlabSubject subj;
  ad_vlab_subject_default(&subj, ad_v3(0.3, 0.5, 0.9));
  AdMotion motion;
  size_t n = (size_t)(AD_DEMO_SECONDS * AD_DEMO_RATE_HZ);
  if (ad_motion_lift(&motion, subj.model.alpha, AD_DEMO_SECONDS, &e) != AD_OK ||
      ad_vlab_trial_new(&v->lab, &subj, &motion, AD_DEMO_RATE_HZ, n, AD_DEMO_STATIC_FRAMES, &e) !=
          AD_OK) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("demo material: %s"), e.message);
    return FALSE;
  }
  if (ad_vlab_video_codec() < 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("The demo videos cannot be made: this FFmpeg has no H.264, MPEG-4 or MJPEG "
                  "encoder."));
    ad_demo_videos_clear(v);
    return FALSE;
  }
  /* Absolute, so that the store's video paths hold wherever it is opened from. */
  gchar *abs = g_canonicalize_filename(db_path, NULL);
  v->dir = g_strconcat(abs, "-videos", NULL);
  g_free(abs);
  if (g_mkdir_with_parents(v->dir, 0777) != 0) {
    int code = errno;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("%s: cannot create the folder of the demo videos (%s)."), v->dir,
                g_strerror(code));
    ad_demo_videos_clear(v);
    return FALSE;
  }
  Job jobs[3];
  for (int t = 0; t < 3; t++) {
    AdVlabFilmOptions fo = film_options(t);
    v->frames[t] = ad_vlab_film_frames((AdVlabTake)t, v->lab, &fo);
    v->markers[t] = ad_vlab_film_markers((AdVlabTake)t);
    for (int c = 0; c < 2; c++) {
      gchar *name = g_strdup_printf("%s-cam%d.mp4", take_file[t], c + 1);
      v->path[t][c] = g_build_filename(v->dir, name, NULL);
      g_free(name);
      /* The video frame that shows trial frame 0 (the cube's first frame). */
      v->offset[t][c] = fo.lead_frames - (c ? fo.delay_frames : 0);
    }
    v->truth[t] = g_new(AdVlabBallTruth, 2 * (size_t)v->frames[t] * (size_t)v->markers[t]);
    jobs[t] = (Job){v, t, fo, AD_OK, {0}};
    ad_error_clear(&jobs[t].err);
  }
  /* The long dynamic take in a thread of its own, the cube and the static
   * take meanwhile: the two cores share the work. */
  GThread *th = g_thread_new("demo-video", film_job, &jobs[AD_VLAB_TAKE_DYNAMIC]);
  film_job(&jobs[AD_VLAB_TAKE_CUBE]);
  film_job(&jobs[AD_VLAB_TAKE_STATIC]);
  g_thread_join(th);
  for (int t = 0; t < 3; t++)
    if (jobs[t].st != AD_OK) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("The demo videos cannot be made: %s"),
                  jobs[t].err.message);
      ad_demo_videos_clear(v);
      return FALSE;
    }
  for (int t = 0; t < 3; t++)
    for (int c = 0; c < 2; c++)
      if (!(v->sha256[t][c] = ad_file_sha256(v->path[t][c], error)) ||
          !write_truth(v, t, c, error)) {
        ad_demo_videos_clear(v);
        return FALSE;
      }
  if (ad_vlab_video_join_sessions(v->dir, &e) != AD_OK) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("The demo videos cannot be made: %s"),
                e.message);
    ad_demo_videos_clear(v);
    return FALSE;
  }
  return TRUE;
}

const AdVlabBallTruth *ad_demo_videos_truth(const AdDemoVideos *v, int take, int camera,
                                            int trial_frame, int marker)
{
  long k = v->offset[take][camera] + trial_frame;
  if (k < 0 || k >= v->frames[take] || marker < 0 || marker >= v->markers[take])
    return NULL;
  return &v->truth[take][((size_t)camera * (size_t)v->frames[take] + (size_t)k) *
                             (size_t)v->markers[take] + (size_t)marker];
}
