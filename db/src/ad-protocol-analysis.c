/* ad-protocol-analysis.c — a stored marker protocol as the analysis's
 * protocol (core protocol.h): each marker label with the role(s) it plays,
 * 3 to 32 (AD_SEG_MARKERS_MAX) dynamic markers per segment, optional
 * thorax markers and the shoulder-centre method (see ad-protocol.h).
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
    /* beyond AD_SEG_MARKERS_MAX too: refused by ad_protocol_from_rows */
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

/* ---- a protocol file into the store ------------------------------------ */

static AdSegment role_segment(const char *role)
{
  if (g_str_has_prefix(role, "elbow_") || g_str_has_prefix(role, "arm_"))
    return AD_SEGMENT_ARM;
  if (g_str_has_prefix(role, "wrist_") || g_str_has_prefix(role, "forearm_"))
    return AD_SEGMENT_FOREARM;
  if (g_str_has_prefix(role, "hand_"))
    return AD_SEGMENT_HAND;
  return AD_SEGMENT_TRUNK; /* shoulder_centre, thorax_… */
}

/* Every (role, marker) of p, static roles first (the default's order). */
static GPtrArray *protocol_pairs(const AdProtocol *p)
{
  GPtrArray *pairs = g_ptr_array_new_with_free_func(g_free);
  for (int r = 0; r < AD_MK_DYNAMIC; r++) {
    g_ptr_array_add(pairs, g_strdup(ad_protocol_role_name((AdMarkerRole)r)));
    g_ptr_array_add(pairs, g_strdup(p->name[r]));
  }
  static const char *const seg[3] = {"arm", "forearm", "hand"};
  for (int s = 0; s < 3; s++)
    for (int k = 0; k < ad_protocol_n_markers(p, s); k++) {
      g_ptr_array_add(pairs, g_strdup_printf("%s_%d", seg[s], k + 1));
      g_ptr_array_add(pairs, g_strdup(ad_protocol_marker(p, s, k)));
    }
  static const char *const thx[AD_THX_N] = {"thorax_c7", "thorax_t8", "thorax_ij", "thorax_px"};
  for (int k = 0; p->have_thorax && k < AD_THX_N; k++) {
    g_ptr_array_add(pairs, g_strdup(thx[k]));
    g_ptr_array_add(pairs, g_strdup(p->thorax[k]));
  }
  return pairs;
}

static gboolean same_protocol(const AdProtocol *a, const AdProtocol *b)
{
  g_autoptr(GPtrArray) x = protocol_pairs(a);
  g_autoptr(GPtrArray) y = protocol_pairs(b);
  gboolean same = x->len == y->len && a->shoulder_method == b->shoulder_method;
  for (guint i = 0; same && i < x->len; i++)
    same = strcmp(x->pdata[i], y->pdata[i]) == 0;
  return same;
}

gint64 ad_marker_protocol_store(AdDb *db, const char *name, const AdProtocol *p, GError **error)
{
  GError *local = NULL;
  g_autoptr(AdMarkerProtocol) old = ad_marker_protocol_get_by_name(db, name, &local);
  if (old) {
    AdProtocol q;
    if (ad_marker_protocol_to_analysis(old, &q, NULL) && same_protocol(&q, p))
      return old->id;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("A different marker protocol called “%s” is stored already."), name);
    return 0;
  }
  if (!g_error_matches(local, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND)) {
    g_propagate_error(error, local);
    return 0;
  }
  g_clear_error(&local);
  g_autoptr(GPtrArray) pairs = protocol_pairs(p);
  g_autoptr(AdMarkerProtocol) mp = ad_marker_protocol_new(name);
  mp->shoulder_method = p->shoulder_method;
  for (guint i = 0; i < pairs->len; i += 2) {
    const char *role = pairs->pdata[i], *label = pairs->pdata[i + 1];
    gboolean dynamic = !g_str_has_prefix(role, "thorax_") && g_strrstr(role, "_") &&
                       g_ascii_isdigit(role[strlen(role) - 1]);
    AdProtocolMarker *same = NULL;
    for (guint j = 0; j < mp->markers->len; j++)
      if (strcmp(g_array_index(mp->markers, AdProtocolMarker, j).label, label) == 0)
        same = &g_array_index(mp->markers, AdProtocolMarker, j);
    if (same) { /* one static and one dynamic role (protocol.h) */
      gchar *both = g_strdup_printf("%s %s", same->analysis_role, role);
      g_free(same->analysis_role);
      same->analysis_role = both;
      same->dynamic = same->dynamic || dynamic;
      continue;
    }
    ad_marker_protocol_add_marker(mp, (int)mp->markers->len, label, role_segment(role), dynamic);
    ad_marker_protocol_set_role(mp, role);
  }
  /* thorax markers are followed in the dynamic trial */
  for (guint j = 0; j < mp->markers->len; j++) {
    AdProtocolMarker *m = &g_array_index(mp->markers, AdProtocolMarker, j);
    if (g_str_has_prefix(m->analysis_role, "thorax_"))
      m->dynamic = TRUE;
  }
  return ad_marker_protocol_add(db, mp, error);
}

gboolean ad_trial_set_protocol(AdDb *db, gint64 trial_id, gint64 protocol_id, GError **error)
{
  if (!ad_db_begin(db, error))
    return FALSE;
  sqlite3_stmt *st = ad_db_stmt(db, "UPDATE trials SET protocol_id = ?2 WHERE id = ?1"
                                    " AND EXISTS (SELECT 1 FROM marker_protocols WHERE id = ?2)",
                                error);
  gboolean ok = st != NULL;
  if (ok) {
    sqlite3_bind_int64(st, 1, trial_id);
    sqlite3_bind_int64(st, 2, protocol_id);
    ok = ad_db_step_done(db, st, error, _("saving the trial's protocol"));
  }
  if (ok && sqlite3_changes(db->conn) == 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND,
                _("There is no trial %lld or no marker protocol %lld."), (long long)trial_id,
                (long long)protocol_id);
    ok = FALSE;
  }
  if (ok)
    ok = ad_db_audit(db, "update", "trial", trial_id, "protocol", error);
  return ad_db_end(db, ok, error);
}
