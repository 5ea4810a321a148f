/* cmd-track-pair.c — `armdyn-cli track` with both cameras' videos: the two
 * tracked together (ad_tracker_pair_step), each camera helped in every
 * frame by the other's positions of the same instant — the epipolar line,
 * the 3D prediction of a marker hidden in one view, the 3D re-acquisition
 * of a searching marker (track.h). cmd-track.c parses the options and
 * calls ad_cli_track_pair when --video, --seed and --out are each given
 * twice (camera 1, then camera 2) with --calib.
 *
 * Frames: --from/--to count camera 1's frames (default: all the frames
 * either video has); camera 2's frame of camera 1's frame n is n − offset (--offset d, as `sync` prints it: d > 0 when
 * camera 2 started later). The videos are decoded in blocks of 64 frames
 * (forwards within a block, which is then tracked in the run's direction),
 * so backwards costs no seek per frame. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/calib_io.h"
#include "armdyn/media.h"
#include "armdyn/points_io.h"
#include "armdyn/protocol.h"
#include "armdyn/track.h"

#define CMD "track"
#define BLOCK 64

typedef struct {
  AdVideo *video;
  AdTrack *seeds;
  AdTracker *tracker;
  AdImage8 *block[BLOCK];
  AdTrackPoint *pts;
  FILE *out;
  size_t n_tracked, n_rows;
} Cam;

static long name_index(char *const *names, size_t n, const char *name)
{
  for (size_t i = 0; i < n; i++)
    if (strcmp(names[i], name) == 0)
      return (long)i;
  return -1;
}

/* The markers of both seed files, in order of first appearance. */
static size_t collect_names(Cam cam[2], char **names, size_t max)
{
  size_t n = 0;
  for (int c = 0; c < 2; c++)
    for (size_t r = 0; r < cam[c].seeds->n && n < max; r++)
      if (name_index(names, n, cam[c].seeds->marker[r]) < 0)
        names[n++] = cam[c].seeds->marker[r];
  return n;
}

static int setup(Cam *cam, const AdDltCamera *self, const AdDltCamera *other, char **names,
                 size_t n, AdError *err)
{
  const AdVideoInfo *info = ad_video_info(cam->video);
  AdTrackerOptions o = ad_tracker_options_for_frame(info->width, info->height);
  AdProtocol p = ad_protocol_default();
  int *cluster = malloc(n * sizeof *cluster);
  cam->tracker = ad_tracker_new(n, &o);
  cam->pts = malloc(n * sizeof *cam->pts);
  if (!cluster || !cam->tracker || !cam->pts) {
    free(cluster);
    ad_error_set(err, AD_ERR_NOMEM, "Out of memory.");
    return 0;
  }
  ad_track_clusters_for_names(&p, (const char *const *)names, n, cluster);
  AdStatus st = ad_tracker_set_clusters(cam->tracker, cluster, err);
  free(cluster);
  if (st != AD_OK || ad_tracker_set_stereo(cam->tracker, self, other, err) != AD_OK)
    return 0;
  for (int b = 0; b < BLOCK; b++)
    if (!(cam->block[b] = ad_image8_new(info->width, info->height, 0))) {
      ad_error_set(err, AD_ERR_NOMEM, "Out of memory.");
      return 0;
    }
  return 1;
}

/* Camera c's frame f, its seeds, the step's rows. */
static void seed_frame(Cam *cam, char *const *names, size_t n, long f)
{
  for (size_t s = 0; s < cam->seeds->n; s++)
    if (cam->seeds->frame[s] == f)
      ad_tracker_seed(cam->tracker, (size_t)name_index(names, n, cam->seeds->marker[s]),
                      cam->seeds->uv[2 * s], cam->seeds->uv[2 * s + 1], NULL);
}

static void write_frame(Cam *cam, char *const *names, size_t n, long f)
{
  for (size_t m = 0; m < n; m++) {
    const AdTrackPoint *p = &cam->pts[m];
    if (p->state == AD_TRACK_LOST)
      continue;
    fprintf(cam->out, "%ld,%s,%.3f,%.3f,%s,%.3f\n", f, names[m], p->u_px, p->v_px,
            ad_track_state_name(p->state), p->quality);
    cam->n_rows++;
    cam->n_tracked += p->state == AD_TRACK_TRACKED;
  }
}

/* Tracks camera 1's frames lo … hi (camera 2's lo − offset …) in the run's direction. */
static int track_block(Cam cam[2], AdTrackerPair *pair, char *const *names, size_t n, long lo,
                       long hi, long offset, int backward, const char *const video[2],
                       AdError *err)
{
  for (int c = 0; c < 2; c++) {
    long last = ad_video_info(cam[c].video)->n_frames - 1;
    for (long f = lo; f <= hi; f++) {
      long vf = c == 0 ? f : f - offset; /* a frame only one video has: the other alone */
      if (vf >= 0 && vf <= last &&
          ad_video_read_grey(cam[c].video, vf, cam[c].block[f - lo], err) != AD_OK) {
        ad_cli_error(CMD, _("%s: frame %ld: %s"), video[c], vf, err->message);
        return 0;
      }
    }
  }
  for (long k = 0; k <= hi - lo; k++) {
    long f = backward ? hi - k : lo + k;
    const AdImage8 *img[2] = {NULL, NULL};
    long idx[2] = {f, f - offset};
    for (int c = 0; c < 2; c++)
      if (idx[c] >= 0 && idx[c] < ad_video_info(cam[c].video)->n_frames) {
        img[c] = cam[c].block[f - lo];
        seed_frame(&cam[c], names, n, idx[c]);
      }
    AdTrackPoint *out[2] = {cam[0].pts, cam[1].pts};
    if (ad_tracker_pair_step(pair, img, idx, out, err) != AD_OK) {
      ad_cli_error(CMD, _("frame %ld: %s"), f, err->message);
      return 0;
    }
    for (int c = 0; c < 2; c++)
      if (img[c])
        write_frame(&cam[c], names, n, idx[c]);
  }
  return 1;
}

int ad_cli_track_pair(const char *const video[2], const char *const seed[2],
                      const char *const out[2], const char *calib_path, long offset, long from,
                      long to, int backward)
{
  AdError err;
  ad_error_clear(&err);
  Cam cam[2];
  memset(cam, 0, sizeof cam);
  AdTrackerPair *pair = NULL;
  char *names[4096];
  size_t n = 0;
  int rc = 1;
  AdCalib calib;
  if (ad_calib_read(calib_path, &calib, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    return 1;
  }
  if (calib.n_cameras != 2) {
    ad_cli_error(CMD, _("%s: two videos need a calibration of two cameras (it has %zu)"),
                 calib_path, calib.n_cameras);
    return 2;
  }
  for (int c = 0; c < 2; c++)
    if (ad_track_read(seed[c], &cam[c].seeds, &err) != AD_OK ||
        ad_video_open(video[c], NULL, &cam[c].video, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      goto done;
    }
  /* By default both videos whole: camera 1's frames from the first to
   * the last that either camera has. */
  long last = ad_video_info(cam[0].video)->n_frames - 1;
  long last2 = ad_video_info(cam[1].video)->n_frames - 1 + offset;
  if (from < 0)
    from = offset < 0 ? offset : 0;
  else if (from > last) {
    ad_cli_error(CMD, _("%s: frames %ld … %ld are not within 0 … %ld"), video[0], from, to, last);
    rc = 2;
    goto done;
  }
  if (to < 0)
    to = last2 > last ? last2 : last;
  if (to > (last2 > last ? last2 : last) || from > to) {
    ad_cli_error(CMD, _("%s: frames %ld … %ld are not within 0 … %ld"), video[0], from, to, last);
    rc = 2;
    goto done;
  }
  n = collect_names(cam, names, sizeof names / sizeof *names);
  for (int c = 0; c < 2; c++)
    if (!setup(&cam[c], &calib.cameras[c], &calib.cameras[1 - c], names, n, &err)) {
      ad_cli_error(CMD, "%s", err.message);
      goto done;
    }
  if (!(pair = ad_tracker_pair_new(cam[0].tracker, cam[1].tracker))) {
    ad_cli_error(CMD, _("out of memory"));
    goto done;
  }
  for (int c = 0; c < 2; c++) {
    if (!(cam[c].out = fopen(out[c], "w"))) {
      ad_cli_error(CMD, _("%s: cannot be written"), out[c]);
      goto done;
    }
    fprintf(cam[c].out, "frame,marker,u,v,state,quality\n");
  }
  for (long k = 0; k <= (to - from) / BLOCK; k++) {
    long lo = backward ? to - (k + 1) * BLOCK + 1 : from + k * BLOCK;
    long hi = lo + BLOCK - 1;
    lo = lo < from ? from : lo, hi = hi > to ? to : hi;
    if (!track_block(cam, pair, names, n, lo, hi, offset, backward, video, &err))
      goto done;
  }
  for (int c = 0; c < 2; c++) {
    FILE *f = cam[c].out;
    cam[c].out = NULL;
    if (fclose(f) != 0) {
      ad_cli_error(CMD, _("%s: cannot be written"), out[c]);
      goto done;
    }
    /* TRANSLATORS: a summary after tracking; the numbers are marker-frames. */
    printf(_("%s: %zu tracked, %zu uncertain\n"), out[c], cam[c].n_tracked,
           cam[c].n_rows - cam[c].n_tracked);
  }
  rc = 0;
done:
  ad_tracker_pair_free(pair);
  for (int c = 0; c < 2; c++) {
    if (cam[c].out)
      fclose(cam[c].out);
    for (int b = 0; b < BLOCK; b++)
      ad_image8_free(cam[c].block[b]);
    free(cam[c].pts);
    ad_tracker_free(cam[c].tracker);
    ad_video_free(cam[c].video);
    ad_track_free(cam[c].seeds);
  }
  return rc;
}
