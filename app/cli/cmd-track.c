/* cmd-track.c — `armdyn-cli track`: automatic marker tracking in one
 * camera's video from seeded positions (track.h), forwards or backwards,
 * optionally helped by the partner camera's track through the calibration
 * (epipolar line, 3D prediction). Workflow step 5 (DESIGN §1); the output
 * T.csv is what `reconstruct --track` reads.
 *
 *   S.csv  marker,frame,u,v                   seeds (clicks), px
 *   T.csv  frame,marker,u,v,state,quality     state tracked | uncertain;
 *                                             lost frames have no row
 * Pixels: origin at the top-left corner, u right, v down, u = 0.5 the
 * centre of the first pixel column, in the full-resolution frame. */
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

static void usage(FILE *out)
{
  fprintf(out, "%s",
          _("usage: armdyn-cli track --video FILE --seed S.csv --out T.csv [--from N] [--to M]\n"
            "                        [--backward] [--calib calib.ini --camera K --other T2.csv]\n"
            "       armdyn-cli track --video V1 --video V2 --seed S1.csv --seed S2.csv\n"
            "                        --out T1.csv --out T2.csv --calib calib.ini [--offset D] …\n"
            "\n"
            "  --video FILE   the camera's video (or image sequence)\n"
            "  --seed FILE    marker,frame,u,v: where each marker starts (px, origin top-left)\n"
            "  --out FILE     frame,marker,u,v,state,quality; state tracked or uncertain,\n"
            "                 no row where a marker was lost\n"
            "  --from N       first frame (default 0)\n"
            "  --to M         last frame (default the video's last)\n"
            "  --backward     track from M down to N\n"
            "  --calib FILE   the calibration, with --camera K (this video's camera, from 1)\n"
            "  --other FILE   the partner camera's track: its epipolar lines guide the search\n"
            "  two --video, --seed and --out (camera 1, then camera 2) with --calib: both\n"
            "                 cameras tracked together, each helped by the other in every frame\n"
            "  --offset D     with two videos: camera 1's frame n is camera 2's frame n − D\n"
            "                 (the offset `sync` prints; default 0); --from, --to count\n"
            "                 camera 1's frames\n"));
}

typedef struct {
  long frame;
  size_t marker;
  double u, v, quality;
  AdTrackState state;
} Row;

static int cmp_row(const void *a, const void *b)
{
  const Row *x = a, *y = b;
  if (x->frame != y->frame)
    return x->frame < y->frame ? -1 : 1;
  return x->marker < y->marker ? -1 : x->marker > y->marker;
}

/* Index of name in names[0 … n), or -1. */
static long find_name(char *const *names, size_t n, const char *name)
{
  for (size_t i = 0; i < n; i++)
    if (strcmp(names[i], name) == 0)
      return (long)i;
  return -1;
}

static int parse_frame(const char *opt, const char *v, long *out)
{
  char *end = NULL;
  long x = strtol(v, &end, 10);
  if (!*v || *end || x < 0) {
    ad_cli_error(CMD, _("%s needs a frame number ≥ 0, not '%s'"), opt, v);
    return 0;
  }
  *out = x;
  return 1;
}

typedef struct {
  const char *video, *seed, *out, *calib, *other;
  const char *video2, *seed2, *out2; /* the second of two cameras */
  long from, to, camera, offset;
  int backward, from_set, to_set;
} Args;

/* Sets *first, or *second when *first is set; 0 when both are. */
static int set_once_or_twice(const char **first, const char **second, const char *v)
{
  if (!*first)
    *first = v;
  else if (!*second)
    *second = v;
  else
    return 0;
  return 1;
}

static int parse_args(Args *a, int argc, char **argv)
{
  memset(a, 0, sizeof *a);
  a->from = 0, a->to = -1, a->camera = 0;
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i], *v = NULL;
    if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) {
      usage(stdout);
      return -1;
    } else if (strcmp(o, "--backward") == 0) {
      a->backward = 1;
    } else if (strcmp(o, "--video") == 0 || strcmp(o, "--seed") == 0 || strcmp(o, "--out") == 0 ||
               strcmp(o, "--calib") == 0 || strcmp(o, "--other") == 0 ||
               strcmp(o, "--from") == 0 || strcmp(o, "--to") == 0 || strcmp(o, "--camera") == 0 ||
               strcmp(o, "--offset") == 0) {
      if (!(v = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
      int ok = 1;
      if (strcmp(o, "--video") == 0)
        ok = set_once_or_twice(&a->video, &a->video2, v);
      else if (strcmp(o, "--seed") == 0)
        ok = set_once_or_twice(&a->seed, &a->seed2, v);
      else if (strcmp(o, "--out") == 0)
        ok = set_once_or_twice(&a->out, &a->out2, v);
      else if (strcmp(o, "--offset") == 0) {
        char *end = NULL;
        a->offset = strtol(v, &end, 10);
        if (!*v || *end) {
          ad_cli_error(CMD, _("--offset needs a whole number of frames, not '%s'"), v);
          return 2;
        }
      } else if (strcmp(o, "--calib") == 0)
        a->calib = v;
      else if (strcmp(o, "--other") == 0)
        a->other = v;
      else if (strcmp(o, "--from") == 0 ? (a->from_set = 1, !parse_frame(o, v, &a->from))
               : strcmp(o, "--to") == 0 ? (a->to_set = 1, !parse_frame(o, v, &a->to))
                                        : !parse_frame(o, v, &a->camera) || a->camera < 1)
        return 2;
      if (!ok) {
        ad_cli_error(CMD, _("%s is given more than twice"), o);
        return 2;
      }
    } else {
      ad_cli_error(CMD, _("unknown option %s"), o);
      return 2;
    }
  }
  if (!a->video || !a->seed || !a->out) {
    ad_cli_error(CMD, _("--video, --seed and --out are required"));
    return 2;
  }
  if (a->video2 || a->seed2 || a->out2) {
    if (!(a->video2 && a->seed2 && a->out2 && a->calib) || a->other || a->camera) {
      ad_cli_error(CMD, _("two cameras need --video, --seed and --out twice each and --calib "
                          "(not --camera or --other)"));
      return 2;
    }
    return 0;
  }
  if ((a->calib || a->other || a->camera) && !(a->calib && a->other && a->camera)) {
    ad_cli_error(CMD, _("--calib, --camera and --other go together"));
    return 2;
  }
  return 0;
}

/* The partner camera's positions: n_frames × n_markers × 2, NaN where it
 * has none. */
static double *other_positions(const AdTrack *t, char *const *names, size_t n_markers,
                               long n_frames)
{
  double *uv = malloc((size_t)n_frames * n_markers * 2 * sizeof *uv);
  if (!uv)
    return NULL;
  for (size_t i = 0; i < (size_t)n_frames * n_markers * 2; i++)
    uv[i] = NAN;
  for (size_t r = 0; r < t->n; r++) {
    long m = find_name(names, n_markers, t->marker[r]);
    if (m < 0 || t->frame[r] >= n_frames)
      continue; /* markers not tracked here, frames beyond the video */
    double *p = &uv[((size_t)t->frame[r] * n_markers + (size_t)m) * 2];
    p[0] = t->uv[2 * r], p[1] = t->uv[2 * r + 1];
  }
  return uv;
}

/* The markers of one segment move rigidly together: the tracker
 * predicts an unresolved one from its mates (ad_tracker_set_clusters;
 * grouped by name as the digitiser does, ad_track_clusters_for_names). */
static int set_clusters(AdTracker *tracker, char *const *names, size_t n_markers)
{
  AdProtocol p = ad_protocol_default();
  int *cluster = malloc(n_markers * sizeof *cluster);
  if (!cluster)
    return 0;
  ad_track_clusters_for_names(&p, (const char *const *)names, n_markers, cluster);
  AdStatus st = ad_tracker_set_clusters(tracker, cluster, NULL);
  free(cluster);
  return st == AD_OK;
}

static int write_rows(const char *path, Row *rows, size_t n, char *const *names)
{
  FILE *f = fopen(path, "w");
  if (!f) {
    ad_cli_error(CMD, _("%s: cannot be written"), path);
    return 0;
  }
  qsort(rows, n, sizeof *rows, cmp_row);
  fprintf(f, "frame,marker,u,v,state,quality\n");
  for (size_t i = 0; i < n; i++)
    fprintf(f, "%ld,%s,%.3f,%.3f,%s,%.3f\n", rows[i].frame, names[rows[i].marker], rows[i].u,
            rows[i].v, ad_track_state_name(rows[i].state), rows[i].quality);
  if (fclose(f) != 0) {
    ad_cli_error(CMD, _("%s: cannot be written"), path);
    return 0;
  }
  return 1;
}

typedef struct {
  AdTracker *tracker;
  const AdTrack *seeds;
  char *const *names;
  size_t n_markers;
  const double *ouv;
  AdTrackPoint *pts;
  Row *rows;
  size_t n_rows;
} Run;

/* One frame: its seeds, the tracker's step, the rows. */
static AdStatus track_frame(void *user, long f, const AdImage8 *img, AdError *err)
{
  Run *r = user;
  for (size_t s = 0; s < r->seeds->n; s++)
    if (r->seeds->frame[s] == f)
      ad_tracker_seed(r->tracker, (size_t)find_name(r->names, r->n_markers, r->seeds->marker[s]),
                      r->seeds->uv[2 * s], r->seeds->uv[2 * s + 1], NULL);
  AdStatus st = ad_tracker_step(r->tracker, img, f,
                                r->ouv ? r->ouv + (size_t)f * r->n_markers * 2 : NULL, r->pts,
                                err);
  if (st != AD_OK)
    return st;
  for (size_t m = 0; m < r->n_markers; m++)
    if (r->pts[m].state != AD_TRACK_LOST)
      r->rows[r->n_rows++] = (Row){f, m, r->pts[m].u_px, r->pts[m].v_px, r->pts[m].quality,
                                   r->pts[m].state};
  return AD_OK;
}

int ad_cli_track(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  Args a;
  int rc = parse_args(&a, argc, argv);
  if (rc != 0)
    return rc < 0 ? 0 : rc;
  if (a.video2) {
    const char *video[2] = {a.video, a.video2}, *seed[2] = {a.seed, a.seed2};
    const char *out[2] = {a.out, a.out2};
    return ad_cli_track_pair(video, seed, out, a.calib, a.offset, a.from_set ? a.from : -1,
                             a.to_set ? a.to : -1, a.backward);
  }
  AdError err;
  ad_error_clear(&err);
  AdTrack *seeds = NULL, *other = NULL;
  AdVideo *video = NULL;
  AdTracker *tracker = NULL;
  AdImage8 *img = NULL;
  char **names = NULL;
  double *ouv = NULL;
  Row *rows = NULL;
  size_t n_markers = 0, n_rows = 0;
  rc = 1;
  if (ad_track_read(a.seed, &seeds, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  if (ad_video_open(a.video, NULL, &video, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    goto done;
  }
  const AdVideoInfo *info = ad_video_info(video);
  long last = info->n_frames - 1;
  if (a.to < 0)
    a.to = last;
  if (a.from > last || a.to > last || a.from > a.to) {
    ad_cli_error(CMD, _("%s: frames %ld … %ld are not within 0 … %ld"), a.video, a.from, a.to,
                 last);
    rc = 2;
    goto done;
  }
  names = calloc(seeds->n, sizeof *names);
  if (!names)
    goto done;
  for (size_t r = 0; r < seeds->n; r++) {
    if (seeds->frame[r] > last) {
      ad_cli_error(CMD, _("%s:%ld: frame %ld is beyond the video's last frame %ld"), a.seed,
                   seeds->lines[r], seeds->frame[r], last);
      goto done;
    }
    if (find_name(names, n_markers, seeds->marker[r]) < 0)
      names[n_markers++] = seeds->marker[r];
  }
  AdTrackerOptions o = ad_tracker_options_for_frame(info->width, info->height);
  tracker = ad_tracker_new(n_markers, &o);
  img = ad_image8_new(info->width, info->height, 0);
  rows = malloc(((size_t)(a.to - a.from) + 1) * n_markers * sizeof *rows);
  AdTrackPoint *pts = malloc(n_markers * sizeof *pts);
  if (!tracker || !img || !rows || !pts || !set_clusters(tracker, names, n_markers)) {
    free(pts);
    ad_cli_error(CMD, _("out of memory"));
    goto done;
  }
  if (a.calib) {
    AdCalib calib;
    if (ad_calib_read(a.calib, &calib, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      free(pts);
      goto done;
    }
    if (calib.n_cameras != 2 || a.camera > 2) {
      ad_cli_error(CMD, _("%s: --camera %ld needs a calibration of two cameras (it has %zu)"),
                   a.calib, a.camera, calib.n_cameras);
      free(pts);
      rc = 2;
      goto done;
    }
    size_t self = (size_t)a.camera - 1;
    if (ad_tracker_set_stereo(tracker, &calib.cameras[self], &calib.cameras[1 - self], &err) !=
            AD_OK ||
        ad_track_read(a.other, &other, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      free(pts);
      goto done;
    }
    if (!(ouv = other_positions(other, names, n_markers, info->n_frames))) {
      free(pts);
      goto done;
    }
  }
  Run run = {tracker, seeds, names, n_markers, ouv, pts, rows, 0};
  if (a.backward) {
    /* Group by group of pictures, each decoded once (not a seek per frame);
     * at most 64 frames kept. */
    if (ad_video_read_grey_backward(video, a.from, a.to, 64, track_frame, &run, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", err.message);
      free(pts);
      goto done;
    }
  } else {
    for (long f = a.from; f <= a.to; f++)
      if (ad_video_read_grey(video, f, img, &err) != AD_OK ||
          track_frame(&run, f, img, &err) != AD_OK) {
        ad_cli_error(CMD, _("%s: frame %ld: %s"), a.video, f, err.message);
        free(pts);
        goto done;
      }
  }
  n_rows = run.n_rows;
  free(pts);
  if (!write_rows(a.out, rows, n_rows, names))
    goto done;
  size_t n_tracked = 0;
  for (size_t i = 0; i < n_rows; i++)
    n_tracked += rows[i].state == AD_TRACK_TRACKED;
  /* TRANSLATORS: a summary after tracking; the numbers are marker-frames. */
  printf(_("%s: %zu markers over %ld frames: %zu tracked, %zu uncertain, %zu lost\n"), a.out,
         n_markers, a.to - a.from + 1, n_tracked, n_rows - n_tracked,
         (size_t)(a.to - a.from + 1) * n_markers - n_rows);
  rc = 0;
done:
  free(rows);
  free(ouv);
  free(names);
  ad_image8_free(img);
  ad_tracker_free(tracker);
  ad_video_free(video);
  ad_track_free(seeds);
  ad_track_free(other);
  return rc;
}
