/* The byte rules of H.264 / HEVC packets (nal_check.c), on packets built by
 * hand from the syntax: NAL units with emulation-prevention bytes
 * (00 00 03), length-prefixed (avcC / hvcC, 1, 2 and 4-byte lengths) and
 * Annex B (start codes, leading and trailing zeros). The truth is the
 * standards' rules (H.264 §7.4.1, B.1; HEVC §7.4.2, B.2): 00 00 00/01/02
 * never inside a unit, a unit never ends in 00, forbidden_zero_bit 0,
 * lengths fill the packet (zero padding after the last unit allowed).
 * Every valid packet must pass (a false alarm refuses a good frame), every
 * broken one must be caught, and a run of three zeros written anywhere
 * inside a valid unit must be caught. */
#include "ad_test.h"
#include "media_private.h"

#include <stdint.h>
#include <string.h>

/* A slice-like unit: header byte(s), payload with an escape and 00 00 04. */
static const uint8_t h264_unit[] = {0x65, 0x88, 0x84, 0x00, 0x00, 0x03, 0x01, 0x10, 0x00,
                                    0x00, 0x04, 0x7f, 0x21, 0x00, 0x33, 0x80};
static const uint8_t hevc_unit[] = {0x26, 0x01, 0xaf, 0x00, 0x00, 0x03, 0x00, 0x42, 0x19,
                                    0x00, 0x00, 0x05, 0x11, 0x80};

static AVCodecParameters *params(enum AVCodecID id, int len_size)
{
  AVCodecParameters *p = avcodec_parameters_alloc();
  p->codec_id = id;
  if (len_size) {
    p->extradata = av_mallocz(32 + AV_INPUT_BUFFER_PADDING_SIZE);
    p->extradata_size = 32;
    p->extradata[0] = 1;
    if (id == AV_CODEC_ID_H264)
      p->extradata[4] = (uint8_t)(0xfc | (len_size - 1));
    else
      p->extradata[21] = (uint8_t)(0x0c | (len_size - 1));
  }
  return p;
}

/* Packet of the units (length-prefixed when len_size > 0) into buf. */
static int build(uint8_t *buf, int len_size, const uint8_t *const *u, const int *n, int count)
{
  int k = 0;
  for (int i = 0; i < count; i++) {
    if (len_size) {
      for (int b = len_size - 1; b >= 0; b--)
        buf[k++] = (uint8_t)((unsigned)n[i] >> (8 * b));
    } else {
      static const uint8_t sc[] = {0, 0, 0, 1};
      int s = i == 0 ? 4 : 3; /* a 4-byte start code first, then 3 */
      memcpy(buf + k, sc + 4 - s, (size_t)s);
      k += s;
    }
    memcpy(buf + k, u[i], (size_t)n[i]);
    k += n[i];
  }
  return k;
}

static int damaged(const AVCodecParameters *p, const uint8_t *b, int n)
{
  return ad_media_nal_damaged(p, b, n);
}

static void check_codec(enum AVCodecID id, const uint8_t *unit, int un, const char *name)
{
  const int sizes[] = {4, 2, 1, 0};
  for (int si = 0; si < 4; si++) {
    int ls = sizes[si];
    AVCodecParameters *p = params(id, ls);
    uint8_t buf[256], u2[64];
    const uint8_t *units[2] = {unit, unit};
    int lens[2] = {un, un};
    int n = build(buf, ls, units, lens, 2);
    AD_CHECK_MSG(!damaged(p, buf, n), "%s len %d: a valid packet refused", name, ls);
    if (ls == 0) { /* Annex B: trailing zeros after the last unit are allowed */
      uint8_t t[260];
      memcpy(t, buf, (size_t)n);
      memset(t + n, 0, 3);
      AD_CHECK_MSG(!damaged(p, t, n + 3), "%s Annex B: trailing zeros refused", name);
    }
    /* three zeros written at every place inside the second unit (Annex B:
     * not over its last byte — zeros ending a unit there read as trailing
     * zeros, allowed before a start code or the end: a cut unit, which
     * only the decoder can see; nor where the byte after is 01: a start
     * code, two units) */
    long missed = 0, tried = 0;
    for (int at = 0; at + 3 <= un - (ls == 0); at++) {
      if (ls == 0 && unit[at + 3] == 1)
        continue; /* Annex B: the zeros and that 01 make a start code */
      memcpy(u2, unit, (size_t)un);
      memset(u2 + at, 0, 3);
      const uint8_t *mu[2] = {unit, u2};
      uint8_t b2[256];
      int m = build(b2, ls, mu, lens, 2);
      tried++;
      missed += !damaged(p, b2, m);
    }
    AD_CHECK_MSG(missed == 0, "%s len %d: %ld of %ld zeroed runs missed", name, ls, missed,
                 tried);
    /* 00 00 01 and 00 00 02 inside the unit (length-prefixed only: in
     * Annex B 00 00 01 is a start code, the cut unit then ends in a byte
     * the next checks see) */
    for (int v = 1; v <= 2 && ls; v++) {
      memcpy(u2, unit, (size_t)un);
      u2[4] = 0;
      u2[5] = (uint8_t)v; /* 00 00 v at 3 */
      const uint8_t *mu[2] = {u2, unit};
      int m = build(buf, ls, mu, lens, 2);
      AD_CHECK_MSG(damaged(p, buf, m), "%s len %d: 00 00 %02x inside a unit passed", name, ls, v);
    }
    /* the forbidden bit */
    memcpy(u2, unit, (size_t)un);
    u2[0] |= 0x80;
    const uint8_t *fu[2] = {unit, u2};
    n = build(buf, ls, fu, lens, 2);
    AD_CHECK_MSG(damaged(p, buf, n), "%s len %d: forbidden_zero_bit set passed", name, ls);
    if (ls) {
      /* a unit ending in 00, a length past the packet, a cut length, 0 */
      memcpy(u2, unit, (size_t)un);
      u2[un - 1] = 0;
      const uint8_t *eu[1] = {u2};
      n = build(buf, ls, eu, lens, 1);
      AD_CHECK_MSG(damaged(p, buf, n), "%s len %d: a unit ending in 00 passed", name, ls);
      n = build(buf, ls, units, lens, 1);
      AD_CHECK_MSG(damaged(p, buf, n - 1), "%s len %d: a cut unit passed", name, ls);
      memset(buf + n, 0, (size_t)ls + 8);
      AD_CHECK_MSG(!damaged(p, buf, n + ls + 5), "%s len %d: zero padding after the units "
                   "refused", name, ls);
      if (ls > 1) { /* a length field cut by the packet's end */
        buf[n + ls - 2] = 0x01;
        AD_CHECK_MSG(damaged(p, buf, n + ls - 1), "%s len %d: a cut length field passed", name,
                     ls);
        buf[n + ls - 2] = 0;
      }
      buf[n + ls] = 0x65; /* a length of 0, then data */
      AD_CHECK_MSG(damaged(p, buf, n + ls + 2), "%s len %d: a unit of length 0 passed", name, ls);
      AD_CHECK_MSG(!damaged(p, buf, n), "%s len %d: one valid unit refused", name, ls);
      static const uint8_t zeros[8] = {0};
      AD_CHECK_MSG(damaged(p, zeros, 8), "%s len %d: a packet of zeros passed", name, ls);
    } else {
      /* Annex B: zeros ending in a byte other than 01 / 03; 00 00 00 03 */
      static const uint8_t bad1[] = {0, 0, 0, 1, 0x65, 0x88, 0, 0, 0, 0, 0x37, 0x80};
      static const uint8_t bad2[] = {0, 0, 0, 1, 0x65, 0x88, 0, 0, 0, 3, 0x37, 0x80};
      static const uint8_t bad3[] = {0, 0, 1, 0x65, 0x88, 0, 0, 2, 0x37, 0x80};
      static const uint8_t good[] = {0, 0, 1, 0x65, 0x88, 0, 0, 3, 0, 0, 4, 0x80, 0, 0, 0, 1,
                                     0x41, 0x9a, 0x80};
      AD_CHECK_MSG(damaged(p, bad1, (int)sizeof bad1), "%s Annex B: 00 00 00 00 37 passed",
                   name);
      AD_CHECK_MSG(damaged(p, bad2, (int)sizeof bad2), "%s Annex B: 00 00 00 03 passed", name);
      AD_CHECK_MSG(damaged(p, bad3, (int)sizeof bad3), "%s Annex B: 00 00 02 passed", name);
      AD_CHECK_MSG(!damaged(p, good, (int)sizeof good), "%s Annex B: a valid packet refused",
                   name);
    }
    avcodec_parameters_free(&p);
  }
}

static void test_nal_rules(void)
{
  check_codec(AV_CODEC_ID_H264, h264_unit, (int)sizeof h264_unit, "H.264");
  check_codec(AV_CODEC_ID_HEVC, hevc_unit, (int)sizeof hevc_unit, "HEVC");
}

static void test_other_codecs(void)
{
  /* MPEG-4 part 2 and MJPEG data are not NAL units: never judged here */
  AVCodecParameters *p = params(AV_CODEC_ID_MPEG4, 0);
  static const uint8_t z[] = {0, 0, 1, 0xb6, 0, 0, 0, 0, 0x80};
  AD_CHECK(!damaged(p, z, (int)sizeof z));
  p->codec_id = AV_CODEC_ID_MJPEG;
  AD_CHECK(!damaged(p, z, (int)sizeof z));
  p->codec_id = AV_CODEC_ID_H264;
  AD_CHECK(damaged(p, z, (int)sizeof z)); /* the same bytes as Annex B H.264 */
  AD_CHECK(!damaged(p, NULL, 0));
  avcodec_parameters_free(&p);
}

int main(void)
{
  AD_TEST_RUN(test_nal_rules);
  AD_TEST_RUN(test_other_codecs);
  return ad_test_finish();
}
