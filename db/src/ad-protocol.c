/* ad-protocol.c — marker protocols and cube definitions as data. */
#include "ad-db-private.h"
#include "ad-protocol.h"

#include <math.h>

static const char *segment_names[] = {"arm", "forearm", "hand", "trunk"};

static void marker_clear(gpointer data)
{
  g_free(((AdProtocolMarker *)data)->label);
  g_free(((AdProtocolMarker *)data)->analysis_role);
}

AdMarkerProtocol *ad_marker_protocol_new(const char *name)
{
  AdMarkerProtocol *p = g_new0(AdMarkerProtocol, 1);
  p->name = g_strdup(name);
  p->markers = g_array_new(FALSE, TRUE, sizeof(AdProtocolMarker));
  g_array_set_clear_func(p->markers, marker_clear);
  return p;
}

void ad_marker_protocol_free(AdMarkerProtocol *p)
{
  if (!p)
    return;
  g_free(p->name);
  g_free(p->description);
  g_array_unref(p->markers);
  g_free(p);
}

void ad_marker_protocol_add_marker(AdMarkerProtocol *p, int index, const char *label,
                                   AdSegment segment, gboolean dynamic)
{
  AdProtocolMarker m = {index, g_strdup(label), segment, dynamic, NULL};
  g_array_append_val(p->markers, m);
}

void ad_marker_protocol_set_role(AdMarkerProtocol *p, const char *analysis_role)
{
  g_return_if_fail(p->markers->len > 0);
  AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, p->markers->len - 1);
  g_free(m->analysis_role);
  m->analysis_role = g_strdup(analysis_role);
}

/* Maps SQLite's UNIQUE / CHECK failures to a message about the data. */
static gboolean invalid_if_constraint(GError **error, const char *what, const char *name)
{
  if (error && *error && (*error)->code == AD_DB_ERROR_CONSTRAINT) {
    g_clear_error(error);
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("%s %s: a name, index or label is used twice, or a value is out of range."),
                what, name);
  }
  return FALSE;
}
/* Inserts the (name, description) head row of a protocol or a cube with
 * `sql`; returns its id, or 0 with error set. Inside the caller's
 * transaction. */
static gint64 insert_named(AdDb *db, const char *sql, const char *name, const char *description,
                           const char *what, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, sql, error);
  if (!st)
    return 0;
  ad_db_bind_text(st, 1, name);
  ad_db_bind_text(st, 2, description);
  if (!ad_db_step_done(db, st, error, what))
    return 0;
  return sqlite3_last_insert_rowid(db->conn);
}


gint64 ad_marker_protocol_add(AdDb *db, AdMarkerProtocol *p, GError **error)
{
  if (!ad_db_check_text(p->name, TRUE, _("Protocol name"), error))
    return 0;
  for (guint i = 0; i < p->markers->len; i++) {
    const AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, i);
    if (m->index < 0 || m->segment < AD_SEGMENT_ARM || m->segment > AD_SEGMENT_TRUNK ||
        !ad_db_check_text(m->label, TRUE, _("Marker label"), NULL)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Marker %u of protocol %s: needs an index >= 0, a label and a segment."),
                  i + 1, p->name);
      return 0;
    }
  }
  if (!ad_db_begin(db, error))
    return 0;
  gint64 id = insert_named(db, "INSERT INTO marker_protocols (name, description) VALUES (?1, ?2)",
                           p->name, p->description, _("saving the protocol"), error);
  gboolean ok = id > 0;
  if (ok && p->shoulder_method == AD_SHOULDER_CENTRE_SCORE) {
    sqlite3_stmt *st = ad_db_stmt(db, "UPDATE marker_protocols SET shoulder_method = 'score'"
                                      " WHERE id = ?1", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      ok = ad_db_step_done(db, st, error, _("saving the protocol"));
    }
  }
  for (guint i = 0; ok && i < p->markers->len; i++) {
    const AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, i);
    sqlite3_stmt *st = ad_db_stmt(db, "INSERT INTO protocol_markers (protocol_id, marker_index, label, segment,"
                        " role, analysis_role) VALUES (?1, ?2, ?3, ?4, ?5, ?6)", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      sqlite3_bind_int(st, 2, m->index);
      ad_db_bind_text(st, 3, m->label);
      ad_db_bind_text(st, 4, segment_names[m->segment]);
      ad_db_bind_text(st, 5, m->dynamic ? "dynamic" : "static");
      ad_db_bind_text(st, 6, m->analysis_role);
      ok = ad_db_step_done(db, st, error, _("saving the protocol's markers"));
    }
  }
  if (ok)
    ok = ad_db_audit(db, "insert", "marker_protocol", id, p->name, error);
  if (!ok)
    invalid_if_constraint(error, _("Protocol"), p->name);
  if (!ad_db_end(db, ok, error))
    return 0;
  p->id = id;
  return id;
}

AdMarkerProtocol *ad_marker_protocol_get(AdDb *db, gint64 id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT name FROM marker_protocols WHERE id = ?1", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, id);
  int rc = sqlite3_step(st);
  gchar *name = rc == SQLITE_ROW ? ad_db_column_text(st, 0) : NULL;
  if (rc == SQLITE_DONE)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND,
                _("There is no marker protocol %lld."), (long long)id);
  else if (rc != SQLITE_ROW)
    ad_db_fail(db, error, _("reading the protocol"));
  sqlite3_reset(st);
  AdMarkerProtocol *p = name ? ad_marker_protocol_get_by_name(db, name, error) : NULL;
  g_free(name);
  return p;
}

AdMarkerProtocol *ad_marker_protocol_get_by_name(AdDb *db, const char *name, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, description, shoulder_method FROM marker_protocols"
                                " WHERE name = ?1",
                                error);
  if (!st)
    return NULL;
  ad_db_bind_text(st, 1, name);
  int rc = sqlite3_step(st);
  if (rc != SQLITE_ROW) {
    if (rc == SQLITE_DONE)
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no marker protocol %s."),
                  name);
    else
      ad_db_fail(db, error, _("reading the protocol"));
    sqlite3_reset(st);
    return NULL;
  }
  AdMarkerProtocol *p = ad_marker_protocol_new(name);
  p->id = sqlite3_column_int64(st, 0);
  p->description = ad_db_column_text(st, 1);
  p->shoulder_method = g_strcmp0((const char *)sqlite3_column_text(st, 2), "score") == 0
                           ? AD_SHOULDER_CENTRE_SCORE
                           : AD_SHOULDER_CENTRE_ACROMION;
  sqlite3_reset(st);
  st = ad_db_stmt(db, "SELECT marker_index, label, segment, role, analysis_role FROM protocol_markers"
                      " WHERE protocol_id = ?1 ORDER BY marker_index", error);
  if (!st) {
    ad_marker_protocol_free(p);
    return NULL;
  }
  sqlite3_bind_int64(st, 1, p->id);
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    const char *seg = (const char *)sqlite3_column_text(st, 2);
    AdSegment s = AD_SEGMENT_ARM;
    for (int i = 0; i < 4; i++)
      if (g_strcmp0(seg, segment_names[i]) == 0)
        s = (AdSegment)i;
    ad_marker_protocol_add_marker(p, sqlite3_column_int(st, 0),
                                  (const char *)sqlite3_column_text(st, 1), s,
                                  g_strcmp0((const char *)sqlite3_column_text(st, 3), "dynamic") == 0);
    ad_marker_protocol_set_role(p, (const char *)sqlite3_column_text(st, 4));
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("reading the protocol's markers"));
    g_clear_pointer(&p, ad_marker_protocol_free);
  }
  return p;
}

/* ---- cubes ------------------------------------------------------------- */

static void cube_point_clear(gpointer data)
{
  g_free(((AdCubePoint *)data)->label);
}

AdCubeDefinition *ad_cube_definition_new(const char *name)
{
  AdCubeDefinition *c = g_new0(AdCubeDefinition, 1);
  c->name = g_strdup(name);
  c->points = g_array_new(FALSE, TRUE, sizeof(AdCubePoint));
  g_array_set_clear_func(c->points, cube_point_clear);
  return c;
}

void ad_cube_definition_free(AdCubeDefinition *c)
{
  if (!c)
    return;
  g_free(c->name);
  g_free(c->description);
  g_array_unref(c->points);
  g_free(c);
}

void ad_cube_definition_add_point(AdCubeDefinition *c, int index, const char *label, double x_m,
                                  double y_m, double z_m)
{
  AdCubePoint p = {index, g_strdup(label), x_m, y_m, z_m};
  g_array_append_val(c->points, p);
}

gint64 ad_cube_definition_add(AdDb *db, AdCubeDefinition *c, GError **error)
{
  if (!ad_db_check_text(c->name, TRUE, _("Cube name"), error))
    return 0;
  if (c->points->len < 6) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("Cube %s: a DLT calibration needs at least 6 control points, not %u."), c->name,
                c->points->len);
    return 0;
  }
  for (guint i = 0; i < c->points->len; i++) {
    const AdCubePoint *p = &g_array_index(c->points, AdCubePoint, i);
    if (p->index < 0 || !isfinite(p->x_m) || !isfinite(p->y_m) || !isfinite(p->z_m)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Cube %s, point %u: needs an index >= 0 and finite coordinates in metres."),
                  c->name, i + 1);
      return 0;
    }
  }
  if (!ad_db_begin(db, error))
    return 0;
  gint64 id = insert_named(db, "INSERT INTO cube_definitions (name, description) VALUES (?1, ?2)",
                           c->name, c->description, _("saving the cube"), error);
  gboolean ok = id > 0;
  for (guint i = 0; ok && i < c->points->len; i++) {
    const AdCubePoint *p = &g_array_index(c->points, AdCubePoint, i);
    sqlite3_stmt *st = ad_db_stmt(db, "INSERT INTO cube_points (cube_id, point_index, label, x_m, y_m, z_m)"
                        " VALUES (?1, ?2, ?3, ?4, ?5, ?6)", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      sqlite3_bind_int(st, 2, p->index);
      ad_db_bind_text(st, 3, p->label ? p->label : "");
      sqlite3_bind_double(st, 4, p->x_m);
      sqlite3_bind_double(st, 5, p->y_m);
      sqlite3_bind_double(st, 6, p->z_m);
      ok = ad_db_step_done(db, st, error, _("saving the cube's points"));
    }
  }
  if (ok)
    ok = ad_db_audit(db, "insert", "cube_definition", id, c->name, error);
  if (!ok)
    invalid_if_constraint(error, _("Cube"), c->name);
  if (!ad_db_end(db, ok, error))
    return 0;
  c->id = id;
  return id;
}

AdCubeDefinition *ad_cube_definition_get_by_name(AdDb *db, const char *name, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, description FROM cube_definitions WHERE name = ?1",
                                error);
  if (!st)
    return NULL;
  ad_db_bind_text(st, 1, name);
  int rc = sqlite3_step(st);
  if (rc != SQLITE_ROW) {
    if (rc == SQLITE_DONE)
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no cube %s."), name);
    else
      ad_db_fail(db, error, _("reading the cube"));
    sqlite3_reset(st);
    return NULL;
  }
  AdCubeDefinition *c = ad_cube_definition_new(name);
  c->id = sqlite3_column_int64(st, 0);
  c->description = ad_db_column_text(st, 1);
  sqlite3_reset(st);
  st = ad_db_stmt(db, "SELECT point_index, label, x_m, y_m, z_m FROM cube_points"
                      " WHERE cube_id = ?1 ORDER BY point_index", error);
  if (!st) {
    ad_cube_definition_free(c);
    return NULL;
  }
  sqlite3_bind_int64(st, 1, c->id);
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    ad_cube_definition_add_point(c, sqlite3_column_int(st, 0),
                                 (const char *)sqlite3_column_text(st, 1),
                                 sqlite3_column_double(st, 2), sqlite3_column_double(st, 3),
                                 sqlite3_column_double(st, 4));
  sqlite3_reset(st);
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("reading the cube's points"));
    g_clear_pointer(&c, ad_cube_definition_free);
  }
  return c;
}
