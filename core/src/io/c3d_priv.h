/* c3d_priv.h — private to core/src/io: the byte order of the three C3D
 * processor formats and the parameter table shared by c3d_read.c,
 * c3d_param.c and c3d_write.c. Not a public API. */
#ifndef ARMDYN_IO_C3D_PRIV_H
#define ARMDYN_IO_C3D_PRIV_H

#include <stddef.h>
#include <stdint.h>

#include "armdyn/c3d.h"

#define C3D_BLOCK 512u

/* Words of the file; the caller has checked that p[0..4) is in the buffer. */
uint16_t ad_c3d_u16(AdC3dProcessor proc, const unsigned char *p);
float ad_c3d_f32(AdC3dProcessor proc, const unsigned char *p);

/* One parameter of the parameter section; data points into the file buffer. */
typedef struct {
  char group[40];
  char name[40];
  int type;                  /* -1 char, 1 byte, 2 int16, 4 float */
  int n_dims;
  unsigned dims[7];
  const unsigned char *data;
  size_t size;               /* bytes of data: |type| × Π dims */
} C3dParam;

typedef struct {
  AdC3dProcessor proc;
  C3dParam *p;
  size_t n;
} C3dParams;

/* Parses the parameter section bytes[start..end) (the 4-byte block header
 * included); declared_end is where its block count says it ends. On error writes the reason into why[0..why_size) and returns -1;
 * -2 when out of memory. */
int ad_c3d_params_parse(C3dParams *ps, AdC3dProcessor proc, const unsigned char *bytes,
                        size_t start, size_t declared_end, size_t end, char *why,
                        size_t why_size);
void ad_c3d_params_free(C3dParams *ps);

/* The parameter GROUP:NAME (case-insensitive), or NULL. */
const C3dParam *ad_c3d_param(const C3dParams *ps, const char *group, const char *name);

/* Number of values (numbers, or strings for a char parameter). */
size_t ad_c3d_param_count(const C3dParam *p);

/* Value i as a double (int16 read as signed unless as_unsigned); 0 on
 * success, -1 when i is out of range or the parameter is a string. */
int ad_c3d_param_num(const C3dParams *ps, const C3dParam *p, size_t i, int as_unsigned,
                     double *v);

/* String i of a char parameter, trimmed of spaces and NULs, into buf; 0 on
 * success, -1 when out of range or not a char parameter. */
int ad_c3d_param_str(const C3dParam *p, size_t i, char *buf, size_t size);

/* The reader's state, shared by c3d_read.c, c3d_data.c and c3d_labels.c. */
typedef struct {
  const unsigned char *b;
  size_t len;
  const char *name;
  AdError *err;
  C3dParams ps;
  AdC3d *c;
} Reader;

/* AD_ERR_NOMEM naming the file. */
AdStatus ad_c3d_nomem(Reader *r);
/* AD_ERR_PARSE naming the file and the section: "<fmt><why>". */
AdStatus ad_c3d_fail(Reader *r, const char *section, const char *fmt, const char *why);
/* c3d_data.c: the points and analog samples from block data_block into
 * r->c (its counts set from the header), analog_total samples a frame. */
AdStatus ad_c3d_read_data(Reader *r, size_t data_block, size_t analog_total);
/* Value i of GROUP:NAME as a finite double, else dflt. */
double ad_c3d_num_or(Reader *r, const char *group, const char *name, size_t i, int uns,
                     double dflt);
/* The same for a count or block number: a whole number in [0, 2^32), else dflt. */
double ad_c3d_count_or(Reader *r, const char *group, const char *name, size_t i, double dflt);
/* n strings of GROUP:NAME (continued by NAME2 …) in one allocation; -1 when out of memory. */
int ad_c3d_read_strings(Reader *r, const char *group, const char *name, size_t n, char ***out);
/* The events into r->c (EVENT group, else the header's). */
AdStatus ad_c3d_read_events(Reader *r);

#endif
