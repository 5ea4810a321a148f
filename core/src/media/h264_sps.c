/* h264_sps.c — whether an H.264 stream may skip frame numbers
 * (gaps_in_frame_num_value_allowed_flag of its sequence parameter set,
 * ITU-T H.264 §7.3.2.1.1, §7.4.3), read from the stream's extradata (avcC,
 * or Annex B units as MPEG-TS gives them).
 *
 * Where it sits: video_open.c asks it once; video_decode.c takes libav's
 * "frame num gap" note for a lost reference picture (damage) only where
 * the stream does not allow gaps — where it does, an encoder may skip
 * frame numbers on purpose and the pictures are right. */
#include "media_private.h"
#include "h264_bits.h"

#include <limits.h>

/* Skips a scaling_list() of `size` coefficients (§7.3.2.1.1.1); 0 on
 * success. */
static int skip_scaling_list(AdH264Bits *r, int size)
{
  long last = 8, next = 8;
  for (int j = 0; j < size; j++) {
    if (next != 0) {
      long delta = ad_h264_read_se(r);
      if (delta == LONG_MIN || delta < -128 || delta > 127)
        return -1;
      next = (last + delta + 256) % 256;
    }
    last = next == 0 ? last : next;
  }
  return 0;
}

/* The flag from an SPS NAL unit's payload (after its header byte): 1, 0,
 * or −1 when unreadable. */
static int sps_gaps(const uint8_t *p, int size)
{
  uint8_t buf[512];
  AdH264Bits r = {buf, ad_h264_unescape(p, size, buf, (int)sizeof buf), 0};
  if (r.n < 4)
    return -1;
  int profile = buf[0];
  r.bit = 24; /* profile_idc, constraint flags, level_idc */
  if (ad_h264_read_ue(&r) < 0) /* seq_parameter_set_id */
    return -1;
  static const int high[] = {100, 110, 122, 244, 44, 83, 86, 118, 128, 138, 139, 134, 135};
  int is_high = 0;
  for (size_t i = 0; i < sizeof high / sizeof high[0]; i++)
    is_high |= profile == high[i];
  if (is_high) {
    long chroma = ad_h264_read_ue(&r);
    if (chroma < 0 || chroma > 3)
      return -1;
    if (chroma == 3 && ad_h264_read_bit(&r) < 0) /* separate_colour_plane_flag */
      return -1;
    if (ad_h264_read_ue(&r) < 0 || ad_h264_read_ue(&r) < 0) /* bit depths */
      return -1;
    if (ad_h264_read_bit(&r) < 0) /* qpprime_y_zero_transform_bypass_flag */
      return -1;
    int matrix = ad_h264_read_bit(&r);
    if (matrix < 0)
      return -1;
    for (int i = 0; matrix && i < (chroma != 3 ? 8 : 12); i++) {
      int present = ad_h264_read_bit(&r);
      if (present < 0 || (present && skip_scaling_list(&r, i < 6 ? 16 : 64) != 0))
        return -1;
    }
  }
  if (ad_h264_read_ue(&r) < 0) /* log2_max_frame_num_minus4 */
    return -1;
  long poc_type = ad_h264_read_ue(&r);
  if (poc_type == 0) {
    if (ad_h264_read_ue(&r) < 0) /* log2_max_pic_order_cnt_lsb_minus4 */
      return -1;
  } else if (poc_type == 1) {
    if (ad_h264_read_bit(&r) < 0 || ad_h264_read_se(&r) == LONG_MIN ||
        ad_h264_read_se(&r) == LONG_MIN)
      return -1;
    long n = ad_h264_read_ue(&r); /* num_ref_frames_in_pic_order_cnt_cycle */
    if (n < 0 || n > 255)
      return -1;
    for (long i = 0; i < n; i++)
      if (ad_h264_read_se(&r) == LONG_MIN)
        return -1;
  } else if (poc_type != 2) {
    return -1;
  }
  if (ad_h264_read_ue(&r) < 0) /* max_num_ref_frames */
    return -1;
  return ad_h264_read_bit(&r);
}

int ad_h264_gaps_allowed(const uint8_t *e, int size)
{
  if (!e || size < 8)
    return -1;
  if (e[0] == 1) { /* avcC: version, profile, compat, level, length size, SPS count */
    int n_sps = e[5] & 0x1f;
    if (n_sps < 1)
      return -1;
    int len = (e[6] << 8) | e[7];
    if (len < 2 || 8 + len > size || (e[8] & 0x1f) != 7)
      return -1;
    return sps_gaps(e + 9, len - 1);
  }
  for (int i = 0; i + 3 < size; i++) { /* Annex B: the first SPS unit */
    if (e[i] != 0 || e[i + 1] != 0 || e[i + 2] != 1 || (e[i + 3] & 0x1f) != 7)
      continue;
    int end = i + 4;
    while (end + 2 < size && !(e[end] == 0 && e[end + 1] == 0 && e[end + 2] <= 1))
      end++;
    if (end + 2 >= size)
      end = size;
    return sps_gaps(e + i + 4, end - i - 4);
  }
  return -1;
}
