/* protocol.c — the marker protocol: role → marker name, built in or read
 * from a CSV file like data/protocols/default.csv (see protocol.h).
 *
 * Pipeline position: the first thing the static trial needs.
 */
#include "armdyn/csv.h"
#include "armdyn/protocol.h"

#include <stdio.h>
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

AdProtocol ad_protocol_default(void)
{
  AdProtocol p;
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    snprintf(p.name[r], sizeof p.name[r], "%s", default_markers[r]);
  return p;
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
  AdProtocol p;
  int seen[AD_MK_N_ROLES] = {0};
  for (size_t row = 0; row < ad_csv_n_rows(csv); row++) {
    const char *role = ad_csv_text(csv, row, (size_t)c_role);
    const char *marker = ad_csv_text(csv, row, (size_t)c_marker);
    long line = ad_csv_line(csv, row);
    int r = 0;
    while (r < AD_MK_N_ROLES && strcmp(role, role_names[r]) != 0)
      r++;
    if (r == AD_MK_N_ROLES)
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: unknown marker role '%s'", path, line, role);
    else if (seen[r])
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: role '%s' given twice", path, line, role);
    else if (!*marker || strlen(marker) >= AD_MARKER_NAME_MAX)
      st = ad_error_set(err, AD_ERR_PARSE, "%s:%ld: marker name of '%s' is empty or too long",
                        path, line, role);
    if (st != AD_OK) {
      if (err)
        err->line = line;
      ad_csv_free(csv);
      return st;
    }
    for (int q = 0; q < AD_MK_N_ROLES; q++)
      if (seen[q] && strcmp(p.name[q], marker) == 0) {
        if (err)
          err->line = line;
        ad_csv_free(csv);
        return ad_error_set(err, AD_ERR_PARSE, "%s:%ld: marker '%s' already plays role '%s'",
                            path, line, marker, role_names[q]);
      }
    snprintf(p.name[r], sizeof p.name[r], "%s", marker);
    seen[r] = 1;
  }
  ad_csv_free(csv);
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    if (!seen[r])
      return ad_error_set(err, AD_ERR_PARSE, "%s: role '%s' has no marker", path, role_names[r]);
  *out = p;
  return AD_OK;
}
