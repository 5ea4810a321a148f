/* ad-schema.c — the schema of the store, version by version: the SQL of
 * each step N-1 → N for versions 1 to 5, and the list of every step
 * (steps 6 to 9 are in ad-schema-v6-v9.c, 10 in ad-schema-v10.c, 11 in
 * ad-schema-v11.c; the migrations that run them are in ad-migrate.c).
 *
 * Every old step is kept verbatim: a migration from version k runs the
 * steps k+1 … AD_DB_SCHEMA_VERSION in order, and the tests build a file of
 * each old version by running the first steps only. Never edit a step that
 * has shipped; add a new one.
 *
 * Conventions: STRICT tables; every physical quantity carries its unit in
 * the column name (mass_kg, u_px, frame_rate_hz); times are UTC text
 * "YYYY-MM-DDTHH:MM:SSZ", dates "YYYY-MM-DD"; owned rows cascade on delete.
 */
#include "ad-db-private.h"
#include "ad-schema-steps.h"

/* Version 1: patients, sessions and the audit log. */
static const char schema_v1[] =
  "CREATE TABLE patients ("
  "  id INTEGER PRIMARY KEY,"
  "  name TEXT NOT NULL CHECK (length(name) > 0),"
  "  code TEXT,"
  /* ad_text_fold(name) '\n' ad_text_fold(code): kept by the API for search */
  "  search_key TEXT NOT NULL,"
  "  birth_date TEXT NOT NULL CHECK (birth_date GLOB '[0-9][0-9][0-9][0-9]-[0-1][0-9]-[0-3][0-9]'),"
  "  sex TEXT NOT NULL CHECK (sex IN ('F', 'M')),"
  "  mass_kg REAL NOT NULL CHECK (mass_kg > 0),"
  "  height_m REAL NOT NULL CHECK (height_m > 0),"
  "  dominant_side TEXT CHECK (dominant_side IN ('left', 'right')),"
  "  affected_side TEXT CHECK (affected_side IN ('left', 'right', 'both', 'none')),"
  "  diagnosis TEXT,"
  "  notes TEXT,"
  "  consent INTEGER NOT NULL CHECK (consent IN (0, 1)),"
  "  consent_date TEXT,"
  "  created_at TEXT NOT NULL,"
  "  updated_at TEXT NOT NULL"
  ") STRICT;"
  "CREATE INDEX patients_by_search_key ON patients (search_key);"
  "CREATE TABLE sessions ("
  "  id INTEGER PRIMARY KEY,"
  "  patient_id INTEGER NOT NULL REFERENCES patients (id) ON DELETE CASCADE,"
  "  session_date TEXT NOT NULL CHECK (session_date GLOB '[0-9][0-9][0-9][0-9]-[0-1][0-9]-[0-3][0-9]'),"
  "  workshop TEXT,"
  "  technician TEXT,"
  "  vehicle TEXT,"
  "  goal TEXT,"
  "  notes TEXT,"
  "  created_at TEXT NOT NULL,"
  "  updated_at TEXT NOT NULL"
  ") STRICT;"
  "CREATE INDEX sessions_by_patient ON sessions (patient_id, session_date);"
  "CREATE TABLE audit_log ("
  "  id INTEGER PRIMARY KEY,"
  "  at_utc TEXT NOT NULL,"
  "  actor TEXT NOT NULL,"
  "  action TEXT NOT NULL CHECK (action IN ('insert', 'update', 'delete')),"
  "  entity TEXT NOT NULL,"
  "  entity_id INTEGER NOT NULL,"
  "  detail TEXT"
  ") STRICT;"
  "CREATE INDEX audit_by_entity ON audit_log (entity, entity_id);";

/* Version 2: the measuring chain — marker protocols and cube definitions
 * as data, cameras and their DLT calibrations, trials with their videos,
 * and the digitised 2D points. */
static const char schema_v2_measuring[] =
  "CREATE TABLE marker_protocols ("
  "  id INTEGER PRIMARY KEY,"
  "  name TEXT NOT NULL UNIQUE,"
  "  description TEXT"
  ") STRICT;"
  "CREATE TABLE protocol_markers ("
  "  protocol_id INTEGER NOT NULL REFERENCES marker_protocols (id) ON DELETE CASCADE,"
  "  marker_index INTEGER NOT NULL CHECK (marker_index >= 0),"
  "  label TEXT NOT NULL,"
  "  segment TEXT NOT NULL CHECK (segment IN ('arm', 'forearm', 'hand', 'trunk')),"
  "  role TEXT NOT NULL CHECK (role IN ('static', 'dynamic')),"
  "  PRIMARY KEY (protocol_id, marker_index),"
  "  UNIQUE (protocol_id, label)"
  ") STRICT;"
  "CREATE TABLE cube_definitions ("
  "  id INTEGER PRIMARY KEY,"
  "  name TEXT NOT NULL UNIQUE,"
  "  description TEXT"
  ") STRICT;"
  "CREATE TABLE cube_points ("
  "  cube_id INTEGER NOT NULL REFERENCES cube_definitions (id) ON DELETE CASCADE,"
  "  point_index INTEGER NOT NULL CHECK (point_index >= 0),"
  "  label TEXT NOT NULL,"
  "  x_m REAL NOT NULL, y_m REAL NOT NULL, z_m REAL NOT NULL," /* cube frame */
  "  PRIMARY KEY (cube_id, point_index)"
  ") STRICT;"
  "CREATE TABLE cameras ("
  "  id INTEGER PRIMARY KEY,"
  "  session_id INTEGER NOT NULL REFERENCES sessions (id) ON DELETE CASCADE,"
  "  camera_index INTEGER NOT NULL CHECK (camera_index >= 0),"
  "  label TEXT,"
  "  width_px INTEGER CHECK (width_px > 0),"
  "  height_px INTEGER CHECK (height_px > 0),"
  "  UNIQUE (session_id, camera_index)"
  ") STRICT;"
  "CREATE TABLE calibrations ("
  "  id INTEGER PRIMARY KEY,"
  "  camera_id INTEGER NOT NULL REFERENCES cameras (id) ON DELETE CASCADE,"
  "  cube_id INTEGER REFERENCES cube_definitions (id),"
  "  image_path TEXT,"
  "  image_frame INTEGER CHECK (image_frame >= 0),"
  /* DLT L1..L11 (+ L12..L16 distortion, NULL when absent), REFERENCE §1;
   * units: L1-L3, L5-L7 px/m, L4, L8 px, L9-L11 1/m, L12.. per the terms */
  "  dlt_params BLOB NOT NULL CHECK (length(dlt_params) IN (88, 128)),"
  "  rms_residual_px REAL CHECK (rms_residual_px >= 0),"
  "  error_3d_mm REAL CHECK (error_3d_mm >= 0),"
  "  created_at TEXT NOT NULL"
  ") STRICT;"
  "CREATE INDEX calibrations_by_camera ON calibrations (camera_id);"
  "CREATE TABLE calibration_points ("
  "  calibration_id INTEGER NOT NULL REFERENCES calibrations (id) ON DELETE CASCADE,"
  "  point_index INTEGER NOT NULL CHECK (point_index >= 0)," /* index in the cube */
  "  u_px REAL NOT NULL, v_px REAL NOT NULL,"
  "  residual_px REAL CHECK (residual_px >= 0),"
  "  excluded INTEGER NOT NULL CHECK (excluded IN (0, 1)),"
  "  PRIMARY KEY (calibration_id, point_index)"
  ") STRICT, WITHOUT ROWID;"
  "CREATE TABLE trials ("
  "  id INTEGER PRIMARY KEY,"
  "  session_id INTEGER NOT NULL REFERENCES sessions (id) ON DELETE CASCADE,"
  "  kind TEXT NOT NULL CHECK (kind IN ('static', 'dynamic')),"
  "  label TEXT,"
  "  protocol_id INTEGER REFERENCES marker_protocols (id),"
  "  frame_rate_hz REAL NOT NULL CHECK (frame_rate_hz > 0),"
  "  frame_count INTEGER NOT NULL CHECK (frame_count >= 0),"
  "  notes TEXT,"
  "  created_at TEXT NOT NULL"
  ") STRICT;"
  "CREATE INDEX trials_by_session ON trials (session_id);"
  "CREATE TABLE trial_videos ("
  "  trial_id INTEGER NOT NULL REFERENCES trials (id) ON DELETE CASCADE,"
  "  camera_id INTEGER NOT NULL REFERENCES cameras (id) ON DELETE CASCADE,"
  "  video_path TEXT NOT NULL,"
  "  video_sha256 TEXT CHECK (video_sha256 GLOB '[0-9a-f]*' AND length(video_sha256) = 64),"
  /* frame of this video that shows trial frame 0 */
  "  sync_offset_frames INTEGER NOT NULL,"
  "  PRIMARY KEY (trial_id, camera_id)"
  ") STRICT, WITHOUT ROWID;";

static const char schema_v2_points[] =
  "CREATE INDEX trial_videos_by_camera ON trial_videos (camera_id);"
  "CREATE TABLE points ("
  "  trial_id INTEGER NOT NULL REFERENCES trials (id) ON DELETE CASCADE,"
  "  camera_id INTEGER NOT NULL REFERENCES cameras (id) ON DELETE CASCADE,"
  "  marker_index INTEGER NOT NULL CHECK (marker_index >= 0),"
  "  frame INTEGER NOT NULL CHECK (frame >= 0),"                    /* trial frame */
  "  u_px REAL, v_px REAL,"               /* image coordinates, NULL when occluded */
  "  source TEXT NOT NULL CHECK (source IN ('manual', 'tracked', 'predicted')),"
  "  occluded INTEGER NOT NULL CHECK (occluded IN (0, 1)),"
  "  CHECK (occluded = 1 OR (u_px IS NOT NULL AND v_px IS NOT NULL)),"
  "  PRIMARY KEY (trial_id, camera_id, marker_index, frame)"
  ") STRICT, WITHOUT ROWID;"
  "CREATE INDEX points_by_camera ON points (camera_id);";

static const char schema_v2_data[] =
  /* The default marker protocol of DESIGN §4: the 9 dynamic markers first
   * (the digitiser's order), then the static-only landmarks. */
  "INSERT INTO marker_protocols (id, name, description) VALUES (1, 'armdyn-default',"
  " 'DESIGN 4: 3 markers per segment, epicondyles, styloids, metacarpal heads');"
  "INSERT INTO protocol_markers (protocol_id, marker_index, label, segment, role) VALUES"
  " (1, 0, 'UA1', 'arm', 'dynamic'), (1, 1, 'UA2', 'arm', 'dynamic'),"
  " (1, 2, 'UA3', 'arm', 'dynamic'), (1, 3, 'FA1', 'forearm', 'dynamic'),"
  " (1, 4, 'FA2', 'forearm', 'dynamic'), (1, 5, 'FA3', 'forearm', 'dynamic'),"
  " (1, 6, 'HA1', 'hand', 'dynamic'), (1, 7, 'HA2', 'hand', 'dynamic'),"
  " (1, 8, 'HA3', 'hand', 'dynamic'), (1, 9, 'SHO', 'trunk', 'static'),"
  " (1, 10, 'ELL', 'arm', 'static'), (1, 11, 'ELM', 'arm', 'static'),"
  " (1, 12, 'WRR', 'forearm', 'static'), (1, 13, 'WRU', 'forearm', 'static'),"
  " (1, 14, 'MC2', 'hand', 'static'), (1, 15, 'MC5', 'hand', 'static');";

/* Version 3: analyses and their results, reports, and the technician's
 * recommendations on the session. */
static const char schema_v3[] =
  "ALTER TABLE sessions ADD COLUMN recommendations TEXT;"
  "CREATE TABLE analyses ("
  "  id INTEGER PRIMARY KEY,"
  "  trial_id INTEGER NOT NULL REFERENCES trials (id) ON DELETE CASCADE,"
  "  parameters TEXT NOT NULL,"      /* "key=value" lines, as the CLI options */
  "  engine_version TEXT NOT NULL,"
  "  created_at TEXT NOT NULL"
  ") STRICT;"
  "CREATE INDEX analyses_by_trial ON analyses (trial_id);"
  "CREATE TABLE analysis_series ("
  "  analysis_id INTEGER NOT NULL REFERENCES analyses (id) ON DELETE CASCADE,"
  "  name TEXT NOT NULL,"            /* e.g. "T12y1" */
  "  unit TEXT NOT NULL,"            /* SI unit of the samples, e.g. "N.m" */
  "  t0_s REAL NOT NULL,"
  "  rate_hz REAL NOT NULL CHECK (rate_hz > 0),"
  "  sample_count INTEGER NOT NULL CHECK (sample_count >= 0),"
  "  samples BLOB NOT NULL CHECK (length(samples) = 8 * sample_count)," /* float64 LE */
  "  PRIMARY KEY (analysis_id, name)"
  ") STRICT, WITHOUT ROWID;"
  "CREATE TABLE analysis_peaks ("
  "  analysis_id INTEGER NOT NULL REFERENCES analyses (id) ON DELETE CASCADE,"
  "  name TEXT NOT NULL,"            /* e.g. "peak elbow flexion torque" */
  "  unit TEXT NOT NULL,"
  "  value REAL NOT NULL,"           /* in `unit` */
  "  at_s REAL,"                     /* trial time of the peak, s */
  "  PRIMARY KEY (analysis_id, name)"
  ") STRICT, WITHOUT ROWID;"
  "CREATE TABLE reports ("
  "  id INTEGER PRIMARY KEY,"
  "  session_id INTEGER NOT NULL REFERENCES sessions (id) ON DELETE CASCADE,"
  "  file_path TEXT NOT NULL,"
  "  file_sha256 TEXT NOT NULL CHECK (file_sha256 GLOB '[0-9a-f]*' AND length(file_sha256) = 64),"
  "  created_at TEXT NOT NULL"
  ") STRICT;"
  "CREATE INDEX reports_by_session ON reports (session_id);";

/* Version 4: sorting the patient list by birth date or by latest session
 * without reading every patient (the list columns of UI.md besides the
 * name, which has its index since v1). The date of each patient's latest
 * session is kept on the patient by triggers, so cascades and every writer
 * keep it right; it is indexed in both directions because patients without
 * a session stay last either way. Each index costs file size and open-time
 * integrity checking, so the rarer sorts (diagnosis, updated) go without. */
static const char schema_v4[] =
  "ALTER TABLE patients ADD COLUMN last_session_date TEXT;"
  "UPDATE patients SET last_session_date ="
  "  (SELECT max(s.session_date) FROM sessions s WHERE s.patient_id = patients.id);"
  "CREATE TRIGGER sessions_insert_last AFTER INSERT ON sessions BEGIN"
  "  UPDATE patients SET last_session_date = (SELECT max(session_date) FROM sessions"
  "    WHERE patient_id = NEW.patient_id) WHERE id = NEW.patient_id; END;"
  "CREATE TRIGGER sessions_update_last AFTER UPDATE OF session_date, patient_id ON sessions BEGIN"
  "  UPDATE patients SET last_session_date = (SELECT max(session_date) FROM sessions"
  "    WHERE patient_id = patients.id) WHERE id IN (NEW.patient_id, OLD.patient_id); END;"
  "CREATE TRIGGER sessions_delete_last AFTER DELETE ON sessions BEGIN"
  "  UPDATE patients SET last_session_date = (SELECT max(session_date) FROM sessions"
  "    WHERE patient_id = OLD.patient_id) WHERE id = OLD.patient_id; END;"
  "CREATE INDEX patients_by_birth ON patients (birth_date, id);"
  "CREATE INDEX patients_by_last_session ON patients"
  "  (last_session_date IS NULL, last_session_date, id);"
  "CREATE INDEX patients_by_last_session_desc ON patients"
  "  (last_session_date IS NULL, last_session_date DESC, id DESC);";

/* Version 5: the search key also ignores punctuation (`obrien` finds
 * O'Brien, `annamaria` Anna-Maria): every patient is keyed again with the
 * folding of this version (ad_fold, registered on every connection). */
static const char schema_v5[] =
  "UPDATE patients SET search_key = ad_fold(name) || char(10) || ad_fold(code);";

/* ISO C limits string literals to 4095 characters: a step is a list. */
static const char *const step_v1[] = {schema_v1, NULL};
static const char *const step_v2[] = {schema_v2_measuring, schema_v2_points, schema_v2_data, NULL};
static const char *const step_v3[] = {schema_v3, NULL};
static const char *const step_v4[] = {schema_v4, NULL};
static const char *const step_v5[] = {schema_v5, NULL};

const char *const *ad_db_schema_step(int version)
{
  switch (version) {
  case 1: return step_v1;
  case 2: return step_v2;
  case 3: return step_v3;
  case 4: return step_v4;
  case 5: return step_v5;
  case 6: return ad_schema_step_v6;
  case 7: return ad_schema_step_v7;
  case 8: return ad_schema_step_v8;
  case 9: return ad_schema_step_v9;
  case 10: return ad_schema_step_v10;
  case 11: return ad_schema_step_v11;
  default: return NULL;
  }
}
