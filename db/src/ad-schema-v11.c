/* ad-schema-v11.c — the SQL of the store's schema step 10 → 11: the 95 %
 * bands of an analysis' scalar results (issue 16). The list of every step
 * is ad_db_schema_step (ad-schema.c), the migration that runs it is in
 * ad-migrate.c.
 *
 * Every old step is kept verbatim (ad-schema.c says why): never edit a
 * step that has shipped; add a new one.
 */
#include "ad-db-private.h"
#include "ad-schema-steps.h"

/* Version 11: scalar bands. The per-frame bands are series of their own
 * ("<name>_lo", "<name>_hi" in analysis_series); a peak's band is not the
 * band at the peak's frame (the peak moves between Monte Carlo samples),
 * so an analysis with uncertainty keeps the bands of its scalars here:
 * "max <series>" and "min <series>" (the largest and smallest value of
 * each banded series over the analysed frames) and "workspace volume"
 * (ad-analysis-bands.c names them). value is the nominal figure, lo and
 * hi its band, in `unit`. An analysis without uncertainty, or one stored
 * before this version, has no rows: its peaks show no band. */
static const char schema_v11[] =
  "CREATE TABLE analysis_bands ("
  "  analysis_id INTEGER NOT NULL REFERENCES analyses (id) ON DELETE CASCADE,"
  "  name TEXT NOT NULL,"            /* e.g. "max elbow_flexion_moment" */
  "  unit TEXT NOT NULL,"            /* SI unit, e.g. "N.m", "m3" */
  "  value REAL NOT NULL,"
  "  lo REAL NOT NULL,"
  "  hi REAL NOT NULL CHECK (hi >= lo),"
  "  PRIMARY KEY (analysis_id, name)"
  ") STRICT, WITHOUT ROWID;";

/* ISO C limits string literals to 4095 characters: a step is a list. */
const char *const ad_schema_step_v11[] = {schema_v11, NULL};
