/* video_sequence.c — an image sequence as a video (media.h): a folder of
 * numbered images (img0001.png, img0002.png, … in numeric order) or a
 * printf pattern ("img%04d.png"). Each image is one packet decoded on its
 * own, so every frame is a key frame and reading is exact by construction;
 * every image must have frame 0's size. */
#include "media_private.h"

#include <ctype.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

typedef struct {
  const char *ext;
  enum AVCodecID id;
} ExtCodec;

static const ExtCodec image_types[] = {
  {"png", AV_CODEC_ID_PNG},   {"jpg", AV_CODEC_ID_MJPEG}, {"jpeg", AV_CODEC_ID_MJPEG},
  {"ppm", AV_CODEC_ID_PPM},   {"pgm", AV_CODEC_ID_PGM},   {"bmp", AV_CODEC_ID_BMP},
  {"tif", AV_CODEC_ID_TIFF},  {"tiff", AV_CODEC_ID_TIFF},
};

static enum AVCodecID codec_of(const char *name)
{
  const char *dot = strrchr(name, '.');
  if (!dot)
    return AV_CODEC_ID_NONE;
  for (size_t i = 0; i < sizeof image_types / sizeof image_types[0]; i++)
    if (strcasecmp(dot + 1, image_types[i].ext) == 0)
      return image_types[i].id;
  return AV_CODEC_ID_NONE;
}

typedef struct {
  char *name;
  long number;
} Numbered;

static int cmp_numbered(const void *a, const void *b)
{
  const Numbered *x = a, *y = b;
  if (x->number != y->number)
    return (x->number > y->number) - (x->number < y->number);
  return strcmp(x->name, y->name);
}

/* The number before the extension, -1 without one; `stem_len` gets the
 * length of the name before the digits. */
static long trailing_number(const char *name, size_t *stem_len)
{
  const char *dot = strrchr(name, '.');
  if (!dot || dot == name)
    return -1;
  const char *p = dot;
  while (p > name && isdigit((unsigned char)p[-1]))
    p--;
  if (p == dot || dot - p > 9)
    return -1;
  *stem_len = (size_t)(p - name);
  return strtol(p, NULL, 10);
}

static AdStatus list_folder(AdVideo *v, AdError *err)
{
  DIR *dir = opendir(v->path);
  if (!dir)
    return ad_error_set(err, AD_ERR_IO, "%s: cannot read the folder", v->path);
  Numbered *list = NULL;
  long n = 0, cap = 0;
  AdStatus s = AD_OK;
  struct dirent *e;
  while ((e = readdir(dir))) {
    size_t stem;
    long num = trailing_number(e->d_name, &stem);
    if (e->d_name[0] == '.' || num < 0 || codec_of(e->d_name) == AV_CODEC_ID_NONE)
      continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 256;
      Numbered *nl = realloc(list, (size_t)cap * sizeof *nl);
      if (!nl) {
        s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
        break;
      }
      list = nl;
    }
    list[n].number = num;
    list[n].name = strdup(e->d_name);
    if (!list[n].name) {
      s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
      break;
    }
    n++;
  }
  closedir(dir);
  if (s == AD_OK && n == 0)
    s = ad_error_set(err, AD_ERR_PARSE, "%s: no numbered images (PNG, JPEG, PPM, PGM, BMP, "
                     "TIFF) in the folder", v->path);
  if (s == AD_OK) {
    qsort(list, (size_t)n, sizeof *list, cmp_numbered);
    v->files = calloc((size_t)n, sizeof *v->files);
    if (!v->files)
      s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
  }
  /* Keep the images named like the first one (same stem and extension). */
  long kept = 0;
  size_t stem0 = 0;
  if (s == AD_OK)
    trailing_number(list[0].name, &stem0);
  for (long i = 0; s == AD_OK && i < n; i++) {
    size_t stem;
    trailing_number(list[i].name, &stem);
    if (stem != stem0 || strncmp(list[i].name, list[0].name, stem) != 0 ||
        strcmp(strrchr(list[i].name, '.'), strrchr(list[0].name, '.')) != 0)
      continue;
    size_t len = strlen(v->path) + strlen(list[i].name) + 2;
    v->files[kept] = malloc(len);
    if (!v->files[kept]) {
      s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
      break;
    }
    snprintf(v->files[kept], len, "%s/%s", v->path, list[i].name);
    kept++;
  }
  for (long i = 0; i < n; i++)
    free(list[i].name);
  free(list);
  v->info.n_frames = kept;
  return s;
}

static int file_exists(const char *p)
{
  struct stat sb;
  return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* One integer conversion (%d, %04d, %5i …) and no other '%' but "%%". */
static int valid_pattern(const char *p)
{
  int conv = 0;
  for (; *p; p++) {
    if (*p != '%')
      continue;
    if (p[1] == '%') {
      p++;
      continue;
    }
    p++;
    while (isdigit((unsigned char)*p))
      p++;
    if (*p != 'd' && *p != 'i')
      return 0;
    conv++;
  }
  return conv == 1;
}

static AdStatus list_pattern(AdVideo *v, AdError *err)
{
  if (!valid_pattern(v->path) || codec_of(v->path) == AV_CODEC_ID_NONE)
    return ad_error_set(err, AD_ERR_IO, "%s: no such file, and not an image-sequence pattern "
                        "with one %%d and an image extension", v->path);
  char name[4096];
  long first = -1;
  for (long i = 0; i < 10000 && first < 0; i++) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    snprintf(name, sizeof name, v->path, (int)i);
#pragma GCC diagnostic pop
    if (file_exists(name))
      first = i;
  }
  if (first < 0)
    return ad_error_set(err, AD_ERR_IO, "%s: no image matches the pattern", v->path);
  long cap = 0, n = 0;
  for (long i = first;; i++) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    snprintf(name, sizeof name, v->path, (int)i);
#pragma GCC diagnostic pop
    if (!file_exists(name))
      break;
    if (n == cap) {
      cap = cap ? 2 * cap : 256;
      char **nf = realloc(v->files, (size_t)cap * sizeof *nf);
      if (!nf)
        return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
      v->files = nf;
    }
    v->files[n] = strdup(name);
    if (!v->files[n])
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
    v->info.n_frames = ++n;
  }
  return AD_OK;
}

AdStatus ad_media_sequence_list(AdVideo *v, AdError *err)
{
  struct stat sb;
  AdStatus s = (stat(v->path, &sb) == 0 && S_ISDIR(sb.st_mode)) ? list_folder(v, err)
                                                                 : list_pattern(v, err);
  if (s != AD_OK)
    return s;
  enum AVCodecID id = codec_of(v->files[0]);
  const AVCodec *codec = avcodec_find_decoder(id);
  if (!codec)
    return ad_error_set(err, AD_ERR_PARSE, "%s: no decoder for %s", v->path, v->files[0]);
  v->dec = v->dec_mt = avcodec_alloc_context3(codec);
  if (!v->dec)
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", v->path);
  v->dec->thread_count = 1;
  char buf[128];
  int rc = avcodec_open2(v->dec, codec, NULL);
  if (rc < 0)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot open the %s decoder: %s", v->path,
                        codec->name, ad_media_strerror(rc, buf, sizeof buf));
  snprintf(v->info.codec, sizeof v->info.codec, "%s", codec->name);
  return AD_OK;
}

static AdStatus read_whole(const char *path, AVPacket *pkt, AdError *err, long index)
{
  FILE *f = fopen(path, "rb");
  if (!f)
    return ad_error_set(err, AD_ERR_IO, "%s: frame %ld: cannot open", path, index);
  long size = -1;
  if (fseek(f, 0, SEEK_END) == 0)
    size = ftell(f);
  AdStatus s = AD_OK;
  if (size <= 0 || size > (1L << 30) || fseek(f, 0, SEEK_SET) != 0)
    s = ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld: empty or unreadable image", path, index);
  else if (av_new_packet(pkt, (int)size) < 0)
    s = ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  else if (fread(pkt->data, 1, (size_t)size, f) != (size_t)size)
    s = ad_error_set(err, AD_ERR_IO, "%s: frame %ld: read error", path, index);
  fclose(f);
  return s;
}

AdStatus ad_media_sequence_decode(AdVideo *v, long index, AdError *err)
{
  const char *file = v->files[index];
  AdStatus s = read_whole(file, v->pkt, err, index);
  if (s != AD_OK) {
    av_packet_unref(v->pkt);
    if (err)
      err->frame = index;
    return s;
  }
  v->pkt->flags |= AV_PKT_FLAG_KEY;
  avcodec_flush_buffers(v->dec);
  int rc = avcodec_send_packet(v->dec, v->pkt);
  av_packet_unref(v->pkt);
  if (rc >= 0)
    rc = avcodec_receive_frame(v->dec, v->frame);
  if (rc == AVERROR(EAGAIN)) {
    avcodec_send_packet(v->dec, NULL);
    rc = avcodec_receive_frame(v->dec, v->frame);
  }
  char buf[128];
  if (rc < 0 || v->frame->decode_error_flags)
    s = ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld does not decode (%s)", file, index,
                     rc < 0 ? ad_media_strerror(rc, buf, sizeof buf) : "damaged data");
  else if (index > 0 && (v->frame->width != v->info.width || v->frame->height != v->info.height))
    s = ad_error_set(err, AD_ERR_PARSE, "%s: frame %ld is %d × %d px, frame 0 %d × %d", file,
                     index, v->frame->width, v->frame->height, v->info.width, v->info.height);
  if (s != AD_OK && err)
    err->frame = index;
  return s;
}
