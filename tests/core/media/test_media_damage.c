/* Damaged videos (media.h; video_decode.c): a frame is either the clean
 * file's picture or an error naming the file and the frame — never another
 * picture. Issue #11: "a frame that fails to decode in the middle of a file
 * is reported as such, never as a wrong frame".
 *
 * Files: 64 × 48, 60 frames carrying their index as the block code, made by
 * the ffmpeg program — x265 (closed and open GOP, B-frames; MP4, and MKV
 * with MD5 picture hashes), x264 (closed, open GOP, B-frames; MP4, MKV and
 * MPEG-TS: Annex B), MPEG-4 part 2 (B-frames, MP4) and MJPEG (AVI) — copied
 * packet by packet (libavformat, the same container) with one packet
 * damaged: bytes zeroed over its middle, a few bits flipped, cut to half its
 * size, or lost. The damaged packet is a key packet or a reference picture
 * in the middle of a group.
 *
 * Truth: the clean file read in order (every frame carries its own code).
 * Each damaged copy is read in order, in a random order and backwards
 * (ad_video_read_grey_backward: pictures through the decoder's callback,
 * compared in grey; it stops at the first refused frame); every frame
 * read as good must have the clean file's bytes (the same decoder: no
 * tolerance), every other read must fail naming the file and the frame.
 * Frames shown from the first key frame after the damaged packet on cannot
 * depend on it: read in order they must be good, so refusing everything
 * does not pass. Figures per codec and damage: good / damaged / wrong.
 * The known limit: a few flipped bits inside the slice data of a stream
 * with no checksum (H.264; HEVC without picture hash SEIs) decode to
 * another picture without a word from the decoder — counted, not failed;
 * the same flips in an HEVC stream with MD5 picture hashes must be caught;
 * and a lost MPEG-4 part 2 key packet (no picture numbers in that syntax).
 *
 * Argument "quick" (the core suite, core-media-damage): x265 and x264
 * closed GOP, all damages on the reference picture (under valgrind, with
 * ARMDYN_TRACK_QUICK set: read in order only); without it (the
 * benchmark bench-media-damage, tests/bench) the whole matrix. */
#include "ad_test.h"
#include "media_private.h"
#include "media_damage_copy.h"
#include "media_test_util.h"

#include <libavformat/avformat.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define W 64
#define H 48
#define N 60

static const char *const damage_name[MD_COUNT] = {"zeroed", "bits flipped", "cut", "lost"};

typedef struct {
  const char *name, *encoder, *args, *ext;
  int quick;      /* in the quick run */
  int flips_seen; /* 0: a few flipped bits in slice data pass unseen (no checksum in the
                     stream: H.264, HEVC without picture hashes) — counted, not failed */
  int loss_seen;  /* 0: a lost key packet passes unseen (MPEG-4 part 2: no picture
                     numbers; the P pictures after it decode on the group before) */
} Codec;

static const Codec codecs[] = {
    {"x265 closed GOP", "libx265",
     "-c:v libx265 -x265-params log-level=error:keyint=20:min-keyint=20:scenecut=0:bframes=3:"
     "open-gop=0",
     "mp4", 1, 0, 1},
    {"x265 open GOP", "libx265",
     "-c:v libx265 -x265-params log-level=error:keyint=20:min-keyint=20:scenecut=0:bframes=3:"
     "open-gop=1",
     "mp4", 0, 0, 1},
    {"x265 MD5 hashes", "libx265",
     "-c:v libx265 -x265-params log-level=error:keyint=20:min-keyint=20:scenecut=0:bframes=3:"
     "hash=1",
     "mkv", 0, 1, 1},
    {"x264 closed GOP", "libx264", "-c:v libx264 -g 20 -keyint_min 20 -sc_threshold 0 -bf 3",
     "mp4", 1, 0, 1},
    {"x264 open GOP", "libx264",
     "-c:v libx264 -g 20 -keyint_min 20 -sc_threshold 0 -bf 3 -x264-params open-gop=1", "mkv",
     0, 0, 1},
    {"x264 MPEG-TS", "libx264", "-c:v libx264 -g 20 -keyint_min 20 -sc_threshold 0 -bf 3",
     "ts", 0, 0, 1},
    {"mpeg4 B-frames", "mpeg4", "-c:v mpeg4 -g 20 -bf 2 -q:v 4", "mp4", 0, 1, 0},
    {"mjpeg", "mjpeg", "-c:v mjpeg -q:v 4", "avi", 0, 1, 1},
};

static int quick;
static int memcheck; /* ARMDYN_TRACK_QUICK set (scripts/test.sh's valgrind lane): in order only */

typedef struct {
  unsigned char *rgb[N]; /* the clean decode, frame by frame */
  unsigned char *grey[N];
  int key[N];            /* 1 for a key frame */
  long dec[N];           /* each frame's packet in decode order, −1 unknown */
} Clean;

/* The decode order of the packets of `path`: dec[frame] by pts rank. */
static int decode_order(const char *path, long *dec)
{
  AVFormatContext *ic = NULL;
  AVPacket *p = av_packet_alloc();
  int64_t pts[N + 8];
  long n = 0;
  int rc = avformat_open_input(&ic, path, NULL, NULL);
  if (rc >= 0)
    rc = avformat_find_stream_info(ic, NULL);
  int vs = rc >= 0 ? av_find_best_stream(ic, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0) : -1;
  if (vs >= 0 && ic->streams[vs]->codecpar->codec_id == AV_CODEC_ID_H264) {
    /* x264 allows no gaps in frame_num: its SPS, as avcC or Annex B, says so */
    const AVCodecParameters *par = ic->streams[vs]->codecpar;
    int gaps = ad_h264_gaps_allowed(par->extradata, par->extradata_size);
    AD_CHECK_MSG(gaps == 0, "%s: the SPS's gaps flag read as %d", path, gaps);
  }
  while (vs >= 0 && av_read_frame(ic, p) >= 0) {
    if (p->stream_index == vs && n < N + 8)
      pts[n++] = p->pts != AV_NOPTS_VALUE ? p->pts : p->dts;
    av_packet_unref(p);
  }
  avformat_close_input(&ic);
  av_packet_free(&p);
  if (n != N)
    return -1;
  for (long d = 0; d < n; d++) {
    long rank = 0;
    for (long j = 0; j < n; j++)
      rank += pts[j] < pts[d];
    dec[rank] = d;
  }
  return 0;
}

static int read_clean(const char *path, Clean *c)
{
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK) {
    AD_CHECK_MSG(0, "%s", err.message);
    return -1;
  }
  AD_CHECK_MSG(ad_video_info(v)->n_frames == N, "%s: %ld frames", path,
               ad_video_info(v)->n_frames);
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  long bad = 0;
  for (long i = 0; i < N; i++) {
    c->rgb[i] = malloc(3 * W * H);
    AdStatus s = ad_video_read_rgb(v, i, img, &err);
    AD_CHECK_MSG(s == AD_OK, "%s", err.message);
    bad += s != AD_OK || mt_read_rgb(img) != i;
    memcpy(c->rgb[i], img->pixels, 3 * W * H);
    c->key[i] = ad_video_frame_is_key(v, i);
  }
  AdImage8 *g = ad_image8_new(W, H, 0);
  for (long i = 0; i < N; i++) {
    c->grey[i] = malloc(W * H);
    AD_CHECK(ad_video_read_grey(v, i, g, &err) == AD_OK);
    memcpy(c->grey[i], g->pixels, W * H);
  }
  ad_image8_free(g);
  AD_CHECK_MSG(bad == 0, "%s: %ld frames not their own", path, bad);
  ad_image_rgb_free(img);
  ad_video_free(v);
  return decode_order(path, c->dec) == 0 && bad == 0 ? 0 : -1;
}

typedef struct {
  long good, damaged, wrong, must_fail_read, must_good_failed;
  int refused; /* the file was refused at open */
  int quiet;   /* do not print refused independent frames */
} Tally;

/* Reads frames order[0 … n−1] of `path` with one reader, against the clean
 * decode; frame `hit` is the damaged packet's, must_good[i] marks frames
 * that cannot depend on it. */
static void read_all(const char *path, const Clean *c, const long *order, long n, long hit,
                     const int *must_good, int lost, Tally *t)
{
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK) {
    /* refused whole (an AVI whose header counts the lost frame): no wrong
     * picture either, if the reason names the file */
    AD_CHECK_MSG(strstr(err.message, path) != NULL, "%s", err.message);
    t->refused = 1;
    t->damaged += n;
    return;
  }
  AD_CHECK_MSG(ad_video_info(v)->n_frames == N, "%s: %ld frames", path,
               ad_video_info(v)->n_frames);
  AdImageRGB *img = ad_image_rgb_new(W, H, 0);
  for (long k = 0; k < n && ad_video_info(v)->n_frames == N; k++) {
    long i = order[k];
    AdStatus s = ad_video_read_rgb(v, i, img, &err);
    if (s == AD_OK) {
      if (memcmp(img->pixels, c->rgb[i], 3 * W * H) == 0) {
        t->good++;
      } else {
        t->wrong++;
        if (t->wrong <= 3)
          fprintf(stderr, "  %s: frame %ld read as a picture other than the clean one "
                          "(its code: %ld)\n", path, i, mt_read_rgb(img));
      }
      t->must_fail_read += i == hit && lost;
    } else {
      t->damaged++;
      char want[64];
      snprintf(want, sizeof want, "frame %ld ", i);
      AD_CHECK_MSG(err.frame == i && strstr(err.message, path) && strstr(err.message, want),
                   "frame %ld: the error does not name the file and frame: %s", i,
                   err.message);
      t->must_good_failed += must_good[i];
      if (must_good[i] && t->must_good_failed <= 3 && !t->quiet)
        fprintf(stderr, "  %s: frame %ld cannot depend on the damage, but: %s\n", path, i,
                err.message);
    }
  }
  ad_image_rgb_free(img);
  ad_video_free(v);
}

typedef struct {
  const Clean *c;
  long given, wrong, expect;
} Back;

static AdStatus back_seen(void *user, long index, const AdImage8 *g, AdError *err)
{
  (void)err;
  Back *b = user;
  b->given++;
  b->wrong += index != b->expect || memcmp(g->pixels, b->c->grey[index], W * H) != 0;
  b->expect = index - 1;
  return AD_OK;
}

/* The backward reader (blocks decoded forwards, pictures handed out by the
 * decoder's callback) over the whole damaged file: every frame handed out
 * is the clean one, in order from the last; where it stops, the error
 * names the next frame; it gets at least down to key_after. Returns the
 * wrong frames. */
static long read_backward(const char *path, const Clean *c, long key_after)
{
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK)
    return 0; /* refused at open: read_all counted it */
  Back b = {c, 0, 0, N - 1};
  AdStatus s = ad_video_read_grey_backward(v, 0, N - 1, 64, back_seen, &b, &err);
  AD_CHECK_MSG(s == AD_OK || (err.frame == b.expect && strstr(err.message, path)),
               "%s backwards: stopped after frame %ld with: %s", path, b.expect + 1,
               err.message);
  AD_CHECK_MSG(b.expect < key_after, "%s backwards: stopped at frame %ld, before the key frame "
               "%ld after the damage", path, b.expect, key_after);
  ad_video_free(v);
  return b.wrong;
}

static long run_codec(const Codec *cd, const char *raw, long *total_wrong, long *unseen_wrong)
{
  char clean[600], name[64], cmd[2000];
  snprintf(name, sizeof name, "clean-%s.%s", cd->encoder, cd->ext);
  for (char *q = name; *q; q++)
    if (*q == ' ')
      *q = '-';
  mt_path(clean, sizeof clean, name);
  snprintf(cmd, sizeof cmd, "-f rawvideo -pix_fmt rgb24 -s %dx%d -r 30 -i %s %s -pix_fmt %s "
           "-an %s", W, H, raw, cd->args, strcmp(cd->encoder, "mjpeg") == 0 ? "yuvj420p" :
           "yuv420p", clean);
  if (mt_run_ffmpeg(cmd) != 0) {
    AD_CHECK_MSG(0, "%s: ffmpeg failed", cd->name);
    return 0;
  }
  Clean *c = calloc(1, sizeof *c);
  if (read_clean(clean, c) != 0) {
    for (long i = 0; i < N; i++) {
      free(c->rgb[i]);
      free(c->grey[i]);
    }
    free(c);
    return 0;
  }
  /* the damaged packets: the key packet shown at 20 (or the first key at
   * or after it), and the reference picture of the middle of that group
   * (MJPEG: every frame is a key; frames 20 and 30) */
  long key_frame = 20;
  while (key_frame < N && !c->key[key_frame])
    key_frame++;
  long ref_frame = key_frame + 8 < N ? key_frame + 8 : N - 1;
  /* a picture others refer to: for x264/x265 with B-frames the 4th frame
   * of a mini-group is a P; take the decode order's packet right after the
   * key's, the first forward reference */
  long targets[2] = {c->dec[key_frame], c->dec[key_frame] + 1};
  if (strcmp(cd->encoder, "mjpeg") == 0)
    targets[1] = c->dec[ref_frame];
  long n_files = 0;
  for (int ti = 0; ti < 2; ti++) {
    if (quick && ti == 0)
      continue;
    long target = targets[ti];
    long hit = -1;
    for (long i = 0; i < N; i++)
      if (c->dec[i] == target)
        hit = i;
    /* frames that cannot depend on packet `target`: decoded before the key
     * packet at or before it, or shown from the first key frame whose packet
     * comes after it */
    long key_before = 0, key_after = N;
    for (long i = 0; i < N; i++) {
      if (c->key[i] && c->dec[i] <= target && c->dec[i] >= key_before)
        key_before = c->dec[i];
      if (c->key[i] && c->dec[i] > target && i < key_after)
        key_after = i;
    }
    int must_good[N];
    for (long i = 0; i < N; i++)
      must_good[i] = i >= key_after;
    for (int d = 0; d < MD_COUNT; d++) {
      char dmg[600], dname[96];
      snprintf(dname, sizeof dname, "d%d-%d-%s", ti, d, name);
      mt_path(dmg, sizeof dmg, dname);
      if (md_damage_copy(clean, dmg, target, (MdDamage)d) != 0) {
        AD_CHECK_MSG(0, "%s: cannot write the damaged copy", dmg);
        continue;
      }
      n_files++;
      long order[N];
      for (long i = 0; i < N; i++)
        order[i] = i;
      Tally seq = {0, 0, 0, 0, 0, 0, 0}, rnd = {0, 0, 0, 0, 0, 0, 1};
      read_all(dmg, c, order, N, hit, must_good, d == MD_LOSE, &seq);
      mt_shuffle(order, N, (unsigned)(7 + d + 4 * ti));
      long back_wrong = 0;
      if (!memcheck) {
        read_all(dmg, c, order, N, hit, must_good, d == MD_LOSE, &rnd);
        back_wrong = read_backward(dmg, c, key_after);
      }
      int unseen = (d == MD_FLIP && !cd->flips_seen) || (d == MD_LOSE && !cd->loss_seen);
      printf("  %-16s %-9s packet %2ld (frame %2ld), %-12s: in order %2ld good %2ld damaged "
             "%2ld wrong; random %2ld / %2ld / %2ld%s\n", cd->name, ti ? "reference" : "key",
             target, hit, damage_name[d], seq.good, seq.damaged, seq.wrong, rnd.good,
             rnd.damaged, rnd.wrong, seq.refused ? " (refused at open)" :
             unseen && seq.wrong + rnd.wrong ? " (known limit)" : "");
      if (unseen)
        *unseen_wrong += seq.wrong + rnd.wrong + back_wrong;
      else
        AD_CHECK_MSG(seq.wrong == 0 && rnd.wrong == 0 && back_wrong == 0,
                     "%s, %s packet %ld %s: %ld + %ld wrong pictures, %ld backwards", cd->name,
                     ti ? "reference" : "key", target, damage_name[d], seq.wrong, rnd.wrong,
                     back_wrong);
      /* in order only: a random read that goes on from a damaged group into
       * the next may refuse a frame there (x264 open GOP, key lost: 1 of 60) */
      AD_CHECK_MSG(seq.must_good_failed == 0,
                   "%s, %s %s: %ld frames independent of the damage refused", cd->name,
                   ti ? "reference" : "key", damage_name[d], seq.must_good_failed);
      AD_CHECK_MSG(seq.must_fail_read == 0 && rnd.must_fail_read == 0,
                   "%s: the lost frame %ld was read", cd->name, hit);
      if (!unseen)
        *total_wrong += seq.wrong + rnd.wrong + back_wrong;
    }
  }
  for (long i = 0; i < N; i++) {
    free(c->rgb[i]);
    free(c->grey[i]);
  }
  free(c);
  return n_files;
}

static void test_damage_matrix(void)
{
  if (!mt_ffmpeg()) {
    printf("SKIP: no ffmpeg program\n");
    return;
  }
  char raw[600];
  AD_CHECK(mt_write_raw(mt_path(raw, sizeof raw, "dmg.rgb"), W, H, N, 0) == 0);
  long files = 0, wrong = 0, unseen = 0;
  for (size_t k = 0; k < sizeof codecs / sizeof codecs[0]; k++) {
    if (quick && !codecs[k].quick)
      continue;
    if (!mt_have_encoder(codecs[k].encoder)) {
      printf("  (no %s: %s skipped)\n", codecs[k].encoder, codecs[k].name);
      continue;
    }
    files += run_codec(&codecs[k], raw, &wrong, &unseen);
  }
  printf("  %ld damaged files, %ld wrong pictures; %ld more in the known limits (bits flipped "
         "in slice data without checksums, an MPEG-4 key packet lost)\n", files, wrong, unseen);
  AD_CHECK(files > 0);
}

int main(int argc, char **argv)
{
  quick = argc > 1 && strcmp(argv[1], "quick") == 0;
  memcheck = quick && getenv("ARMDYN_TRACK_QUICK") != NULL;
  AD_TEST_RUN(test_damage_matrix);
  mt_cleanup();
  return ad_test_finish();
}
