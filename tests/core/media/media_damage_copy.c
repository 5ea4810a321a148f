/* media_damage_copy.c — a damaged copy of a video for the damage tests
 * (media_damage_copy.h): the file's video packets copied with libavformat
 * into the same container, one of them damaged. */
#include "media_damage_copy.h"

#include <libavformat/avformat.h>
#include <stdint.h>
#include <string.h>

/* Copies `in` to `out` (the same container), packet `target` of the video
 * stream (decode order) damaged by `d`; 0 on success. */
int md_damage_copy(const char *in, const char *out, long target, MdDamage d)
{
  AVFormatContext *ic = NULL, *oc = NULL;
  AVPacket *p = av_packet_alloc();
  int rc = avformat_open_input(&ic, in, NULL, NULL);
  if (rc >= 0)
    rc = avformat_find_stream_info(ic, NULL);
  int vs = rc >= 0 ? av_find_best_stream(ic, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0) : -1;
  if (vs >= 0)
    rc = avformat_alloc_output_context2(&oc, NULL, NULL, out);
  AVStream *os = NULL;
  if (vs >= 0 && rc >= 0 && (os = avformat_new_stream(oc, NULL))) {
    rc = avcodec_parameters_copy(os->codecpar, ic->streams[vs]->codecpar);
    os->codecpar->codec_tag = 0;
    os->time_base = ic->streams[vs]->time_base;
    if (rc >= 0)
      rc = avio_open(&oc->pb, out, AVIO_FLAG_WRITE);
    if (rc >= 0)
      rc = avformat_write_header(oc, NULL);
  } else {
    rc = -1;
  }
  long n = 0;
  int done = 0;
  while (rc >= 0 && av_read_frame(ic, p) >= 0) {
    if (p->stream_index != vs) {
      av_packet_unref(p);
      continue;
    }
    int keep = 1;
    if (n++ == target) {
      done = 1;
      int a = p->size / 2, len = p->size / 4 > 4 ? p->size / 4 : 4;
      if (d == MD_ZERO)
        memset(p->data + a, 0, (size_t)(a + len <= p->size ? len : p->size - a));
      else if (d == MD_FLIP)
        for (int i = 0; i < 3; i++)
          p->data[(p->size * (i + 2)) / 6] ^= (uint8_t)(0x11u << i);
      else if (d == MD_CUT)
        av_shrink_packet(p, p->size / 2);
      else
        keep = 0;
    }
    p->stream_index = 0;
    av_packet_rescale_ts(p, ic->streams[vs]->time_base, os->time_base);
    p->pos = -1;
    if (keep)
      rc = av_write_frame(oc, p);
    av_packet_unref(p);
  }
  if (rc >= 0)
    rc = av_write_trailer(oc);
  if (oc)
    avio_closep(&oc->pb);
  avformat_free_context(oc);
  avformat_close_input(&ic);
  av_packet_free(&p);
  return rc >= 0 && done ? 0 : -1;
}
