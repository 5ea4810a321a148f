/* h264_keys.c — what kind of start an H.264 key packet is (media_private.h,
 * ad_h264_key_kind): an IDR (a clean start), a recovery point that decoding
 * may start at (a non-IDR picture whose slices are all intra, announced by
 * a recovery-point SEI with recovery_frame_cnt 0: x264's open-gop key
 * frames, camcorder and broadcast streams), or neither (a key flag on a
 * P-slice intra refresh, a recovery point that needs frames to converge).
 *
 * Where it sits: video_index.c asks it for every key packet while building
 * the index; video_decode.c then starts seeks at recovery points (ITU-T
 * H.264 §7.3.2.3 SEI, §D.2.8 recovery point semantics: pictures at and
 * after the recovery point in output order are correct when decoding
 * starts there). Only the first bytes of each NAL unit are read. */
#include "media_private.h"
#include "h264_bits.h"

#include <string.h>

/* slice_type of a slice NAL (after its header byte), −1 unreadable. */
static long slice_type(const uint8_t *p, int size)
{
  uint8_t buf[32];
  AdH264Bits r = {buf, ad_h264_unescape(p, size, buf, (int)sizeof buf), 0};
  if (ad_h264_read_ue(&r) < 0) /* first_mb_in_slice */
    return -1;
  return ad_h264_read_ue(&r);
}

/* 1 when an SEI NAL (after its header byte) holds a recovery point with
 * recovery_frame_cnt 0, 2 when it holds one with a larger count, else 0. */
static int sei_recovery(const uint8_t *p, int size)
{
  uint8_t buf[2048];
  int n = ad_h264_unescape(p, size, buf, (int)sizeof buf);
  for (int i = 0; i < n && buf[i] != 0x80;) { /* 0x80: rbsp trailing bits */
    long type = 0, len = 0;
    while (i < n && buf[i] == 0xff)
      type += 255, i++;
    if (i >= n)
      break;
    type += buf[i++];
    while (i < n && buf[i] == 0xff)
      len += 255, i++;
    if (i >= n)
      break;
    len += buf[i++];
    if (type == 6) {
      AdH264Bits r = {buf + i, n - i, 0};
      long cnt = ad_h264_read_ue(&r);
      return cnt == 0 ? 1 : 2;
    }
    i += (int)len;
  }
  return 0;
}

AdH264Key ad_h264_key_kind(const uint8_t *p, int size, int len_size)
{
  int slices = 0, intra = 1, recovery = 0;
  for (int i = 0; i < size;) {
    /* the next unit: [start, end) after its start code or length */
    int start, end;
    if (len_size == 0) {
      while (i + 2 < size && !(p[i] == 0 && p[i + 1] == 0 && p[i + 2] == 1))
        i++;
      if (i + 3 >= size)
        break;
      start = i + 3;
      end = start;
      while (end + 2 < size && !(p[end] == 0 && p[end + 1] == 0 && p[end + 2] <= 1))
        end++;
      if (end + 2 >= size)
        end = size;
      i = end;
    } else {
      if (i + len_size > size)
        break;
      long len = 0;
      for (int k = 0; k < len_size; k++)
        len = (len << 8) | p[i + k];
      start = i + len_size;
      if (len <= 0 || len > size - start)
        break;
      end = start + (int)len;
      i = end;
    }
    if (start >= end)
      continue;
    int type = p[start] & 0x1f;
    if (type == 5)
      return AD_H264_IDR;
    if (type == 1 || type == 2) {
      long st = slice_type(p + start + 1, end - start - 1);
      slices++;
      if (st < 0 || (st % 5 != 2 && st % 5 != 4)) /* I or SI */
        intra = 0;
    } else if (type == 6) {
      int r = sei_recovery(p + start + 1, end - start - 1);
      if (r)
        recovery = r;
    }
  }
  return slices > 0 && intra && recovery == 1 ? AD_H264_RECOVERY : AD_H264_UNCLEAN;
}
