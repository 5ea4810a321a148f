/* c3d_param.c — the parameter section of a C3D file (groups and their
 * parameters) and the byte order of its three processor formats. Used by
 * c3d_read.c; the whole section is checked against its bounds here, so
 * that nothing after it reads outside the buffer.
 *
 * Layout (c3d.org, "The C3D File Format User Guide", ch. 3): 4 bytes of
 * block header, then records of
 *   int8 name length (negative when locked; 0 ends the section),
 *   int8 group id (negative: a group; positive: a parameter of that group),
 *   the name, uint16 offset from the offset field to the next record
 *   (0: last record), and for a parameter: int8 type (−1 char, 1 byte,
 *   2 int16, 4 float), uint8 number of dimensions, the dimensions, the data;
 *   then for both a description (uint8 length and text).
 */
#include "c3d_priv.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

uint16_t ad_c3d_u16(AdC3dProcessor proc, const unsigned char *p)
{
  if (proc == AD_C3D_MIPS)
    return (uint16_t)((p[0] << 8) | p[1]);
  return (uint16_t)(p[0] | (p[1] << 8));
}

float ad_c3d_f32(AdC3dProcessor proc, const unsigned char *p)
{
  uint32_t u;
  float f;
  if (proc == AD_C3D_MIPS)
    u = (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
  else if (proc == AD_C3D_DEC)
    /* VAX F floating point: the two 16-bit halves swapped with respect to
     * IEEE little-endian, an exponent bias of 128 and the mantissa taken
     * as 0.1f: the same bits read as IEEE are 4 times the value. */
    u = (uint32_t)p[1] << 24 | (uint32_t)p[0] << 16 | (uint32_t)p[3] << 8 | p[2];
  else
    u = (uint32_t)p[3] << 24 | (uint32_t)p[2] << 16 | (uint32_t)p[1] << 8 | p[0];
  memcpy(&f, &u, 4); /* IEEE single bits in host order */
  return proc == AD_C3D_DEC ? f / 4.0f : f;
}

static void copy_name(char *dst, size_t size, const unsigned char *src, size_t n)
{
  size_t k = 0;
  for (size_t i = 0; i < n && k + 1 < size; i++)
    dst[k++] = (char)toupper(src[i]);
  dst[k] = '\0';
}

typedef struct {
  int id;
  char name[40];
} Group;

/* A malformed record inside the section's declared blocks is an error; one
 * after them ends the section quietly (real files overrun their block
 * count, sample13, or leave the last offset pointing at garbage, sgi_int). */
#define BAD()                                                                                  \
  do {                                                                                         \
    if (pos >= declared_end)                                                                   \
      goto resolve;                                                                            \
    rc = -1;                                                                                   \
    goto done;                                                                                 \
  } while (0)

int ad_c3d_params_parse(C3dParams *ps, AdC3dProcessor proc, const unsigned char *bytes,
                        size_t start, size_t declared_end, size_t end, char *why,
                        size_t why_size)
{
  Group *groups = NULL;
  size_t n_groups = 0, cap_groups = 0, cap = 0;
  int *gids = NULL;
  ps->proc = proc;
  ps->p = NULL;
  ps->n = 0;
  size_t pos = start + 4;
  int rc = 0;
  while (pos < end) {
    int nlen = (signed char)bytes[pos];
    if (nlen == 0)
      break;
    if (pos + 2 > end) {
      snprintf(why, why_size, "record at byte %zu runs past the end of the section", pos);
      BAD();
    }
    int gid = (signed char)bytes[pos + 1];
    size_t alen = (size_t)(nlen < 0 ? -nlen : nlen);
    size_t off_pos = pos + 2 + alen;
    if (gid == 0) {
      snprintf(why, why_size, "record at byte %zu has group id 0", pos);
      BAD();
    }
    if (off_pos + 2 > end) {
      snprintf(why, why_size, "the name of the record at byte %zu runs past the end of the section",
               pos);
      BAD();
    }
    for (size_t i = 0; i < alen; i++) {
      unsigned char ch = bytes[pos + 2 + i];
      if (ch < 0x20 || ch > 0x7e) {
        snprintf(why, why_size, "the name of the record at byte %zu has a non-printable byte",
                 pos);
        BAD();
      }
    }
    uint16_t off = ad_c3d_u16(proc, bytes + off_pos);
    size_t body = off_pos + 2;
    size_t next = off == 0 ? end : off_pos + off;
    if (next > end)
      next = end; /* the last record may leave its offset pointing past the section */
    if (gid < 0) {
      if (n_groups == cap_groups) {
        size_t nc = cap_groups ? cap_groups * 2 : 16;
        Group *ng = realloc(groups, nc * sizeof *ng);
        if (!ng) {
          rc = -2;
          goto done;
        }
        groups = ng, cap_groups = nc;
      }
      groups[n_groups].id = -gid;
      copy_name(groups[n_groups].name, sizeof groups[n_groups].name, bytes + pos + 2, alen);
      n_groups++;
    } else {
      if (body + 2 > end) {
        snprintf(why, why_size, "parameter at byte %zu runs past the end of the section", pos);
        BAD();
      }
      C3dParam p;
      memset(&p, 0, sizeof p);
      copy_name(p.name, sizeof p.name, bytes + pos + 2, alen);
      p.type = (signed char)bytes[body];
      p.n_dims = bytes[body + 1];
      if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4) {
        snprintf(why, why_size, "parameter %s (byte %zu) has an unknown type %d", p.name, pos,
                 p.type);
        BAD();
      }
      if (p.n_dims > 7 || body + 2 + (size_t)p.n_dims > end) {
        snprintf(why, why_size, "parameter %s (byte %zu) has a bad number of dimensions %d",
                 p.name, pos, p.n_dims);
        BAD();
      }
      size_t size = (size_t)(p.type < 0 ? 1 : p.type);
      for (int d = 0; d < p.n_dims; d++) {
        p.dims[d] = bytes[body + 2 + (size_t)d];
        size *= p.dims[d];
      }
      p.data = bytes + body + 2 + (size_t)p.n_dims;
      p.size = size;
      if ((size_t)(p.data - bytes) + size > end) {
        const char *group = "?";
        for (size_t g = 0; g < n_groups; g++)
          if (groups[g].id == gid)
            group = groups[g].name;
        snprintf(why, why_size, "the data of parameter %s:%s (byte %zu, %zu bytes) run past "
                 "byte %zu, the end of the section", group, p.name, pos, size, end);
        BAD();
      }
      if (ps->n == cap) {
        size_t nc = cap ? cap * 2 : 64;
        C3dParam *np = realloc(ps->p, nc * sizeof *np);
        int *ng = realloc(gids, nc * sizeof *ng);
        if (np)
          ps->p = np;
        if (ng)
          gids = ng;
        if (!np || !ng) {
          rc = -2;
          goto done;
        }
        cap = nc;
      }
      gids[ps->n] = gid;
      ps->p[ps->n++] = p;
    }
    if (off == 0)
      break;
    pos = next;
  }
resolve:
  /* Parameters name their group by id; groups may come after them. */
  for (size_t i = 0; i < ps->n; i++) {
    ps->p[i].group[0] = '\0';
    for (size_t g = 0; g < n_groups; g++)
      if (groups[g].id == gids[i])
        memcpy(ps->p[i].group, groups[g].name, sizeof ps->p[i].group);
  }
done:
  free(groups);
  free(gids);
  if (rc != 0)
    ad_c3d_params_free(ps);
  return rc;
}

void ad_c3d_params_free(C3dParams *ps)
{
  free(ps->p);
  ps->p = NULL;
  ps->n = 0;
}

const C3dParam *ad_c3d_param(const C3dParams *ps, const char *group, const char *name)
{
  for (size_t i = 0; i < ps->n; i++)
    if (strcasecmp(ps->p[i].group, group) == 0 && strcasecmp(ps->p[i].name, name) == 0)
      return &ps->p[i];
  return NULL;
}

size_t ad_c3d_param_count(const C3dParam *p)
{
  size_t n = 1;
  for (int d = p->type < 0 ? 1 : 0; d < p->n_dims; d++)
    n *= p->dims[d];
  if (p->type < 0 && p->n_dims == 0)
    n = 0;
  return n;
}

int ad_c3d_param_num(const C3dParams *ps, const C3dParam *p, size_t i, int as_unsigned,
                     double *v)
{
  if (p->type < 0 || i >= ad_c3d_param_count(p) || (i + 1) * (size_t)p->type > p->size)
    return -1;
  const unsigned char *d = p->data + i * (size_t)p->type;
  if (p->type == 1)
    *v = as_unsigned ? (double)d[0] : (double)(signed char)d[0];
  else if (p->type == 2) {
    uint16_t u = ad_c3d_u16(ps->proc, d);
    *v = as_unsigned ? (double)u : (double)(int16_t)u;
  } else
    *v = (double)ad_c3d_f32(ps->proc, d);
  return 0;
}

int ad_c3d_param_str(const C3dParam *p, size_t i, char *buf, size_t size)
{
  if (p->type != -1 || i >= ad_c3d_param_count(p) || size == 0)
    return -1;
  size_t len = p->n_dims == 0 ? 0 : p->dims[0];
  const unsigned char *s = p->data + i * len;
  while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\0'))
    len--;
  while (len > 0 && s[0] == ' ')
    s++, len--;
  size_t k = 0;
  for (size_t j = 0; j < len && k + 1 < size; j++)
    buf[k++] = (s[j] >= 0x20 && s[j] < 0x7f) ? (char)s[j] : '?';
  buf[k] = '\0';
  return 0;
}
