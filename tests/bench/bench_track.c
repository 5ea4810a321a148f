/* bench_track.c — tracking speed (issue 11): frames per second of the
 * tracker (ad_tracker_step) following the arm's 9 dynamic markers on the
 * rendered scenes of tests/core/track/track_scene.h, at 640 × 480 and
 * 1920 × 1080, one camera and with the partner camera's help; and how
 * many clicks a technician would give on such a trial (each stopped
 * marker re-seeded at its next clean frame). Only ad_tracker_step is
 * timed, not the rendering. Goal: faster than real time
 * (60 frames per second). Not a test: it prints figures. */
#include <stdio.h>

#include "ad_test.h"
#include "core/track/track_eval_pair.h"

#include <string.h>

static void bench(const char *label, AdVlabResolution res, size_t n_frames)
{
  TsConfig c = ts_default_config();
  c.res = res;
  c.n_frames = n_frames;
  c.crossing = 0;
  c.occluded = 4;
  c.edge_px = res == AD_VLAB_HD ? 3.0 : 1.5;
  TsScene *s = ts_new(&c);
  if (!s)
    return;
  AdDltCamera dlt[2];
  for (int k = 0; k < 2; k++)
    ad_vlab_camera_dlt(&s->cam[k], &dlt[k]);
  AdImage8 *img = ad_image8_new(s->cam[0].width_px, s->cam[0].height_px, 0);
  AdTrackerOptions o = ad_tracker_options_for_frame(img->width, img->height);
  TeScore mono = te_run(s, 0, 0, &o, NULL, 0, img);
  TeScore st = te_run(s, 0, 0, &o, dlt, 0, img);
  TeScore rc = te_run(s, 0, 0, &o, NULL, 1, img);
  printf("%-10s 9 markers, %zu frames: %8.0f frames/s mono (%.3f ms/frame), %8.0f frames/s "
         "stereo; no-click share %.1f %% mono, %.1f %% stereo; %zu clicks (%.2f %% of "
         "marker-frames) give %.1f %%\n",
         label, n_frames, (double)mono.frames / mono.seconds,
         1e3 * mono.seconds / (double)mono.frames, (double)st.frames / st.seconds,
         100 * te_share(&mono), 100 * te_share(&st), rc.clicks,
         100.0 * (double)rc.clicks / (double)(9 * n_frames), 100 * te_share(&rc));
  te_print("  mono", &mono);
  te_print("  stereo", &st);
  /* Both cameras tracked together from their own images (no truth of the
   * other camera): camera 1 and camera 2. */
  AdImage8 *img2 = ad_image8_new(s->cam[1].width_px, s->cam[1].height_px, 0);
  AdImage8 *imgs[2] = {img, img2};
  TeScore pr[2];
  TeScore mono2 = te_run(s, 1, 0, &o, NULL, 0, img2);
  te_run_pair(pr, s, 0, &o, dlt, imgs);
  printf("  both cameras tracked together: %8.0f frame pairs/s; no-click share camera 1 %.1f %% "
         "(alone %.1f %%), camera 2 %.1f %% (alone %.1f %%)\n",
         (double)pr[0].frames / pr[0].seconds, 100 * te_share(&pr[0]), 100 * te_share(&mono),
         100 * te_share(&pr[1]), 100 * te_share(&mono2));
  te_print("  pair, camera 1", &pr[0]);
  te_print("  pair, camera 2", &pr[1]);
  ad_image8_free(img2);
  ad_image8_free(img);
  ts_free(s);
}

int main(void)
{
  bench("640x480", AD_VLAB_VGA, 240);
  bench("1920x1080", AD_VLAB_HD, 120);
  return 0;
}
