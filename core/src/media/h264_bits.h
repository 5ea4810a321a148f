/* h264_bits.h — reading H.264 syntax (ITU-T H.264 §7.2, §9.1): a NAL
 * unit's payload without its emulation-prevention bytes, bits and
 * Exp-Golomb codes. Shared by h264_keys.c (key packets) and h264_sps.c
 * (the sequence parameter set); never included outside core/src/media. */
#ifndef ARMDYN_H264_BITS_H
#define ARMDYN_H264_BITS_H

#include <limits.h>
#include <stdint.h>

/* A NAL unit's payload without its emulation-prevention bytes (00 00 03),
 * at most `cap` bytes; returns the length written. */
static inline int ad_h264_unescape(const uint8_t *p, int size, uint8_t *out, int cap)
{
  int n = 0, zeros = 0;
  for (int i = 0; i < size && n < cap; i++) {
    if (zeros >= 2 && p[i] == 3) {
      zeros = 0;
      continue;
    }
    zeros = p[i] == 0 ? zeros + 1 : 0;
    out[n++] = p[i];
  }
  return n;
}

typedef struct {
  const uint8_t *b;
  int n;    /* bytes */
  long bit; /* next bit */
} AdH264Bits;

static inline int ad_h264_read_bit(AdH264Bits *r)
{
  if (r->bit >= 8L * r->n)
    return -1;
  int v = (r->b[r->bit >> 3] >> (7 - (r->bit & 7))) & 1;
  r->bit++;
  return v;
}

/* Exp-Golomb ue(v) (§9.1); −1 when the bits run out or it is too long. */
static inline long ad_h264_read_ue(AdH264Bits *r)
{
  int zeros = 0, b;
  while ((b = ad_h264_read_bit(r)) == 0)
    if (++zeros > 30)
      return -1;
  if (b < 0)
    return -1;
  long v = 1;
  for (int i = 0; i < zeros; i++) {
    if ((b = ad_h264_read_bit(r)) < 0)
      return -1;
    v = (v << 1) | b;
  }
  return v - 1;
}

/* Exp-Golomb se(v) (§9.1.1); LONG_MIN when unreadable. */
static inline long ad_h264_read_se(AdH264Bits *r)
{
  long k = ad_h264_read_ue(r);
  if (k < 0)
    return LONG_MIN;
  return (k & 1) ? (k + 1) / 2 : -(k / 2);
}

#endif
