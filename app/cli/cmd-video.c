/* cmd-video.c — `armdyn-cli video info|frame`: what a video file (or an
 * image sequence) holds, and one frame of it as a still image, through
 * core/src/media (media.h). Frames are 0-based in presentation order;
 * pixels as stored (origin top-left, u right, v down, u = 0.5 the centre of
 * the first pixel column). */
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armdyn/media.h"

#define CMD "video"

static void usage(FILE *out)
{
  fprintf(out, "%s",
          _("usage: armdyn-cli video info FILE [--csv]\n"
            "       armdyn-cli video frame FILE --index N --out F.png|F.ppm|F.pgm\n"
            "\n"
            "FILE is a video file (MP4, MOV, MKV, AVI, …), a folder of numbered images or a\n"
            "pattern such as img%04d.png. Frames are numbered from 0 in presentation order.\n"
            "\n"
            "  info    frame count, rate, size, codec, duration, audio, variable rate\n"
            "  --csv   one header line and one row:\n"
            "          file,frames,rate_hz,width,height,codec,duration_s,has_audio,variable_rate\n"
            "  frame   writes frame N as PNG (colour), PPM (colour) or PGM (grey)\n"));
}

/* A CSV field: quoted when it holds a comma, a quote or a line break. */
static void csv_field(const char *s)
{
  if (!strpbrk(s, ",\"\n\r")) {
    fputs(s, stdout);
    return;
  }
  putchar('"');
  for (; *s; s++) {
    if (*s == '"')
      putchar('"');
    putchar(*s);
  }
  putchar('"');
}

static int cmd_info(int argc, char **argv)
{
  const char *file = NULL;
  int csv = 0;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--csv") == 0)
      csv = 1;
    else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      ad_cli_error(CMD, _("unknown option %s"), argv[i]);
      return 2;
    } else if (!file)
      file = argv[i];
    else {
      ad_cli_error(CMD, _("one FILE expected, got also %s"), argv[i]);
      return 2;
    }
  }
  if (!file) {
    usage(stderr);
    return 2;
  }
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(file, NULL, &v, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    return 1;
  }
  const AdVideoInfo *in = ad_video_info(v);
  if (csv) {
    puts("file,frames,rate_hz,width,height,codec,duration_s,has_audio,variable_rate");
    csv_field(file);
    printf(",%ld,%.6f,%d,%d,", in->n_frames, in->rate_hz, in->width, in->height);
    csv_field(in->codec);
    printf(",%.6f,%d,%d\n", in->duration_s, in->has_audio, in->variable_rate);
  } else {
    printf(_("file: %s\n"), file);
    printf(_("frames: %ld\n"), in->n_frames);
    if (in->variable_rate)
      printf(_("frame rate: %.3f Hz on average (variable: use the frame times)\n"),
             in->rate_hz);
    else
      printf(_("frame rate: %.3f Hz\n"), in->rate_hz);
    if (in->n_missing > 0)
      printf(_("missing frames: %ld (dropped when filming, or damaged)\n"), in->n_missing);
    printf(_("size: %d × %d px\n"), in->width, in->height);
    printf(_("codec: %s\n"), in->codec);
    printf(_("duration: %.3f s\n"), in->duration_s);
    printf(_("start time: %.3f s\n"), in->start_time_s);
    printf(_("rotation tag: %d°\n"), in->rotation_deg);
    if (in->rotation_deg != 0)
      printf(_("  not applied: frames, clicks and tracks are in the stored orientation "
               "(%d × %d px; the picture is shown upright turned %d° clockwise)\n"),
             in->width, in->height, in->rotation_deg);
    if (in->has_audio)
      printf(_("audio: yes, %d Hz\n"), in->audio_rate_hz);
    else
      printf("%s", _("audio: no\n"));
    if (in->is_sequence)
      printf("%s", _("image sequence: yes\n"));
  }
  ad_video_free(v);
  return 0;
}

static int cmd_frame(int argc, char **argv)
{
  const char *file = NULL, *out = NULL, *index_s = NULL;
  for (int i = 2; i < argc; i++) {
    if (strcmp(argv[i], "--index") == 0) {
      if (!(index_s = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
    } else if (strcmp(argv[i], "--out") == 0) {
      if (!(out = ad_cli_value(CMD, argc, argv, &i)))
        return 2;
    } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      ad_cli_error(CMD, _("unknown option %s"), argv[i]);
      return 2;
    } else if (!file)
      file = argv[i];
    else {
      ad_cli_error(CMD, _("one FILE expected, got also %s"), argv[i]);
      return 2;
    }
  }
  if (!file || !out || !index_s) {
    usage(stderr);
    return 2;
  }
  char *end = NULL;
  errno = 0;
  long index = strtol(index_s, &end, 10);
  if (end == index_s || *end != '\0' || errno || index < 0) {
    ad_cli_error(CMD, _("--index %s: a frame number of at least 0 is expected"), index_s);
    return 2;
  }
  const char *dot = strrchr(out, '.');
  if (!dot || (strcmp(dot, ".png") && strcmp(dot, ".ppm") && strcmp(dot, ".pgm"))) {
    ad_cli_error(CMD, _("--out %s: the file must end in .png, .ppm or .pgm"), out);
    return 2;
  }
  AdVideo *v = NULL;
  AdError err;
  if (ad_video_open(file, NULL, &v, &err) != AD_OK) {
    ad_cli_error(CMD, "%s", err.message);
    return 1;
  }
  const AdVideoInfo *in = ad_video_info(v);
  int rc = 0;
  if (index >= in->n_frames) {
    ad_cli_error(CMD, _("%s: frame %ld does not exist (the video has frames 0 to %ld)"), file,
                 index, in->n_frames - 1);
    rc = 1;
  } else if (strcmp(dot, ".pgm") == 0) {
    AdImage8 *img = ad_image8_new(in->width, in->height, 0);
    if (!img || ad_video_read_grey(v, index, img, &err) != AD_OK ||
        ad_still_write_grey(out, img, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", img ? err.message : _("out of memory"));
      rc = 1;
    }
    ad_image8_free(img);
  } else {
    AdImageRGB *img = ad_image_rgb_new(in->width, in->height, 0);
    if (!img || ad_video_read_rgb(v, index, img, &err) != AD_OK ||
        ad_still_write_rgb(out, img, &err) != AD_OK) {
      ad_cli_error(CMD, "%s", img ? err.message : _("out of memory"));
      rc = 1;
    }
    ad_image_rgb_free(img);
  }
  ad_video_free(v);
  return rc;
}

int ad_cli_video(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    usage(stdout);
    return 0;
  }
  if (strcmp(argv[1], "info") == 0)
    return cmd_info(argc, argv);
  if (strcmp(argv[1], "frame") == 0)
    return cmd_frame(argc, argv);
  ad_cli_error(CMD, _("unknown subcommand '%s' (info or frame)"), argv[1]);
  return 2;
}
