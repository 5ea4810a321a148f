/* video_damage.c — what counts as damage while decoding (video_decode.c):
 * the decoder's failures that are expected after a seek to an H.264
 * recovery point (its leading pictures, the "mmco" complaints before the
 * next key packet), and the complaints libav logged about this video's
 * decoders since the last look (video_open.c counts them per video, across
 * frame threads). What is damage refuses the pictures that may depend on
 * it (video_decode.c's bad_pk). */
#include "media_private.h"

/* 1 for packet d when the last seek was to key packet seek_key and d is one
 * of its leading pictures (after it in decode order, shown before it). */
int ad_media_leading(const AdVideo *v, long d)
{
  return v->seek_key >= 0 && d > v->seek_key && v->pk[d].ts < v->pk[v->seek_key].ts;
}

/* The same after a seek to an H.264 recovery point: such leading pictures
 * are decoded (later pictures' reference lists count them), never shown. */
int ad_media_leading_after_recovery(const AdVideo *v, long d)
{
  return v->tolerate_to >= 0 && ad_media_leading(v, d);
}

/* 1 when the failure of packet d's decoding is the expected one after a
 * seek to a recovery point: a leading picture (it lacks the group before,
 * and is never shown), or, before the next key packet, a picture whose only
 * complaints (errors/mmco: the thread's counts before and after) were
 * memory-management commands naming pictures before the seek — the
 * pictures shown from the recovery point on do not refer to those (H.264
 * §D.2.8), and come out undamaged. */
int ad_media_expected_failure(const AdVideo *v, long d, unsigned long errors0,
                              unsigned long mmco0)
{
  if (ad_media_leading_after_recovery(v, d))
    return 1;
  if (v->tolerate_to < 0 || d >= v->tolerate_to)
    return 0;
  unsigned long errors, mmco;
  ad_media_log_counts(&errors, &mmco);
  return mmco > mmco0 && errors - errors0 == mmco - mmco0;
}

/* The complaints libav logged about this video since the last look (any
 * thread): 1 when they mean damage in packet d or before, d the last packet
 * sent (or read past). An H.264 recovery point's
 * first pictures draw "mmco" complaints and a frame num gap for the seek's
 * key packet; its leading pictures lack their references: those are
 * expected (single-threaded decoder there: logged while sending). */
int ad_media_new_complaints(AdVideo *v, long d)
{
  unsigned long e = atomic_load(&v->log_errors), m = atomic_load(&v->log_mmco),
                g = atomic_load(&v->log_gaps);
  unsigned long de = e - v->seen_errors, dm = m - v->seen_mmco, dg = g - v->seen_gaps;
  v->seen_errors = e;
  v->seen_mmco = m;
  v->seen_gaps = g;
  if (d >= 0 && ad_media_leading_after_recovery(v, d))
    return 0;
  if (d == v->seek_key || v->gaps_allowed)
    dg = 0;
  if (v->tolerate_to >= 0 && d < v->tolerate_to)
    de -= dm;
  return de > 0 || dg > 0;
}
