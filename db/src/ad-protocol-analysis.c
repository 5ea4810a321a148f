/* ad-protocol-analysis.c — a stored marker protocol as the analysis's
 * protocol (core protocol.h): each marker label with the role(s) it plays,
 * 3 to 8 dynamic markers per segment, optional thorax markers and the
 * shoulder-centre method (see ad-protocol.h).
 *
 * Pipeline position: between the store's protocol tables and
 * ad_analysis_run (ad-trial-analyse.c sets the options' protocol from the
 * trial's); the core's ad_protocol_from_rows checks the roles exactly as
 * it checks a protocol file of the CLI. */
#include "ad-db-private.h"
#include "ad-protocol.h"

#include <string.h>

/* The role a marker without analysis_role plays: k-th (1, 2…) marker of
 * its segment and kind among those without one (ad-protocol.h; the
 * default protocol's order). */
static const char *derived_role(const AdProtocolMarker *m, int k, char *buf, size_t size)
{
  static const char *const dyn_seg[3] = {"arm", "forearm", "hand"};
  static const char *const landmark[3][2] = {{"elbow_lateral", "elbow_medial"},
                                             {"wrist_radial", "wrist_ulnar"},
                                             {"hand_radial", "hand_ulnar"}};
  if (m->segment == AD_SEGMENT_TRUNK)
    return !m->dynamic && k == 1 ? "shoulder_centre" : NULL;
  if (m->dynamic) {
    if (k > AD_SEG_MARKERS_MAX)
      return NULL;
    g_snprintf(buf, size, "%s_%d", dyn_seg[m->segment], k);
    return buf;
  }
  return k <= 2 ? landmark[m->segment][k - 1] : NULL;
}

gboolean ad_marker_protocol_to_analysis(const AdMarkerProtocol *p, AdProtocol *out,
                                        GError **error)
{
  guint n = p->markers->len;
  AdProtocolRow *rows = g_new0(AdProtocolRow, 2 * (gsize)n + 1);
  gchar **owned = g_new0(gchar *, (gsize)n + 1);
  typedef char RoleBuf[32];
  RoleBuf *buf = g_new0(RoleBuf, (gsize)n + 1);
  int count[4][2] = {{0}};
  size_t nr = 0;
  for (guint i = 0; i < n; i++) {
    const AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, i);
    if (m->analysis_role) {
      /* one role, or a static and a dynamic one separated by a space */
      owned[i] = g_strdup(m->analysis_role);
      char *second = strchr(owned[i], ' ');
      if (second)
        *second++ = '\0';
      rows[nr++] = (AdProtocolRow){owned[i], m->label, (long)i + 1};
      if (second && *second)
        rows[nr++] = (AdProtocolRow){second, m->label, (long)i + 1};
    } else {
      int k = ++count[m->segment][m->dynamic ? 1 : 0];
      const char *r = derived_role(m, k, buf[i], sizeof buf[i]);
      if (r)
        rows[nr++] = (AdProtocolRow){r, m->label, (long)i + 1};
    }
  }
  g_autofree gchar *source = g_strdup_printf(_("marker protocol “%s”, marker"), p->name);
  AdError err;
  ad_error_clear(&err);
  AdStatus st = ad_protocol_from_rows(out, rows, nr, source, &err);
  for (guint i = 0; i < n; i++)
    g_free(owned[i]);
  g_free(owned);
  g_free(buf);
  g_free(rows);
  if (st != AD_OK) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, "%s", err.message);
    return FALSE;
  }
  out->shoulder_method = p->shoulder_method;
  return TRUE;
}

gboolean ad_marker_protocol_analysis_by_id(AdDb *db, gint64 protocol_id, AdProtocol *out,
                                           GError **error)
{
  g_autoptr(AdMarkerProtocol) p =
      protocol_id > 0 ? ad_marker_protocol_get(db, protocol_id, error)
                      : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, error);
  return p && ad_marker_protocol_to_analysis(p, out, error);
}
