/* The kind of start an H.264 key packet is (h264_keys.c, ad_h264_key_kind),
 * on access units built bit by bit here from the syntax of ITU-T H.264
 * (§7.3.2.3 SEI, §D.1.8 recovery point, §7.3.3 slice header, §7.4.1
 * emulation prevention): an IDR; a recovery point (SEI recovery_frame_cnt 0
 * + I slices); no start (I slices without the SEI, the SEI with P slices —
 * intra refresh —, a count > 0, an I and a P slice); each in Annex B and
 * with 1-, 2- and 4-byte lengths; a slice header that needs emulation
 * prevention bytes. Then random and cut bytes in exact-size heap buffers:
 * any answer, never a read outside them (valgrind in the core suite). */
#include "ad_test.h"
#include "media_private.h"

#include <stdlib.h>
#include <string.h>

typedef struct {
  unsigned char b[64];
  int n, bit;
} Bits;

static void put(Bits *w, unsigned v, int count)
{
  for (int i = count - 1; i >= 0; i--) {
    if (w->bit == 0)
      w->b[w->n++] = 0;
    if ((v >> i) & 1)
      w->b[w->n - 1] |= (unsigned char)(0x80 >> w->bit);
    w->bit = (w->bit + 1) & 7;
  }
}

static void put_ue(Bits *w, unsigned long v)
{
  int len = 0;
  while ((v + 1) >> (len + 1))
    len++;
  put(w, 0, len);
  put(w, (unsigned)(v + 1), len + 1);
}

/* rbsp_trailing_bits */
static void trail(Bits *w)
{
  put(w, 1, 1);
  while (w->bit)
    put(w, 0, 1);
}

typedef struct {
  unsigned char b[512];
  int n;
} Unit;

/* A NAL unit from its header byte and RBSP, emulation prevention added. */
static Unit nal(unsigned char header, const Bits *rbsp)
{
  Unit u = {{header}, 1};
  int zeros = 0;
  for (int i = 0; i < rbsp->n; i++) {
    if (zeros >= 2 && rbsp->b[i] <= 3) {
      u.b[u.n++] = 3;
      zeros = 0;
    }
    u.b[u.n++] = rbsp->b[i];
    zeros = rbsp->b[i] == 0 ? zeros + 1 : 0;
  }
  return u;
}

static Unit slice(int idr, unsigned long first_mb, unsigned type)
{
  Bits w = {{0}, 0, 0};
  put_ue(&w, first_mb);
  put_ue(&w, type);
  put_ue(&w, 0); /* pic_parameter_set_id; the rest of the header is not read */
  put(&w, 0x5a, 8);
  trail(&w);
  return nal(idr ? 0x65 : 0x21, &w);
}

static Unit sei_recovery(unsigned long cnt)
{
  Bits p = {{0}, 0, 0};
  put_ue(&p, cnt);
  put(&p, 0, 4); /* exact_match, broken_link, changing_slice_group_idc */
  while (p.bit)
    put(&p, 0, 1);
  Bits w = {{0}, 0, 0};
  put(&w, 5, 8); /* a user_data_unregistered message first, as x264 writes */
  put(&w, 17, 8);
  for (int i = 0; i < 17; i++)
    put(&w, 0x20 + (unsigned)i, 8);
  put(&w, 6, 8); /* recovery point */
  put(&w, (unsigned)p.n, 8);
  for (int i = 0; i < p.n; i++)
    put(&w, p.b[i], 8);
  trail(&w);
  return nal(0x06, &w);
}

/* An access unit of `n` units: Annex B (len_size 0) or length-prefixed. */
static unsigned char *access_unit(const Unit *u, int n, int len_size, int *size)
{
  unsigned char *b = malloc(2048);
  int k = 0;
  for (int i = 0; i < n; i++) {
    if (len_size == 0) {
      b[k++] = 0, b[k++] = 0, b[k++] = 0, b[k++] = 1;
    } else {
      for (int j = len_size - 1; j >= 0; j--)
        b[k++] = (unsigned char)(u[i].n >> (8 * j));
    }
    memcpy(b + k, u[i].b, (size_t)u[i].n);
    k += u[i].n;
  }
  unsigned char *exact = malloc((size_t)k);
  memcpy(exact, b, (size_t)k);
  free(b);
  *size = k;
  return exact;
}

static void expect(const char *what, const Unit *u, int n, AdH264Key want)
{
  const int lens[] = {0, 1, 2, 4};
  for (int l = 0; l < 4; l++) {
    int size;
    unsigned char *au = access_unit(u, n, lens[l], &size);
    AdH264Key got = ad_h264_key_kind(au, size, lens[l]);
    AD_CHECK_MSG(got == want, "%s (length size %d): kind %d, %d expected", what, lens[l], got,
                 want);
    free(au);
  }
}

static void test_kinds(void)
{
  Unit sps = {{0x67, 0x64, 0x00, 0x1e, 0xac}, 5};
  Unit idr[] = {sps, sei_recovery(0), slice(1, 0, 7)};
  expect("IDR", idr, 3, AD_H264_IDR);
  Unit rp[] = {sei_recovery(0), slice(0, 0, 7), slice(0, 40, 2)};
  expect("recovery point, I slices (types 7 and 2)", rp, 3, AD_H264_RECOVERY);
  Unit si[] = {sei_recovery(0), slice(0, 0, 9)};
  expect("recovery point, an SI slice", si, 2, AD_H264_RECOVERY);
  Unit no_sei[] = {slice(0, 0, 7)};
  expect("I slice without the SEI", no_sei, 1, AD_H264_UNCLEAN);
  Unit refresh[] = {sei_recovery(0), slice(0, 0, 5)};
  expect("SEI with a P slice (intra refresh)", refresh, 2, AD_H264_UNCLEAN);
  Unit later[] = {sei_recovery(29), slice(0, 0, 7)};
  expect("SEI recovery_frame_cnt 29", later, 2, AD_H264_UNCLEAN);
  Unit mixed[] = {sei_recovery(0), slice(0, 0, 7), slice(0, 60, 0)};
  expect("an I and a P slice", mixed, 3, AD_H264_UNCLEAN);
  /* first_mb_in_slice with ≥ 23 leading zero bits: 00 00 03 0x; an I and
   * a P slice each (read with the 03 bytes kept, the types come out wrong) */
  const unsigned long firsts[] = {(1ul << 23) - 1, (1ul << 24) + 77, (1ul << 26) + 4097};
  for (int f = 0; f < 3; f++)
    for (unsigned type = 5; type <= 7; type += 2) {
      Unit esc[] = {sei_recovery(0), slice(0, firsts[f], type)};
      int has_ep = 0;
      for (int i = 0; i + 2 < esc[1].n; i++)
        has_ep |= esc[1].b[i] == 0 && esc[1].b[i + 1] == 0 && esc[1].b[i + 2] == 3;
      AD_CHECK_MSG(has_ep, "the slice was meant to need emulation prevention");
      expect(type == 7 ? "I slice header with emulation prevention"
                       : "P slice header with emulation prevention",
             esc, 2, type == 7 ? AD_H264_RECOVERY : AD_H264_UNCLEAN);
    }
  Unit none[] = {sps};
  expect("no slice at all", none, 1, AD_H264_UNCLEAN);
}

/* Random bytes, and the recovery-point unit cut at every length: any kind,
 * never a read past the buffer. */
static void test_garbage(void)
{
  unsigned s = 77;
  long answers[3] = {0, 0, 0};
  for (int size = 0; size < 300; size++) {
    for (int rep = 0; rep < 4; rep++) {
      unsigned char *b = malloc(size ? (size_t)size : 1);
      for (int i = 0; i < size; i++) {
        s = s * 1103515245u + 12345u;
        b[i] = (unsigned char)(s >> 16);
        if (rep == 1 && (s >> 8) % 5 == 0)
          b[i] = 0; /* start codes and zero runs */
      }
      AdH264Key k = ad_h264_key_kind(b, size, rep == 3 ? 4 : rep);
      answers[k]++;
      free(b);
    }
  }
  Unit rp[] = {sei_recovery(0), slice(0, 0, 7)};
  for (int l = 0; l <= 4; l += 4) {
    int size;
    unsigned char *au = access_unit(rp, 2, l, &size);
    for (int cut = 0; cut <= size; cut++) {
      unsigned char *b = malloc(cut ? (size_t)cut : 1);
      memcpy(b, au, (size_t)cut);
      answers[ad_h264_key_kind(b, cut, l)]++;
      free(b);
    }
    free(au);
  }
  printf("  random and cut units: %ld IDR, %ld recovery, %ld neither\n", answers[0], answers[1],
         answers[2]);
  AD_CHECK(answers[2] > 0);
}

int main(void)
{
  AD_TEST_RUN(test_kinds);
  AD_TEST_RUN(test_garbage);
  return ad_test_finish();
}
