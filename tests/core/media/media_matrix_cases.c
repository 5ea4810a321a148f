/* media_matrix_cases.c — the conformance matrix's files (see
 * media_matrix_cases.h): HEVC, VP8/VP9, AV1, ProRes, DNxHR, lossless
 * codecs, MJPEG, H.264 profiles and GOP structures, MPEG-2, DV, AVI with
 * B-frames, WMV, Theora, odd sizes, phone-like files, variable rate and
 * extra streams, each as the ffmpeg arguments that make it. */
#include "media_matrix_cases.h"

#define N MX_FRAMES

#define X264 "-c:v libx264 -preset veryfast -crf 16"
const MxCase mx_cases[] = {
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

const size_t mx_n_cases = sizeof mx_cases / sizeof mx_cases[0];
