/* nal_check.c — the byte structure of an H.264 or HEVC packet, checked
 * before it is sent to the decoder (video_decode.c).
 *
 * libav's H.264 and HEVC decoders report nothing when a packet's slice data
 * are overwritten: the entropy decoder reads the wrong bytes as other
 * symbols (zeros mostly as "skip": the picture before shown again) and the
 * picture comes out unflagged. A zero-filled block (a disk or memory card
 * sector lost and recovered as zeros, the commonest damage of a copied
 * file) breaks rules every valid stream keeps, checked here:
 *  - inside a NAL unit the bytes 00 00 00, 00 00 01 and 00 00 02 never occur
 *    (emulation prevention, H.264 §7.4.1, HEVC §7.4.2), and its last byte is
 *    not 00;
 *  - the forbidden_zero_bit of each NAL unit header is 0;
 *  - length-prefixed units (MP4, MKV: avcC / hvcC) fill the packet, but for
 *    zero padding after the last one.
 * Annex B packets (MPEG-TS, raw streams) split at start codes: a run of
 * zeros may only end in a start code (00 … 00 01), the escape 03 (after
 * exactly two zeros) or the end of the packet.
 * A few flipped bits inside slice data break none of these: such damage
 * stays undetected (README, "Video files"). */
#include "media_private.h"

/* 1 when the NAL unit p[0 … n−1] breaks the rules above. */
static int bad_unit(const uint8_t *p, long n)
{
  if (n < 1 || (p[0] & 0x80) || p[n - 1] == 0)
    return 1;
  for (long i = 2; i < n; i++)
    if (p[i - 2] == 0 && p[i - 1] == 0 && p[i] <= 2)
      return 1;
  return 0;
}

static int bad_annex_b(const uint8_t *p, long n)
{
  long i = 0;
  while (i < n) {
    if (p[i] != 0) {
      i++;
      continue;
    }
    long z = i;
    while (i < n && p[i] == 0)
      i++;
    long run = i - z;
    if (i == n || run < 2)
      continue; /* trailing zeros, or a single zero byte */
    if (p[i] == 1) { /* a start code: the unit header follows */
      if (i + 1 < n && (p[i + 1] & 0x80))
        return 1;
      i++;
      continue;
    }
    if (run == 2 && p[i] != 2)
      continue; /* the escape 00 00 03, or 00 00 04 … ff */
    return 1;
  }
  return 0;
}

/* 1 when p[i … n−1] are all zeros. */
static int zero_tail(const uint8_t *p, long i, long n)
{
  while (i < n && p[i] == 0)
    i++;
  return i == n;
}

static int bad_length_prefixed(const uint8_t *p, long n, int len_size)
{
  long i = 0;
  while (i < n) {
    /* zeros after the last whole unit: padding some muxers write, not a
     * unit (zeros over a unit's own bytes are caught inside it) */
    if (i > 0 && zero_tail(p, i, n))
      return 0;
    if (n - i < len_size)
      return 1;
    unsigned long len = 0;
    for (int b = 0; b < len_size; b++)
      len = (len << 8) | p[i + b];
    i += len_size;
    if (len == 0 || len > (unsigned long)(n - i) || bad_unit(p + i, (long)len))
      return 1;
    i += (long)len;
  }
  return 0;
}

int ad_media_nal_damaged(const AVCodecParameters *par, const uint8_t *p, int size)
{
  if (!p || size <= 0)
    return 0;
  int len_size = 0;
  if (par->codec_id == AV_CODEC_ID_H264) {
    if (par->extradata_size > 4 && par->extradata[0] == 1)
      len_size = (par->extradata[4] & 3) + 1;
  } else if (par->codec_id == AV_CODEC_ID_HEVC) {
    /* hvcC (as libav tells it from Annex B extradata: not a start code) */
    const uint8_t *e = par->extradata;
    if (par->extradata_size > 22 && (e[0] || e[1] || e[2] > 1))
      len_size = (e[21] & 3) + 1;
  } else {
    return 0;
  }
  if (len_size == 3)
    return 0; /* not a valid avcC / hvcC length size: leave it to the decoder */
  return len_size ? bad_length_prefixed(p, size, len_size) : bad_annex_b(p, size);
}
