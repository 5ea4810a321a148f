/* gaps_in_frame_num_value_allowed_flag from an H.264 SPS (h264_sps.c), on
 * sequence parameter sets written bit by bit from the syntax (ITU-T H.264
 * §7.3.2.1.1): baseline, high and high 4:4:4 profiles, scaling matrices
 * (lists with a zero "next scale" that ends them early), picture order
 * count types 0, 1 (with a cycle of offsets) and 2, the flag 0 and 1,
 * emulation-prevention bytes inserted where the bits make 00 00 0x; wrapped
 * as avcC and as Annex B. The truth is the flag written. Cut SPSs and
 * extradata without an SPS are unknown (−1), never a flag. */
#include "ad_test.h"
#include "media_private.h"

#include <stdint.h>
#include <string.h>

typedef struct {
  uint8_t b[256];
  int bit;
} Writer;

static void put_bit(Writer *w, int v)
{
  if (v)
    w->b[w->bit >> 3] |= (uint8_t)(0x80 >> (w->bit & 7));
  w->bit++;
}

static void put_bits(Writer *w, unsigned v, int n)
{
  for (int i = n - 1; i >= 0; i--)
    put_bit(w, (v >> i) & 1);
}

static void put_ue(Writer *w, unsigned v)
{
  unsigned x = v + 1;
  int len = 0;
  while ((x >> len) > 1)
    len++;
  put_bits(w, 0, len);
  put_bits(w, x, len + 1);
}

static void put_se(Writer *w, int v)
{
  put_ue(w, v > 0 ? (unsigned)(2 * v - 1) : (unsigned)(-2 * v));
}

typedef struct {
  int profile, chroma, matrix, poc_type, n_cycle, gaps;
} Sps;

/* The SPS payload (after the header byte), escaped, into out; its length. */
static int write_sps(const Sps *s, uint8_t *out)
{
  Writer w;
  memset(&w, 0, sizeof w);
  put_bits(&w, (unsigned)s->profile, 8);
  put_bits(&w, 0, 8);  /* constraint flags */
  put_bits(&w, 31, 8); /* level 3.1 */
  put_ue(&w, 0);       /* seq_parameter_set_id */
  if (s->profile >= 100) {
    put_ue(&w, (unsigned)s->chroma);
    if (s->chroma == 3)
      put_bit(&w, 0);
    put_ue(&w, 0);
    put_ue(&w, 0);
    put_bit(&w, 0);
    put_bit(&w, s->matrix);
    for (int i = 0; s->matrix && i < (s->chroma != 3 ? 8 : 12); i++) {
      int present = i % 3 != 1;
      put_bit(&w, present);
      int size = i < 6 ? 16 : 64;
      /* list i: deltas 5, −3, …; list 3 ends early with a zero next scale */
      int last = 8;
      for (int j = 0; present && j < size; j++) {
        int delta = i == 3 && j == 4 ? (256 - last) % 256 : (j % 2 ? -3 : 5);
        if (delta > 127)
          delta -= 256;
        put_se(&w, delta);
        int next = (last + delta + 256) % 256;
        if (next == 0)
          break;
        last = next;
      }
    }
  }
  put_ue(&w, 4); /* log2_max_frame_num_minus4 */
  put_ue(&w, (unsigned)s->poc_type);
  if (s->poc_type == 0) {
    put_ue(&w, 2);
  } else if (s->poc_type == 1) {
    put_bit(&w, 0);
    put_se(&w, -2);
    put_se(&w, 1);
    put_ue(&w, (unsigned)s->n_cycle);
    for (int i = 0; i < s->n_cycle; i++)
      put_se(&w, i - 3);
  }
  put_ue(&w, 3); /* max_num_ref_frames */
  put_bit(&w, s->gaps);
  put_ue(&w, 3); /* pic_width_in_mbs_minus1 … then zeros (00 00 00: escaped below) */
  put_ue(&w, 2);
  put_bit(&w, 1); /* frame_mbs_only_flag */
  put_bits(&w, 0, 20);
  put_bit(&w, 1); /* rbsp_stop_one_bit */
  int n = (w.bit + 7) / 8;
  int k = 0, zeros = 0;
  for (int i = 0; i < n; i++) {
    if (zeros >= 2 && w.b[i] <= 3) {
      out[k++] = 3;
      zeros = 0;
    }
    zeros = w.b[i] == 0 ? zeros + 1 : 0;
    out[k++] = w.b[i];
  }
  return k;
}

static void check_sps(const Sps *s)
{
  uint8_t sps[300], e[400];
  int n = write_sps(s, sps);
  /* avcC */
  uint8_t ex[] = {1, (uint8_t)s->profile, 0, 31, 0xff, 0xe1, (uint8_t)((n + 1) >> 8),
                  (uint8_t)(n + 1), 0x67};
  memcpy(e, ex, sizeof ex);
  memcpy(e + sizeof ex, sps, (size_t)n);
  int size = (int)sizeof ex + n;
  e[size++] = 1; /* one PPS follows */
  e[size++] = 0;
  e[size++] = 2;
  e[size++] = 0x68;
  e[size++] = 0xce;
  int got = ad_h264_gaps_allowed(e, size);
  AD_CHECK_MSG(got == s->gaps, "avcC profile %d chroma %d matrix %d poc %d: %d, wrote %d",
               s->profile, s->chroma, s->matrix, s->poc_type, got, s->gaps);
  /* the same SPS cut in the middle: unknown or the right flag, never the other */
  got = ad_h264_gaps_allowed(e, (int)sizeof ex + n / 2);
  AD_CHECK_MSG(got == -1, "avcC cut: %d", got);
  /* Annex B: an AUD, then the SPS, then a PPS */
  static const uint8_t aud[] = {0, 0, 0, 1, 0x09, 0xf0};
  memcpy(e, aud, sizeof aud);
  size = (int)sizeof aud;
  static const uint8_t sc[] = {0, 0, 0, 1, 0x67};
  memcpy(e + size, sc, sizeof sc);
  size += (int)sizeof sc;
  memcpy(e + size, sps, (size_t)n);
  size += n;
  static const uint8_t pps[] = {0, 0, 0, 1, 0x68, 0xce, 0x3c, 0x80};
  memcpy(e + size, pps, sizeof pps);
  size += (int)sizeof pps;
  got = ad_h264_gaps_allowed(e, size);
  AD_CHECK_MSG(got == s->gaps, "Annex B profile %d chroma %d matrix %d poc %d: %d, wrote %d",
               s->profile, s->chroma, s->matrix, s->poc_type, got, s->gaps);
}

static void test_sps_matrix(void)
{
  static const int profiles[][2] = {{66, 1}, {77, 1}, {100, 1}, {110, 0}, {244, 3}};
  long n = 0;
  for (size_t p = 0; p < sizeof profiles / sizeof profiles[0]; p++)
    for (int matrix = 0; matrix <= 1; matrix++)
      for (int poc = 0; poc <= 2; poc++)
        for (int gaps = 0; gaps <= 1; gaps++) {
          if (matrix && profiles[p][0] < 100)
            continue;
          Sps s = {profiles[p][0], profiles[p][1], matrix, poc, poc == 1 ? 5 : 0, gaps};
          check_sps(&s);
          n++;
        }
  printf("  %ld SPSs\n", n);
}

static void test_no_sps(void)
{
  static const uint8_t pps_only[] = {0, 0, 0, 1, 0x68, 0xce, 0x3c, 0x80};
  AD_CHECK(ad_h264_gaps_allowed(pps_only, (int)sizeof pps_only) == -1);
  static const uint8_t no_sps_avcc[] = {1, 100, 0, 31, 0xff, 0xe0, 0, 0, 0};
  AD_CHECK(ad_h264_gaps_allowed(no_sps_avcc, (int)sizeof no_sps_avcc) == -1);
  AD_CHECK(ad_h264_gaps_allowed(NULL, 0) == -1);
}

int main(void)
{
  AD_TEST_RUN(test_sps_matrix);
  AD_TEST_RUN(test_no_sps);
  return ad_test_finish();
}
