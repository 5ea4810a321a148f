/* Conformance matrix (issue 11, "videos from other encoders and phones"):
 * files ArmDyn's writer never makes, encoded at test time by the ffmpeg
 * program from raw RGB frames that carry their own index as the block code
 * of media_test_util.h — HEVC 8/10-bit, VP8/VP9, AV1 (three encoders),
 * ProRes, DNxHR, FFV1, HuffYUV, Ut Video, CineForm, QuickTime RLE,
 * full-range MJPEG 4:2:2, H.264 4:2:2 / 4:4:4 / 10-bit / open GOP / 16
 * B-frames with a pyramid / periodic intra refresh / interlaced in MPEG-TS, MPEG-2 in MPEG-PS,
 * Xvid and H.264 with B-frames in AVI, WMV in ASF, Theora in Ogg, odd frame
 * sizes, DV (PAL, interlaced) in DV and AVI, HEVC with open GOPs in MPEG-TS,
 * a phone-like MOV (rotation tag 90° / 270°, AAC, an edit list), variable
 * frame rate, a second (smaller) video stream, a cover picture, a timecode
 * (data), subtitle or audio stream before the video. A case whose encoder this
 * ffmpeg lacks is skipped with a message.
 *
 * For each file: the metadata (frames, rate, size, rotation, variable
 * rate, codec) is what ffmpeg was told; frame 0's colours are the painted
 * ones (mean difference of a few levels: a wrong range or matrix is 10+);
 * every frame read forwards, backwards and at random decodes to its own
 * index; the frame cache gives the reader's pixels byte for byte; the
 * intra proxy equals the source byte for byte and its reduced companion
 * (half size) carries the same index frame by frame. Suite `slow`
 * (core-media-matrix); given a file's name, only that case (the
 * core-media-other-* tests of the core suite: one file per fix it led to). */
#include "ad_test.h"
#include "media_private.h"
#include "media_test_util.h"

#include <stdlib.h>

#define N 40
#define RATE 25.0

typedef struct {
  const char *name;      /* output file */
  const char *encoders;  /* encoders it needs, space separated */
  const char *pre;       /* a first ffmpeg step making @TMP@, or NULL */
  const char *args;      /* the ffmpeg step making @OUT@ */
  int w, h;              /* frame size (0: 160 × 120) */
  const char *codec;     /* AdVideoInfo.codec */
  long frames, offset;   /* frames expected (0: N); code of frame 0 */
  int rotation, vfr;     /* rotation: the `rotate` tag given to ffmpeg */
  double max_diff;       /* frame 0 against the painted frame, mean levels (0: 6) */
} Case;

/* @RAW@ the coded frames (w × h, 25 Hz), @RAW2@ 80 × 60 frames coded from
 * 2000, @SINE@ 2 s of a 440 Hz tone, @SRT@ a subtitle file, @PNG@ a still,
 * @TMP@ an intermediate file, @OUT@ the file checked. */
#define X264 "-c:v libx264 -preset veryfast -crf 16"
static const Case cases[] = {
  /* HEVC: x265's default open GOP (CRA with leading pictures) */
  {"hevc8.mp4", "libx265", NULL,
   "@RAW@ -c:v libx265 -preset ultrafast -x265-params bframes=4:keyint=12:log-level=0 "
   "-pix_fmt yuv420p -tag:v hvc1 @OUT@", 0, 0, "hevc", 0, 0, 0, 0, 0},
  {"hevc10.mkv", "libx265", NULL,
   "@RAW@ -c:v libx265 -preset ultrafast -x265-params bframes=3:keyint=10:log-level=0 "
   "-pix_fmt yuv420p10le @OUT@", 0, 0, "hevc", 0, 0, 0, 0, 0},
  {"hevc10-422.mov", "libx265", NULL,
   "@RAW@ -c:v libx265 -preset ultrafast -x265-params keyint=12:log-level=0 "
   "-pix_fmt yuv422p10le -tag:v hvc1 @OUT@", 0, 0, "hevc", 0, 0, 0, 0, 0},
  {"vp9.webm", "libvpx-vp9", NULL,
   "@RAW@ -c:v libvpx-vp9 -deadline good -cpu-used 8 -g 12 -auto-alt-ref 1 "
   "-lag-in-frames 10 -b:v 600k @OUT@", 0, 0, "vp9", 0, 0, 0, 0, 0},
  {"vp9-10bit.webm", "libvpx-vp9", NULL,
   "@RAW@ -c:v libvpx-vp9 -deadline good -cpu-used 8 -g 12 -pix_fmt yuv420p10le "
   "-profile:v 2 -b:v 600k @OUT@", 0, 0, "vp9", 0, 0, 0, 0, 0},
  {"vp8.webm", "libvpx", NULL,
   "@RAW@ -c:v libvpx -deadline good -cpu-used 8 -g 12 -auto-alt-ref 1 -b:v 600k @OUT@",
   0, 0, "vp8", 0, 0, 0, 0, 0},
  {"av1-aom.mkv", "libaom-av1", NULL,
   "@RAW@ -c:v libaom-av1 -cpu-used 8 -row-mt 1 -g 12 -lag-in-frames 12 -crf 20 @OUT@",
   0, 0, "av1", 0, 0, 0, 0, 0},
  {"av1-svt.mp4", "libsvtav1", NULL,
   "@RAW@ -c:v libsvtav1 -preset 12 -g 12 -crf 25 @OUT@", 0, 0, "av1", 0, 0, 0, 0, 0},
  {"av1-rav1e.mkv", "librav1e", NULL,
   "@RAW@ -c:v librav1e -speed 10 -g 12 -qp 60 @OUT@", 0, 0, "av1", 0, 0, 0, 0, 0},
  {"prores-hq.mov", "prores_ks", NULL,
   "@RAW@ -c:v prores_ks -profile:v 3 @OUT@", 0, 0, "prores", 0, 0, 0, 0, 0},
  {"prores-4444.mov", "prores_ks", NULL,
   "@RAW@ -c:v prores_ks -profile:v 4 -pix_fmt yuva444p10le @OUT@", 0, 0, "prores", 0, 0, 0,
   0, 0},
  {"dnxhr.mov", "dnxhd", NULL,
   "@RAW@ -c:v dnxhd -profile:v dnxhr_sq -pix_fmt yuv422p @OUT@", 256, 128, "dnxhd", 0, 0, 0,
   0, 0},
  {"dnxhr-444.mxf", "dnxhd", NULL,
   "@RAW@ -c:v dnxhd -profile:v dnxhr_444 -pix_fmt yuv444p10le @OUT@", 256, 128, "dnxhd", 0,
   0, 0, 0, 0},
  {"ffv1.mkv", "ffv1", NULL, "@RAW@ -c:v ffv1 -level 3 -slices 4 -pix_fmt yuv420p @OUT@", 0, 0,
   "ffv1", 0, 0, 0, 0, 0},
  {"ffv1-rgb.mkv", "ffv1", NULL, "@RAW@ -c:v ffv1 -level 3 -pix_fmt bgr0 @OUT@", 0, 0, "ffv1",
   0, 0, 0, 0, 0},
  {"huffyuv.avi", "huffyuv", NULL, "@RAW@ -c:v huffyuv -pix_fmt yuv422p @OUT@", 0, 0,
   "huffyuv", 0, 0, 0, 0, 0},
  {"utvideo.avi", "utvideo", NULL, "@RAW@ -c:v utvideo -pix_fmt gbrp @OUT@", 0, 0, "utvideo",
   0, 0, 0, 0, 0},
  {"cfhd.mov", "cfhd", NULL, "@RAW@ -c:v cfhd -pix_fmt yuv422p10le @OUT@", 0, 0, "cfhd", 0, 0,
   0, 0, 0},
  {"qtrle.mov", "qtrle", NULL, "@RAW@ -c:v qtrle @OUT@", 0, 0, "qtrle", 0, 0, 0, 0, 0},
  {"mjpeg-j422.avi", "mjpeg", NULL,
   "@RAW@ -c:v mjpeg -pix_fmt yuvj422p -q:v 2 @OUT@", 0, 0, "mjpeg", 0, 0, 0, 0, 0},
  {"mjpeg-j422.mov", "mjpeg", NULL,
   "@RAW@ -c:v mjpeg -pix_fmt yuvj422p -q:v 2 @OUT@", 0, 0, "mjpeg", 0, 0, 0, 0, 0},
  {"h264-422.mkv", "libx264", NULL,
   "@RAW@ " X264 " -pix_fmt yuv422p -bf 3 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 0, 0},
  {"h264-444.mp4", "libx264", NULL,
   "@RAW@ " X264 " -pix_fmt yuv444p -bf 3 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 0, 0},
  {"h264-10bit.mkv", "libx264", NULL,
   "@RAW@ " X264 " -pix_fmt yuv420p10le -bf 3 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 0, 0},
  {"h264-opengop.mkv", "libx264", NULL,
   "@RAW@ " X264 " -x264-params open-gop=1:keyint=12:min-keyint=12:bframes=3:b-adapt=0 @OUT@",
   0, 0, "h264", 0, 0, 0, 0, 0},
  {"h264-opengop.mp4", "libx264", NULL,
   "@RAW@ " X264 " -x264-params open-gop=1:keyint=10:min-keyint=10:bframes=2:b-adapt=0 @OUT@",
   0, 0, "h264", 0, 0, 0, 0, 0},
  {"h264-b16.mp4", "libx264", NULL,
   "@RAW@ " X264 " -x264-params bframes=16:b-pyramid=normal:b-adapt=0:keyint=40 @OUT@", 0, 0,
   "h264", 0, 0, 0, 0, 0},
  {"h264-b16.mkv", "libx264", NULL,
   "@RAW@ " X264 " -x264-params bframes=16:b-pyramid=strict:b-adapt=2:keyint=24 @OUT@", 0, 0,
   "h264", 0, 0, 0, 0, 0},
  {"h264-intra-refresh.mp4", "libx264", NULL,
   "@RAW@ " X264 " -x264-params intra-refresh=1:keyint=10:bframes=0 @OUT@", 0, 0, "h264", 0, 0, 0,
   0, 0},
  {"h264-interlaced.mts", "libx264", NULL,
   "@RAW@ " X264 " -flags +ildct+ilme -x264-params tff=1:keyint=12:bframes=2 @OUT@", 0, 0,
   "h264", 0, 0, 0, 0, 0},
  {"hevc-opengop.ts", "libx265", NULL,
   "@RAW@ -c:v libx265 -preset ultrafast -x265-params bframes=3:keyint=12:open-gop=1:log-level=0 "
   "@OUT@", 0, 0, "hevc", 0, 0, 0, 0, 0},
  {"dv-pal.dv", "dvvideo", NULL, "@RAW@ -c:v dvvideo -pix_fmt yuv420p @OUT@", 720, 576, "dvvideo",
   0, 0, 0, 0, 0},
  {"dv-pal.avi", "dvvideo", NULL, "@RAW@ -c:v dvvideo -pix_fmt yuv422p @OUT@", 720, 576,
   "dvvideo", 0, 0, 0, 0, 0},
  {"mpeg2-interlaced.mpg", "mpeg2video", NULL,
   "@RAW@ -c:v mpeg2video -q:v 2 -bf 2 -g 12 -flags +ildct+ilme -top 1 @OUT@", 0, 0,
   "mpeg2video", 0, 0, 0, 0, 0},
  {"xvid-bf.avi", "libxvid", NULL, "@RAW@ -c:v libxvid -q:v 2 -bf 2 -g 12 @OUT@", 0, 0,
   "mpeg4", 0, 0, 0, 0, 0},
  {"h264-bf.avi", "libx264", NULL, "@RAW@ " X264 " -bf 2 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0,
   0, 0},
  {"wmv2.wmv", "wmv2", NULL, "@RAW@ -c:v wmv2 -q:v 2 -g 12 @OUT@", 0, 0, "wmv2", 0, 0, 0, 0, 0},
  {"theora.ogv", "libtheora", NULL, "@RAW@ -c:v libtheora -q:v 8 -g 12 @OUT@", 0, 0, "theora",
   0, 0, 0, 0, 0},
  /* odd sizes: 4:4:4, JPEG, FFV1, MPEG-4 part 2 */
  {"odd-h264-444.mkv", "libx264", NULL,
   "@RAW@ " X264 " -pix_fmt yuv444p -bf 2 -g 12 @OUT@", 641, 479, "h264", 0, 0, 0, 0, 0},
  {"odd-mjpeg.avi", "mjpeg", NULL, "@RAW@ -c:v mjpeg -q:v 2 @OUT@", 641, 479, "mjpeg", 0, 0, 0,
   0, 0},
  {"odd-ffv1.mkv", "ffv1", NULL, "@RAW@ -c:v ffv1 -pix_fmt yuv420p @OUT@", 641, 479, "ffv1", 0,
   0, 0, 0, 0},
  {"odd-mpeg4.mp4", "mpeg4", NULL, "@RAW@ -c:v mpeg4 -q:v 2 -bf 2 -g 12 @OUT@", 161, 119,
   "mpeg4", 0, 0, 0, 0, 0},
  /* a phone's MOV: H.264 with B-frames, AAC, a rotation tag, cut at a
   * non-key frame by stream copy (an edit list: frame 0 is source frame 13) */
  {"phone-rot90.mov", "libx264 aac", "@RAW@ @SINE@ " X264 " -bf 2 -g 15 -c:a aac -shortest @TMP@",
   "-ss 0.52 -i @TMP@ -c copy -metadata:s:v rotate=90 @OUT@", 0, 0, "h264", N - 13, 13, 90, 0,
   0},
  {"phone-rot270.mov", "libx264 aac", "@RAW@ @SINE@ " X264 " -bf 3 -g 30 -c:a aac -shortest @TMP@",
   "-ss 0.52 -i @TMP@ -c copy -metadata:s:v rotate=270 @OUT@", 0, 0, "h264", N - 13, 13, 270,
   0, 0},
  {"phone-rot90-hevc.mp4", "libx265 aac",
   "@RAW@ @SINE@ -c:v libx265 -preset ultrafast -x265-params bframes=3:keyint=15:log-level=0 "
   "-tag:v hvc1 -c:a aac -shortest @TMP@",
   "-i @TMP@ -c copy -metadata:s:v rotate=90 @OUT@", 0, 0, "hevc", 0, 0, 90, 0, 0},
  /* an iPhone's HDR video: HEVC Main 10, BT.2020 matrix and primaries, HLG,
   * portrait; an Android phone's full-range BT.709 H.264 */
  {"phone-hdr-hevc.mov", "libx265 aac",
   "@RAW@ @SINE@ -vf scale=out_color_matrix=bt2020:out_range=tv,format=yuv420p10le -c:v libx265 "
   "-preset ultrafast -x265-params bframes=2:keyint=15:log-level=0 -colorspace bt2020nc "
   "-color_primaries bt2020 -color_trc arib-std-b67 -color_range tv -tag:v hvc1 -c:a aac "
   "-shortest @TMP@",
   "-i @TMP@ -c copy -metadata:s:v rotate=90 @OUT@", 0, 0, "hevc", 0, 0, 90, 0, 0},
  {"phone-fullrange-709.mp4", "libx264", NULL,
   "@RAW@ -vf scale=out_color_matrix=bt709:out_range=pc,format=yuvj420p " X264
   " -colorspace bt709 -color_primaries bt709 -color_trc bt709 -color_range pc -bf 2 -g 15 @OUT@",
   0, 0, "h264", 0, 0, 0, 0, 0},
  /* variable frame rate: intervals of 56, 24 and 40 ms in turn */
  {"vfr.mp4", "libx264", NULL,
   "@RAW@ -vf \"settb=1/1000,setpts=(N+0.4*eq(mod(N\\,3)\\,1))/25/TB\" -fps_mode vfr "
   "-enc_time_base 1:1000 -video_track_timescale 1000 " X264 " -bf 2 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 1, 0},
  {"vfr.mkv", "libx264", NULL,
   "@RAW@ -vf \"settb=1/1000,setpts=(N+0.4*eq(mod(N\\,3)\\,1))/25/TB\" -fps_mode vfr -enc_time_base 1:1000 " X264
   " -bf 2 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 1, 0},
  /* other streams: a smaller video stream first, a cover picture, a
   * subtitle stream first, an audio stream first */
  {"two-video.mkv", "libx264", NULL,
   "@RAW2@ @RAW@ -map 0:v -map 1:v " X264 " -bf 2 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 0, 0},
  {"two-video.mp4", "libx264", NULL,
   "@RAW2@ @RAW@ -map 0:v -map 1:v " X264 " -bf 2 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 0, 0},
  {"cover.mp4", "libx264 png", NULL,
   "@PNG@ @RAW@ -map 0:v -map 1:v -c:v:0 png -disposition:v:0 attached_pic -c:v:1 libx264 "
   "-preset veryfast -crf 16 -bf 2 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0, 0, 0},
  {"data-first.mov", "libx264", "@RAW@ " X264 " -bf 2 -g 12 -timecode 01:00:00:00 @TMP@",
   "-i @TMP@ -map 0:d -map 0:v -c copy @OUT@", 0, 0, "h264", 0, 0, 0, 0, 0},
  {"subtitle-first.mkv", "libx264 srt", NULL,
   "@SRT@ @RAW@ -map 0:s -map 1:v -c:s srt " X264 " -bf 2 -g 12 @OUT@", 0, 0, "h264", 0, 0, 0,
   0, 0},
  {"audio-first.mp4", "libx264 aac", NULL,
   "@SINE@ @RAW@ -map 0:a -map 1:v -c:a aac " X264 " -bf 2 -g 12 -shortest @OUT@", 0, 0, "h264",
   0, 0, 0, 0, 0},
  {"audio-first.mkv", "mpeg4 pcm_s16le", NULL,
   "@SINE@ @RAW@ -map 0:a -map 1:v -c:a pcm_s16le -c:v mpeg4 -q:v 2 -bf 1 -g 12 -shortest @OUT@",
   0, 0, "mpeg4", 0, 0, 0, 0, 0},
};

/* Files ArmDyn refuses, with the reason it must give (never wrong frames):
 * AVI stores no presentation times, so B-frames' order is unknown. */
static const char *refusal(const char *name)
{
  if (strcmp(name, "xvid-bf.avi") == 0 || strcmp(name, "h264-bf.avi") == 0)
    return "B-frames in a file that stores no presentation times";
  return NULL;
}

static const char *only_case; /* one case by name (argument), NULL: all */
static char raw_main[600], raw_small[600], png_path[600], srt_path[600];

/* s with each @KEY@ replaced; malloc'd. */
static char *expand(const char *s, const Case *k, const char *tmp, const char *out)
{
  int w = k->w ? k->w : 160, h = k->h ? k->h : 120;
  char raw[800], raw2[800], sine[200], png[700], srt[700], tq[700], oq[700];
  snprintf(raw, sizeof raw, "-f rawvideo -pix_fmt rgb24 -s %dx%d -framerate 25 -i '%s'", w, h,
           w == 160 && h == 120 ? raw_main : raw_small); /* raw_small: made per size below */
  snprintf(raw2, sizeof raw2, "-f rawvideo -pix_fmt rgb24 -s 80x60 -framerate 25 -i '%s'",
           raw_small);
  snprintf(sine, sizeof sine, "-f lavfi -i sine=frequency=440:sample_rate=48000:duration=2");
  snprintf(png, sizeof png, "-i '%s'", png_path);
  snprintf(srt, sizeof srt, "-i '%s'", srt_path);
  snprintf(tq, sizeof tq, "'%s'", tmp);
  snprintf(oq, sizeof oq, "'%s'", out);
  const char *keys[] = {"@RAW@", "@RAW2@", "@SINE@", "@PNG@", "@SRT@", "@TMP@", "@OUT@"};
  const char *vals[] = {raw, raw2, sine, png, srt, tq, oq};
  size_t cap = strlen(s) + 1;
  for (int i = 0; i < 7; i++)
    cap += 4 * strlen(vals[i]);
  char *r = malloc(cap);
  size_t len = 0;
  while (*s) {
    int hit = 0;
    for (int i = 0; i < 7 && !hit; i++)
      if (strncmp(s, keys[i], strlen(keys[i])) == 0) {
        len += (size_t)snprintf(r + len, cap - len, "%s", vals[i]);
        s += strlen(keys[i]);
        hit = 1;
      }
    if (!hit)
      r[len++] = *s++;
  }
  r[len] = '\0';
  return r;
}

/* Frame 0 against the painted frame: mean absolute difference (levels). */
static double colour_diff(const AdImageRGB *img, long index)
{
  AdImageRGB *ref = ad_image_rgb_new(img->width, img->height, 0);
  mt_paint(ref, index);
  double s = 0.0;
  size_t n = (size_t)img->width * (size_t)img->height * 3;
  for (size_t p = 0; p < n; p++)
    s += abs((int)img->pixels[p] - (int)ref->pixels[p]);
  ad_image_rgb_free(ref);
  return s / (double)n;
}

static double vfr_time(long i)
{
  return ((double)i + (i % 3 == 1 ? 0.4 : 0.0)) / RATE;
}

/* Frame 0 turned by rotation_deg clockwise is the picture ffmpeg shows
 * (it applies the display matrix itself: the independent truth of what the
 * tag means). */
static void check_rotation(const Case *k, AdVideo *v, const char *path)
{
  char shown[700], args[1600];
  snprintf(shown, sizeof shown, "%s.shown.pgm", path);
  snprintf(args, sizeof args, "-i '%s' -frames:v 1 -pix_fmt gray '%s'", path, shown);
  AdImage8 *ref = NULL, *g = ad_image8_new(ad_video_info(v)->width, ad_video_info(v)->height, 0);
  AdError err;
  int rot = ad_video_info(v)->rotation_deg;
  if (mt_run_ffmpeg(args) == 0 && ad_pgm_read(shown, &ref, &err) == AD_OK &&
      ad_video_read_grey(v, 0, g, &err) == AD_OK) {
    AdImage8 *t = mt_turn_grey(g, rot);
    int same = t->width == ref->width && t->height == ref->height;
    double mad = 0.0;
    for (size_t p = 0; same && p < (size_t)t->width * (size_t)t->height; p++)
      mad += fabs((double)t->pixels[p] - (double)ref->pixels[p]);
    mad /= (double)t->width * t->height;
    printf("  %s: tag rotate=%d, rotation_deg %d: turned, %.2f levels from ffmpeg's display\n",
           k->name, k->rotation, rot, same ? mad : -1.0);
    AD_CHECK_MSG(same && mad < 3.0, "%s: rotation_deg %d, ffmpeg shows %d × %d", k->name, rot,
                 ref->width, ref->height);
    ad_image8_free(t);
  } else {
    AD_CHECK_MSG(0, "%s: no picture from ffmpeg to compare", k->name);
  }
  ad_image8_free(ref);
  ad_image8_free(g);
}

static void check_info(const Case *k, const char *path, long frames, int w, int h)
{
  AdVideo *v = NULL;
  AdError err;
  AD_CHECK_MSG(ad_video_open(path, NULL, &v, &err) == AD_OK, "%s", err.message);
  if (!v)
    return;
  const AdVideoInfo *in = ad_video_info(v);
  AD_CHECK_MSG(in->n_frames == frames && in->width == w && in->height == h &&
                   (in->rotation_deg != 0) == (k->rotation != 0) && in->variable_rate == k->vfr &&
                   strcmp(in->codec, k->codec) == 0,
               "%s: %ld frames %d × %d rotation %d variable %d codec %s; expected %ld %d × %d "
               "%d %d %s", k->name, in->n_frames, in->width, in->height, in->rotation_deg,
               in->variable_rate, in->codec, frames, w, h, k->rotation, k->vfr, k->codec);
  if (k->vfr) {
    for (long i = 0; i < in->n_frames && i < N; i++)
      AD_CHECK_ABS(ad_video_frame_time_s(v, i), vfr_time(i), 0.0015);
    AD_CHECK_ABS(in->rate_hz, (double)(N - 1) / vfr_time(N - 1), 0.01);
  } else {
    AD_CHECK_MSG(fabs(in->rate_hz - RATE) < 1e-3, "%s: rate %.6f Hz", k->name, in->rate_hz);
    for (long i = 0; i < in->n_frames; i++)
      AD_CHECK_ABS(ad_video_frame_time_s(v, i), (double)i / RATE, 0.0015);
  }
  if (k->rotation)
    check_rotation(k, v, path);
  if (strcmp(in->codec, "h264") == 0) {
    /* recovery-point key frames (not IDRs) found only in the open-GOP and
     * intra-refresh files, in MP4/MKV's length-prefixed units as in
     * MPEG-TS's start codes */
    long keys = 0, unclean = 0;
    for (long d = 0; d < v->n_pk; d++) {
      keys += v->pk[d].key;
      unclean += v->pk[d].key && v->pk[d].open;
    }
    int open_gop = strstr(k->name, "opengop") || strstr(k->name, "intra-refresh");
    AD_CHECK_MSG(open_gop ? unclean > 0 : unclean == 0, "%s: %ld of %ld key frames not IDRs",
                 k->name, unclean, keys);
  }
  AdImageRGB *img = ad_image_rgb_new(in->width, in->height, 0);
  if (ad_video_read_rgb(v, 0, img, &err) == AD_OK) {
    double d = colour_diff(img, k->offset);
    double max = k->max_diff > 0 ? k->max_diff : 6.0;
    printf("  %-22s %-10s %3ld frames %3d × %-3d frame 0 %.2f levels from the painted one\n",
           k->name, in->codec, in->n_frames, in->width, in->height, d);
    AD_CHECK_MSG(d < max, "%s: frame 0 is %.2f levels from the painted frame", k->name, d);
  } else {
    AD_CHECK_MSG(0, "%s: %s", k->name, err.message);
  }
  ad_image_rgb_free(img);
  ad_video_free(v);
}

/* Every frame read once in a random order carries its own index; the
 * number that do not. */
static long check_random(const char *path, long frames, long offset)
{
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK || ad_video_info(v)->n_frames != frames) {
    ad_video_free(v);
    return frames;
  }
  AdImageRGB *img = ad_image_rgb_new(ad_video_info(v)->width, ad_video_info(v)->height, 0);
  long order[N], wrong = 0;
  mt_shuffle(order, frames, 29);
  for (long j = 0; j < frames; j++)
    wrong += ad_video_read_rgb(v, order[j], img, &err) != AD_OK ||
             mt_read_rgb(img) != order[j] + offset;
  ad_image_rgb_free(img);
  ad_video_free(v);
  return wrong;
}

/* The cache gives the reader's pixels; the proxy the same bytes; the
 * reduced companion the same frame. */
static void check_cache_and_proxy(const Case *k, const char *path, long frames, int w, int h)
{
  AdVideo *v = NULL, *src = NULL;
  AdFrameCache *c = NULL;
  AdError err;
  if (ad_video_open(path, NULL, &v, &err) != AD_OK)
    return;
  AD_CHECK_MSG(ad_frame_cache_open(path, NULL, &c, &err) == AD_OK, "%s", err.message);
  AdImageRGB *a = ad_image_rgb_new(w, h, 0), *b = ad_image_rgb_new(w, h, 0);
  size_t bytes = (size_t)w * (size_t)h * 3;
  long order[N], bad = 0;
  mt_shuffle(order, frames, 17);
  for (long j = 0; c && j < frames; j++) {
    long i = order[j];
    if (ad_frame_cache_get_rgb(c, i, a, &err) != AD_OK || ad_video_read_rgb(v, i, b, &err) != AD_OK ||
        memcmp(a->pixels, b->pixels, bytes) != 0)
      bad++;
  }
  AD_CHECK_MSG(bad == 0, "%s: %ld frames from the cache differ from the reader's", k->name, bad);
  ad_frame_cache_free(c);

  char ppath[700], rpath[700];
  snprintf(ppath, sizeof ppath, "%s.proxy.mkv", path);
  snprintf(rpath, sizeof rpath, "%s.half.mkv", path);
  AdVideoProxy *p = NULL;
  int done = 0;
  AD_CHECK_MSG(ad_video_open(path, NULL, &src, &err) == AD_OK, "%s", err.message);
  if (src && ad_video_proxy_begin(src, ppath, &p, &err) == AD_OK &&
      ad_video_proxy_add_reduced(p, rpath, w / 2, h / 2, &err) == AD_OK)
    while (!done && ad_video_proxy_step(p, &done, &err) == AD_OK)
      ;
  AD_CHECK_MSG(done, "%s: no proxy: %s", k->name, err.message);
  ad_video_proxy_free(p);
  ad_video_free(src);
  AdVideo *pv = NULL, *rv = NULL;
  if (done && ad_video_open(ppath, NULL, &pv, &err) == AD_OK &&
      ad_video_open(rpath, NULL, &rv, &err) == AD_OK) {
    const AdVideoInfo *ri = ad_video_info(rv);
    AD_CHECK(ad_video_info(pv)->n_frames == frames && ri->n_frames == frames);
    AdImageRGB *r = ad_image_rgb_new(ri->width, ri->height, 0);
    long diff = 0, wrong = 0;
    mt_shuffle(order, frames, 23);
    for (long j = 0; j < frames && ri->n_frames == frames; j++) {
      long i = order[j];
      diff += ad_video_read_rgb(pv, i, a, &err) != AD_OK ||
              ad_video_read_rgb(v, i, b, &err) != AD_OK ||
              memcmp(a->pixels, b->pixels, bytes) != 0;
      wrong += ad_video_read_rgb(rv, i, r, &err) != AD_OK || mt_read_rgb(r) != i + k->offset;
    }
    AD_CHECK_MSG(diff == 0 && wrong == 0,
                 "%s: %ld proxy frames not the source's bytes, %ld reduced frames not their own",
                 k->name, diff, wrong);
    ad_image_rgb_free(r);
  } else if (done) {
    AD_CHECK_MSG(0, "%s: proxy: %s", k->name, err.message);
  }
  ad_video_free(pv);
  ad_video_free(rv);
  ad_image_rgb_free(a);
  ad_image_rgb_free(b);
  ad_video_free(v);
}

static int make_inputs(int w, int h)
{
  mt_path(raw_small, sizeof raw_small, "small.rgb");
  if (w == 160 && h == 120)
    return mt_write_raw(raw_small, 80, 60, N, 2000);
  return mt_write_raw(raw_small, w, h, N, 0);
}

static void test_matrix(void)
{
  const char *only = only_case;
  int ran = 0, skipped = 0;
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    const Case *k = &cases[c];
    if (only && strcmp(only, k->name) != 0)
      continue;
    char need[100], *save = NULL, missing[100] = "";
    snprintf(need, sizeof need, "%s", k->encoders);
    for (char *e = strtok_r(need, " ", &save); e; e = strtok_r(NULL, " ", &save))
      if (!mt_have_encoder(e) && !missing[0])
        snprintf(missing, sizeof missing, "%s", e);
    if (missing[0]) {
      printf("SKIP %s: this ffmpeg has no %s encoder\n", k->name, missing);
      skipped++;
      continue;
    }
    int w = k->w ? k->w : 160, h = k->h ? k->h : 120;
    /* raw_small is the 80 × 60 second stream, or the case's own size */
    if (make_inputs(w, h) != 0)
      continue;
    char out[600], tmp[640];
    mt_path(out, sizeof out, k->name);
    snprintf(tmp, sizeof tmp, "%s.src.mov", out);
    int ok = 1;
    if (k->pre) {
      char *a = expand(k->pre, k, tmp, out);
      ok = mt_run_ffmpeg(a) == 0;
      free(a);
    }
    if (ok) {
      char *a = expand(k->args, k, tmp, out);
      ok = mt_run_ffmpeg(a) == 0;
      free(a);
    }
    if (!ok) {
      AD_CHECK_MSG(0, "%s: ffmpeg could not make it", k->name);
      continue;
    }
    ran++;
    if (refusal(k->name)) {
      AdVideo *v = NULL;
      AdError err;
      AdStatus st = ad_video_open(out, NULL, &v, &err);
      AD_CHECK_MSG(st == AD_ERR_PARSE && strstr(err.message, refusal(k->name)) &&
                       strstr(err.message, out),
                   "%s: not refused as it should be (%s)", k->name,
                   st == AD_OK ? "opened" : err.message);
      printf("  %-22s refused: %s\n", k->name, st == AD_OK ? "(opened)" : err.message);
      ad_video_free(v);
      continue;
    }
    long frames = k->frames ? k->frames : N;
    check_info(k, out, frames, w, h);
    /* under the memory checker (ARMDYN_TRACK_QUICK, scripts/test.sh): one
     * random-order pass instead of the six orders */
    long wrong = getenv("ARMDYN_TRACK_QUICK") ? check_random(out, frames, k->offset)
                                              : mt_check_all_frames(out, frames, k->offset);
    AD_CHECK_MSG(wrong == 0, "%s: %ld reads not their frame", k->name, wrong);
    if (!getenv("ARMDYN_TRACK_QUICK") || strstr(k->name, "odd") || strstr(k->name, "4444"))
      check_cache_and_proxy(k, out, frames, w, h); /* the proxy's fixes, under valgrind too */
  }
  printf("%d files checked, %d skipped (encoder absent)\n", ran, skipped);
  AD_CHECK_MSG(ran + skipped > 0, "no case named %s", only ? only : "");
}

int main(int argc, char **argv)
{
  only_case = argc > 1 ? argv[1] : getenv("ARMDYN_MATRIX_ONLY");
  if (!mt_ffmpeg()) {
    printf("SKIP: the ffmpeg program is not installed\n");
    return AD_TEST_SKIP;
  }
  mt_path(raw_main, sizeof raw_main, "main.rgb");
  mt_path(png_path, sizeof png_path, "cover.png");
  mt_path(srt_path, sizeof srt_path, "sub.srt");
  FILE *f = fopen(srt_path, "w");
  if (!f || mt_write_raw(raw_main, 160, 120, N, 0) != 0)
    return 1;
  fprintf(f, "1\n00:00:00,000 --> 00:00:01,000\nclap\n");
  fclose(f);
  char args[1400];
  snprintf(args, sizeof args,
           "-f rawvideo -pix_fmt rgb24 -s 160x120 -i '%s' -frames:v 1 -vf hflip '%s'", raw_main,
           png_path);
  if (mt_run_ffmpeg(args) != 0)
    return 1;
  AD_TEST_RUN(test_matrix);
  mt_cleanup();
  return ad_test_finish();
}
