/* session_video.c — each camera's whole session in one file (vlab_video.h):
 * the cube, static and dynamic takes of that camera joined end to end
 * (media.h's ad_video_join), as a camera left recording films them. */
#include "armdyn/vlab_video.h"

#include <stdio.h>

static const char *const take_file[3] = {"cube", "static", "dynamic"};

AdStatus ad_vlab_video_join_sessions(const char *dir, AdError *err)
{
  for (int c = 0; c < 2; c++) {
    char takes[3][4096], out[4096];
    const char *in[3];
    for (int t = 0; t < 3; t++) {
      snprintf(takes[t], sizeof takes[t], "%s/%s-cam%d.mp4", dir, take_file[t], c + 1);
      in[t] = takes[t];
    }
    snprintf(out, sizeof out, "%s/cam%d.mp4", dir, c + 1);
    AdStatus s = ad_video_join(in, 3, out, err);
    if (s != AD_OK)
      return s;
  }
  return AD_OK;
}
