/* video_convert.c — decoded pictures (any libav pixel format) to the
 * caller's RGB24 (AdImageRGB) or 8-bit grey (AdImage8) frame through
 * libswscale, with the colour matrix and range the picture declares
 * (BT.601 when it declares none); same size, no scaling. And to 32-bit
 * native-endian 0xffRRGGBB (cairo's RGB24 layout, for the video view) at
 * any size: libswscale converts and scales in one pass, so a view that
 * shows a 1080p frame at half size never makes the full-size picture. */
#include "media_private.h"

#include <libavutil/pixdesc.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static int sws_space(enum AVColorSpace cs)
{
  switch (cs) {
  case AVCOL_SPC_BT709: return SWS_CS_ITU709;
  case AVCOL_SPC_FCC: return SWS_CS_FCC;
  case AVCOL_SPC_SMPTE240M: return SWS_CS_SMPTE240M;
  case AVCOL_SPC_BT2020_NCL:
  case AVCOL_SPC_BT2020_CL: return SWS_CS_BT2020;
  default: return SWS_CS_ITU601;
  }
}

static AdStatus convert(const char *path, struct SwsContext **ctx, const AVFrame *f,
                        enum AVPixelFormat dst_fmt, unsigned char *dst, int dst_w, int dst_h,
                        int stride, AdError *err)
{
  *ctx = sws_getCachedContext(*ctx, f->width, f->height, (enum AVPixelFormat)f->format,
                              dst_w, dst_h, dst_fmt, SWS_BILINEAR, NULL, NULL, NULL);
  if (!*ctx)
    return ad_error_set(err, AD_ERR_PARSE, "%s: cannot convert pixel format %s", path,
                        av_get_pix_fmt_name((enum AVPixelFormat)f->format));
  const AVPixFmtDescriptor *d = av_pix_fmt_desc_get((enum AVPixelFormat)f->format);
  if (d && !(d->flags & AV_PIX_FMT_FLAG_RGB)) {
    int full = f->color_range == AVCOL_RANGE_JPEG || f->format == AV_PIX_FMT_YUVJ420P ||
               f->format == AV_PIX_FMT_YUVJ422P || f->format == AV_PIX_FMT_YUVJ444P;
    sws_setColorspaceDetails(*ctx, sws_getCoefficients(sws_space(f->colorspace)), full,
                             sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
  }
  /* libswscale's SIMD YUV → RGB converters write whole blocks of 16 pixels:
   * for a width that is not a multiple of 16 they write up to 16 pixels past
   * each row's end (measured: 4:2:0 and 4:2:2 to RGB24 and RGB32, e.g. a
   * phone's 1080-wide portrait frame, DV's half width 360, a view's size).
   * Within the image that lands on the next row, rewritten after; past the
   * last row it would be outside the caller's buffer. Such a conversion goes
   * through a padded scratch image, copied row by row. */
  int bpp = dst_fmt == AV_PIX_FMT_RGB24 ? 3 : dst_fmt == AV_PIX_FMT_GRAY8 ? 1 : 4;
  unsigned char *scratch = NULL;
  int s_stride = stride;
  if (dst_w % 16 != 0 && stride < bpp * (dst_w + 16)) {
    s_stride = bpp * (dst_w + 16 - dst_w % 16) + 64;
    scratch = malloc((size_t)s_stride * (size_t)dst_h + 64);
    if (!scratch)
      return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  }
  uint8_t *planes[4] = {scratch ? scratch : dst, NULL, NULL, NULL};
  int strides[4] = {s_stride, 0, 0, 0};
  int h = sws_scale(*ctx, (const uint8_t *const *)f->data, f->linesize, 0, f->height, planes,
                    strides);
  if (scratch) {
    for (int r = 0; r < dst_h && h == dst_h; r++)
      memcpy(dst + (size_t)r * (size_t)stride, scratch + (size_t)r * (size_t)s_stride,
             (size_t)bpp * (size_t)dst_w);
    free(scratch);
  }
  if (h != dst_h)
    return ad_error_set(err, AD_ERR_PARSE, "%s: pixel conversion failed", path);
  return AD_OK;
}

static AdStatus same_size(const char *path, const AVFrame *f, int w, int h, AdError *err)
{
  if (w != f->width || h != f->height)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%s: the frame is %d × %d px, the image given %d × %d", path,
                        f->width, f->height, w, h);
  return AD_OK;
}

AdStatus ad_media_convert_rgb_with(const char *path, struct SwsContext **ctx, const AVFrame *f,
                                   AdImageRGB *out, AdError *err)
{
  if (!out || !out->pixels)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: no image to decode into", path);
  AdStatus s = same_size(path, f, out->width, out->height, err);
  return s != AD_OK ? s : convert(path, ctx, f, AV_PIX_FMT_RGB24, out->pixels, out->width,
                                  out->height, out->width * 3, err);
}

AdStatus ad_media_convert_rgb(AdVideo *v, const AVFrame *f, AdImageRGB *out, AdError *err)
{
  return ad_media_convert_rgb_with(v->path, &v->sws, f, out, err);
}

AdStatus ad_media_convert_xrgb(const char *path, struct SwsContext **ctx, const AVFrame *f,
                               unsigned char *dst, int stride, int w, int h, AdError *err)
{
  if (!dst || w < 1 || h < 1 || stride < 4 * w)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: bad image to convert into", path);
  /* AV_PIX_FMT_RGB32 is 0xAARRGGBB in native endianness: cairo's layout. */
  return convert(path, ctx, f, AV_PIX_FMT_RGB32, dst, w, h, stride, err);
}

/* Grey straight from an 8-bit luma plane through a table (limited range
 * 16 … 235 stretched to 0 … 255): 3× faster than libswscale's GRAY8 path,
 * which matters at 1080p. 0 when the format has no such plane. */
static int luma_plane(const AVFrame *f, AdImage8 *out)
{
  const AVPixFmtDescriptor *d = av_pix_fmt_desc_get((enum AVPixelFormat)f->format);
  if (!d || (d->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_BE |
                         AV_PIX_FMT_FLAG_HWACCEL | AV_PIX_FMT_FLAG_BITSTREAM)) ||
      d->nb_components < 1 || d->comp[0].plane != 0 || d->comp[0].step != 1 ||
      d->comp[0].depth != 8 || d->comp[0].shift != 0 || d->comp[0].offset != 0)
    return 0;
  if (out->width != f->width || out->height != f->height)
    return 0;
  int full = f->color_range == AVCOL_RANGE_JPEG || f->format == AV_PIX_FMT_YUVJ420P ||
             f->format == AV_PIX_FMT_YUVJ422P || f->format == AV_PIX_FMT_YUVJ444P ||
             f->format == AV_PIX_FMT_GRAY8;
  unsigned char lut[256];
  for (int y = 0; y < 256; y++) {
    int g = full ? y : ((y - 16) * 255 + 109) / 219;
    lut[y] = (unsigned char)(g < 0 ? 0 : g > 255 ? 255 : g);
  }
  for (int r = 0; r < f->height; r++) {
    const uint8_t *src = f->data[0] + (ptrdiff_t)r * f->linesize[0];
    unsigned char *dst = out->pixels + (size_t)r * (size_t)out->width;
    for (int x = 0; x < f->width; x++)
      dst[x] = lut[src[x]];
  }
  return 1;
}

AdStatus ad_media_convert_grey(AdVideo *v, const AVFrame *f, AdImage8 *out, AdError *err)
{
  if (!out || !out->pixels)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%s: no image to decode into", v->path);
  if (luma_plane(f, out))
    return AD_OK;
  AdStatus s = same_size(v->path, f, out->width, out->height, err);
  return s != AD_OK ? s : convert(v->path, &v->sws_grey, f, AV_PIX_FMT_GRAY8, out->pixels,
                                  out->width, out->height, out->width, err);
}
