/* ad-schema-v10.c — the SQL of the store's schema step 9 → 10: the
 * calibration control points the technician skipped (hidden on that
 * camera: excluded without a click) are kept, with a saved calibration and
 * with the assistant's draft, so that reopening the session shows them
 * skipped instead of offering them again as the next point. The list of
 * every step is ad_db_schema_step (ad-schema.c), the migration that runs it
 * is in ad-migrate.c.
 *
 * Every old step is kept verbatim (ad-schema.c says why): never edit a
 * step that has shipped; add a new one.
 */
#include "ad-db-private.h"
#include "ad-schema-steps.h"

/* Version 10: skipped calibration points. calibration_points and
 * calibration_draft_points need a position (u_px, v_px NOT NULL), so a
 * skipped point has a table of its own: a point index of the cube that the
 * calibration (or the draft) left out unclicked. A point is either clicked
 * (calibration_points, excluded or not) or skipped, never both
 * (ad_calibration_add and ad_calibration_draft_save). */
static const char schema_v10[] =
  "CREATE TABLE calibration_skipped_points ("
  "  calibration_id INTEGER NOT NULL REFERENCES calibrations (id) ON DELETE CASCADE,"
  "  point_index INTEGER NOT NULL CHECK (point_index >= 0)," /* index in the cube */
  "  PRIMARY KEY (calibration_id, point_index)"
  ") STRICT, WITHOUT ROWID;"
  "CREATE TABLE calibration_draft_skipped ("
  "  session_id INTEGER NOT NULL,"
  "  camera_index INTEGER NOT NULL,"
  "  point_index INTEGER NOT NULL CHECK (point_index >= 0),"
  "  PRIMARY KEY (session_id, camera_index, point_index),"
  "  FOREIGN KEY (session_id, camera_index) REFERENCES calibration_drafts"
  "    (session_id, camera_index) ON DELETE CASCADE"
  ") STRICT, WITHOUT ROWID;";

/* ISO C limits string literals to 4095 characters: a step is a list. */
const char *const ad_schema_step_v10[] = {schema_v10, NULL};
