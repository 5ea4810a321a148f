/* protocol.c — the marker protocol: role → marker name, built in or read
 * from a CSV file like data/protocols/default.csv (see protocol.h).
 *
 * Pipeline position: the first thing the static trial needs.
 */
#include "armdyn/csv.h"
#include "armdyn/protocol.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const role_names[AD_MK_N_ROLES] = {
    "shoulder_centre", "elbow_lateral", "elbow_medial", "wrist_radial", "wrist_ulnar",
    "hand_radial",     "hand_ulnar",    "arm_1",        "arm_2",        "arm_3",
    "forearm_1",       "forearm_2",     "forearm_3",    "hand_1",       "hand_2",
    "hand_3"};

static const char *const default_markers[AD_MK_N_ROLES] = {
    "SHO", "ELL", "ELM", "WRR", "WRU", "MC2", "MC5", "UA1",
    "UA2", "UA3", "FA1", "FA2", "FA3", "HA1", "HA2", "HA3"};

const char *ad_protocol_segment_name(int segment)
{
  static const char *const names[3] = {"upper arm", "forearm", "hand"};
  return segment >= 0 && segment < 3 ? names[segment] : "unknown";
}

const char *ad_protocol_role_name(AdMarkerRole role)
{
  return role >= 0 && role < AD_MK_N_ROLES ? role_names[role] : "unknown";
}

int ad_protocol_n_markers(const AdProtocol *p, int segment)
{
  return segment >= 0 && segment < 3 ? 3 + p->n_extra[segment] : 0;
}

const char *ad_protocol_marker(const AdProtocol *p, int segment, int k)
{
  if (segment < 0 || segment > 2 || k < 0 || k >= ad_protocol_n_markers(p, segment))
    return "";
  return k < 3 ? p->name[AD_MK_DYNAMIC + 3 * segment + k] : p->extra[segment][k - 3];
}

AdProtocol ad_protocol_default(void)
{
  AdProtocol p;
  memset(&p, 0, sizeof p);
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    snprintf(p.name[r], sizeof p.name[r], "%s", default_markers[r]);
  return p;
}

/* Slots of the file's roles: the 16 of AdMarkerRole, then the optional
 * dynamic markers 4 … AD_SEG_MARKERS_MAX of each segment, then the thorax. */
enum {
  SLOT_EXTRA = AD_MK_N_ROLES,
  SLOT_THORAX = SLOT_EXTRA + 3 * (AD_SEG_MARKERS_MAX - 3),
  SLOT_N = SLOT_THORAX + AD_THX_N
};

static const char *const thorax_roles[AD_THX_N] = {"thorax_c7", "thorax_t8", "thorax_ij",
                                                   "thorax_px"};

enum { ROLE_UNKNOWN = -1, ROLE_BEYOND = -2 };

/* The k of a dynamic role "arm_k", "forearm_k", "hand_k" (k written in
 * decimal without a leading zero, k ≥ 4) of segment *seg, or 0. */
static long extra_number(const char *r, int *seg)
{
  static const char *const prefix[3] = {"arm_", "forearm_", "hand_"};
  for (int s = 0; s < 3; s++) {
    size_t l = strlen(prefix[s]);
    if (strncmp(r, prefix[s], l) != 0 || r[l] < '1' || r[l] > '9')
      continue;
    long k = 0;
    const char *c = r + l;
    for (; *c >= '0' && *c <= '9'; c++)
      if (k < 1000000) /* any longer number is beyond the limit too */
        k = 10 * k + (*c - '0');
    if (*c != '\0' || k < 4)
      return 0;
    *seg = s;
    return k;
  }
  return 0;
}

/* The slot of role name r; ROLE_UNKNOWN, or ROLE_BEYOND for a dynamic
 * marker numbered beyond AD_SEG_MARKERS_MAX. */
static int role_slot(const char *r)
{
  for (int q = 0; q < AD_MK_N_ROLES; q++)
    if (strcmp(r, role_names[q]) == 0)
      return q;
  for (int q = 0; q < AD_THX_N; q++)
    if (strcmp(r, thorax_roles[q]) == 0)
      return SLOT_THORAX + q;
  int s = 0;
  long k = extra_number(r, &s);
  if (k == 0)
    return ROLE_UNKNOWN;
  if (k > AD_SEG_MARKERS_MAX)
    return ROLE_BEYOND;
  return SLOT_EXTRA + s * (AD_SEG_MARKERS_MAX - 3) + (int)(k - 4);
}

/* 1 for a static role (the 7 landmarks and the thorax), 0 for a dynamic one. */
static int slot_static(int q)
{
  return q < AD_MK_DYNAMIC || q >= SLOT_THORAX;
}

static char *slot_name(AdProtocol *p, int q)
{
  if (q < AD_MK_N_ROLES)
    return p->name[q];
  if (q < SLOT_THORAX)
    return p->extra[(q - SLOT_EXTRA) / (AD_SEG_MARKERS_MAX - 3)]
                   [(q - SLOT_EXTRA) % (AD_SEG_MARKERS_MAX - 3)];
  return p->thorax[q - SLOT_THORAX];
}

/* The role name of slot q. */
static void slot_role(char *buf, size_t size, int q)
{
  static const char *const seg[3] = {"arm", "forearm", "hand"};
  if (q < AD_MK_N_ROLES)
    snprintf(buf, size, "%s", role_names[q]);
  else if (q < SLOT_THORAX)
    snprintf(buf, size, "%s_%d", seg[(q - SLOT_EXTRA) / (AD_SEG_MARKERS_MAX - 3)],
             4 + (q - SLOT_EXTRA) % (AD_SEG_MARKERS_MAX - 3));
  else
    snprintf(buf, size, "%s", thorax_roles[q - SLOT_THORAX]);
}

AdStatus ad_protocol_read(AdProtocol *out, const char *path, AdError *err)
{
  AdCsv *csv = NULL;
  AdStatus st = ad_csv_read(path, &csv, err);
  if (st != AD_OK)
    return st;
  int c_role, c_marker;
  if ((st = ad_csv_require(csv, "role", &c_role, err)) != AD_OK ||
      (st = ad_csv_require(csv, "marker", &c_marker, err)) != AD_OK) {
    ad_csv_free(csv);
    return st;
  }
  size_t n = ad_csv_n_rows(csv);
  AdProtocolRow *rows = malloc((n ? n : 1) * sizeof *rows);
  if (!rows) {
    ad_csv_free(csv);
    return ad_error_set(err, AD_ERR_NOMEM, "%s: out of memory", path);
  }
  for (size_t row = 0; row < n; row++) {
    rows[row].role = ad_csv_text(csv, row, (size_t)c_role);
    rows[row].marker = ad_csv_text(csv, row, (size_t)c_marker);
    rows[row].line = ad_csv_line(csv, row);
  }
  st = ad_protocol_from_rows(out, rows, n, path, err);
  free(rows);
  ad_csv_free(csv);
  return st;
}

static AdStatus fail_at(AdError *err, long line, AdStatus st)
{
  if (err && line > 0)
    err->line = line;
  return st;
}

AdStatus ad_protocol_from_rows(AdProtocol *out, const AdProtocolRow *rows, size_t n_rows,
                               const char *path, AdError *err)
{
  AdStatus st = AD_OK;
  AdProtocol p;
  memset(&p, 0, sizeof p);
  int seen[SLOT_N] = {0};
  long seen_line[SLOT_N] = {0};
  for (size_t row = 0; row < n_rows; row++) {
    const char *role = rows[row].role;
    const char *marker = rows[row].marker;
    long line = rows[row].line;
    if (strcmp(role, "shoulder_method") == 0) {
      if (strcmp(marker, "acromion") == 0 || strcmp(marker, "score") == 0) {
        p.shoulder_method =
            marker[0] == 's' ? AD_SHOULDER_CENTRE_SCORE : AD_SHOULDER_CENTRE_ACROMION;
        continue;
      }
      st = ad_error_set(err, AD_ERR_PARSE,
                        "%s:%ld: shoulder_method '%s' is not 'acromion' or 'score'", path, line,
                        marker);
      return fail_at(err, line, st);
    }
    int r = role_slot(role);
    if (r == ROLE_BEYOND)
      st = ad_error_set(err, AD_ERR_PARSE,
                        "%s:%ld: role '%s' is beyond the limit of %d markers per segment", path,
                        line, role, AD_SEG_MARKERS_MAX);
    else if (r < 0)
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: unknown marker role '%s'", path, line, role);
    else if (seen[r])
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: role '%s' given twice", path, line, role);
    else if (!*marker || strlen(marker) >= AD_MARKER_NAME_MAX)
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: marker name of '%s' is empty or too long",
                        path, line, role);
    if (st != AD_OK)
      return fail_at(err, line, st);
    /* One static and one dynamic role may share a marker, no more. */
    for (int q = 0; q < SLOT_N; q++)
      if (seen[q] && slot_static(q) == slot_static(r) && strcmp(slot_name(&p, q), marker) == 0) {
        char other[32];
        slot_role(other, sizeof other, q);
        st = ad_error_set(err, AD_ERR_PARSE,
                          "%s:%ld: marker '%s' already plays role '%s' (line %ld; a marker "
                          "may play one static and one dynamic role)",
                          path, line, marker, other, seen_line[q]);
        return fail_at(err, line, st);
      }
    snprintf(slot_name(&p, r), AD_MARKER_NAME_MAX, "%s", marker);
    seen[r] = 1;
    seen_line[r] = line;
  }
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    if (!seen[r])
      return ad_error_set(err, AD_ERR_PARSE, "%s: role '%s' has no marker", path, role_names[r]);
  static const char *const seg[3] = {"arm", "forearm", "hand"};
  for (int s = 0; s < 3; s++) {
    int base = SLOT_EXTRA + s * (AD_SEG_MARKERS_MAX - 3), k = 0;
    while (k < AD_SEG_MARKERS_MAX - 3 && seen[base + k])
      k++;
    p.n_extra[s] = k;
    for (int j = k; j < AD_SEG_MARKERS_MAX - 3; j++)
      if (seen[base + j])
        return fail_at(err, seen_line[base + j],
                       ad_error_set(err, AD_ERR_PARSE,
                                    "%s:%ld: role '%s_%d' given without '%s_%d'", path,
                                    seen_line[base + j], seg[s], j + 4, seg[s], k + 4));
  }
  int n_thx = 0;
  for (int q = 0; q < AD_THX_N; q++)
    n_thx += seen[SLOT_THORAX + q];
  if (n_thx != 0 && n_thx != AD_THX_N)
    return ad_error_set(err, AD_ERR_PARSE,
                        "%s: the thorax needs all four roles thorax_c7, thorax_t8, thorax_ij, "
                        "thorax_px (%d given)",
                        path, n_thx);
  p.have_thorax = n_thx == AD_THX_N;
  *out = p;
  return AD_OK;
}
