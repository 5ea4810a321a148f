/* ad-schema-v6-v9.c — the SQL of the store's schema steps 5 → 6 … 8 → 9:
 * work in progress kept (v6), a trial's analysis settings (v7), imported
 * 3D markers (v8) and real marker trials in the application (v9). The
 * list of every step is ad_db_schema_step (ad-schema.c), the migrations
 * that run them are in ad-migrate.c.
 *
 * Every old step is kept verbatim (ad-schema.c says why): never edit a
 * step that has shipped; add a new one.
 */
#include "ad-db-private.h"
#include "ad-schema-steps.h"

/* Version 6: the digitiser's and the calibration assistant's work in
 * progress survives a restart.
 * - points.uncertain: a position the tracker offered with low confidence,
 *   kept for review (listed, reachable with one key) but not a
 *   measurement: reconstruction and reports never read it (ad_points_get
 *   leaves it out; ad_points_get_all gives it to the digitiser). Accepting
 *   or re-clicking it replaces the row. Always a 'tracked', not occluded,
 *   position.
 * - calibration_drafts / calibration_draft_points: every click of the
 *   calibration assistant, kept the moment it is made, before the camera
 *   has the 6 points a calibration needs. A draft is newer than the
 *   session's calibrations: saving a calibration removes the session's
 *   drafts (ad_session_save_calibration). Keyed by camera index, as the
 *   camera row may not exist yet. */
static const char schema_v6[] =
  "ALTER TABLE points ADD COLUMN uncertain INTEGER NOT NULL DEFAULT 0"
  "  CHECK (uncertain IN (0, 1) AND (uncertain = 0 OR (occluded = 0 AND source = 'tracked')));"
  "CREATE TABLE calibration_drafts ("
  "  session_id INTEGER NOT NULL REFERENCES sessions (id) ON DELETE CASCADE,"
  "  camera_index INTEGER NOT NULL CHECK (camera_index >= 0),"
  "  image_path TEXT,"                       /* the video or picture clicked on */
  "  image_frame INTEGER CHECK (image_frame >= 0),"
  "  updated_at TEXT NOT NULL,"
  "  PRIMARY KEY (session_id, camera_index)"
  ") STRICT, WITHOUT ROWID;"
  "CREATE TABLE calibration_draft_points ("
  "  session_id INTEGER NOT NULL,"
  "  camera_index INTEGER NOT NULL,"
  "  point_index INTEGER NOT NULL CHECK (point_index >= 0)," /* index in the cube */
  "  u_px REAL NOT NULL, v_px REAL NOT NULL,"
  "  excluded INTEGER NOT NULL CHECK (excluded IN (0, 1)),"
  "  PRIMARY KEY (session_id, camera_index, point_index),"
  "  FOREIGN KEY (session_id, camera_index) REFERENCES calibration_drafts"
  "    (session_id, camera_index) ON DELETE CASCADE"
  ") STRICT, WITHOUT ROWID;";

/* Version 7: a trial's analysis settings for real marker trials (issue 10),
 * which the GUI's Analyse applies (ad-trial-settings.c): the mass held in
 * the hand, a measured hand-load file (force and moment over time,
 * hand_load.h; its path and digest when chosen), the shoulder model
 * (moving with its marker, or fixed as in the paper), the lab's up and
 * forward axes and a time window. A trial without a row has the defaults
 * (no load, moving shoulder, +z up, +x forward, the whole trial). */
static const char schema_v7[] =
  "CREATE TABLE trial_settings ("
  "  trial_id INTEGER PRIMARY KEY REFERENCES trials (id) ON DELETE CASCADE,"
  "  hand_mass_kg REAL NOT NULL DEFAULT 0 CHECK (hand_mass_kg >= 0 AND hand_mass_kg <= 50),"
  "  hand_load_path TEXT CHECK (hand_load_path IS NULL OR length(hand_load_path) > 0),"
  "  hand_load_sha256 TEXT CHECK (hand_load_sha256 GLOB '[0-9a-f]*'"
  "    AND length(hand_load_sha256) = 64),"
  "  shoulder TEXT NOT NULL DEFAULT 'moving' CHECK (shoulder IN ('moving', 'fixed')),"
  "  lab_up TEXT NOT NULL DEFAULT '+z'"
  "    CHECK (lab_up IN ('+x', '-x', '+y', '-y', '+z', '-z')),"
  "  lab_forward TEXT NOT NULL DEFAULT '+x'"
  "    CHECK (lab_forward IN ('+x', '-x', '+y', '-y', '+z', '-z')),"
  "  from_s REAL,"                   /* s, NULL = from the start */
  "  to_s REAL,"                     /* s, NULL = to the end */
  "  CHECK (substr(lab_up, 2) <> substr(lab_forward, 2)),"
  "  CHECK (from_s IS NULL OR to_s IS NULL OR from_s < to_s)"
  ") STRICT;";

/* Version 8 (formats, issue 15): 3D markers of a trial imported from a C3D or TRC file (a
 * marker system's recording), analysed without digitising.
 * - trial_markers: where they came from (path, SHA-256 of the file, format)
 *   and their sampling; one row per imported trial.
 * - trial_marker_tracks: one row per marker: the protocol label it was
 *   mapped to, its name in the file, and its x, y, z in metres (lab frame
 *   of the file) for every frame as float64 little-endian, NaN in a gap. */
static const char schema_v8[] =
  "CREATE TABLE trial_markers ("
  "  trial_id INTEGER PRIMARY KEY REFERENCES trials (id) ON DELETE CASCADE,"
  "  source_path TEXT NOT NULL,"
  "  source_sha256 TEXT CHECK (source_sha256 GLOB '[0-9a-f]*' AND length(source_sha256) = 64),"
  "  source_format TEXT NOT NULL CHECK (source_format IN ('c3d', 'trc')),"
  "  rate_hz REAL NOT NULL CHECK (rate_hz > 0),"
  "  frame_count INTEGER NOT NULL CHECK (frame_count >= 0),"
  "  imported_at TEXT NOT NULL"
  ") STRICT;"
  "CREATE TABLE trial_marker_tracks ("
  "  trial_id INTEGER NOT NULL REFERENCES trial_markers (trial_id) ON DELETE CASCADE,"
  "  marker_index INTEGER NOT NULL CHECK (marker_index >= 0),"
  "  label TEXT NOT NULL,"           /* protocol marker after the mapping */
  "  name_in_file TEXT NOT NULL,"
  "  sample_count INTEGER NOT NULL CHECK (sample_count >= 0),"
  "  xyz BLOB NOT NULL CHECK (length(xyz) = 24 * sample_count)," /* float64 LE, m */
  "  PRIMARY KEY (trial_id, marker_index),"
  "  UNIQUE (trial_id, label)"
  ") STRICT, WITHOUT ROWID;";

/* Version 9 (real trials in the application, issue 10):
 * - trial_settings.neutral: what angle 0 means (`--neutral`: the model's
 *   anatomical zero or the static posture); trial_settings.shoulder_centre:
 *   the shoulder centre's method (`protocol` = as the trial's protocol
 *   says, or `acromion`, or `score` = SCoRE from the dynamic trial).
 * - marker_protocols.shoulder_method: the protocol's own method.
 * - protocol_markers.analysis_role: the role(s) the marker plays in the
 *   analysis (core protocol.h names: "shoulder_centre", "arm_4",
 *   "thorax_c7"…; two separated by a space for one static and one dynamic
 *   role, e.g. "hand_radial hand_4"), so that a protocol may have 3 to 8
 *   markers per segment (3 to 32 since, with no step: the CHECK asks only
 *   for a non-empty text). Existing markers get theirs from their segment and
 *   order: dynamic ones arm_1, arm_2…; static ones the landmarks
 *   (shoulder_centre; elbow_lateral, elbow_medial; wrist_radial,
 *   wrist_ulnar; hand_radial, hand_ulnar) — the default protocol's. Extra
 *   static markers of a segment keep NULL (not used by the analysis).
 * - analysis_exclusions: per stretch of frames an analysis left out, why
 *   (core exclusions.h: cause, segment, the markers missing, the fewest
 *   seen, the fit residual or shoulder distance). */
static const char schema_v9[] =
  "ALTER TABLE trial_settings ADD COLUMN neutral TEXT NOT NULL DEFAULT 'anatomical'"
  "  CHECK (neutral IN ('anatomical', 'static'));"
  "ALTER TABLE trial_settings ADD COLUMN shoulder_centre TEXT NOT NULL DEFAULT 'protocol'"
  "  CHECK (shoulder_centre IN ('protocol', 'acromion', 'score'));"
  "ALTER TABLE marker_protocols ADD COLUMN shoulder_method TEXT NOT NULL DEFAULT 'acromion'"
  "  CHECK (shoulder_method IN ('acromion', 'score'));"
  "ALTER TABLE protocol_markers ADD COLUMN analysis_role TEXT"
  "  CHECK (analysis_role IS NULL OR length(analysis_role) > 0);"
  "UPDATE protocol_markers SET analysis_role = ("
  "  SELECT CASE WHEN o.role = 'dynamic' AND o.segment IN ('arm', 'forearm', 'hand')"
  "                   AND o.k <= 8 THEN o.segment || '_' || o.k"
  "    WHEN o.role = 'static' AND o.segment = 'trunk' AND o.k = 1 THEN 'shoulder_centre'"
  "    WHEN o.role = 'static' AND o.segment = 'arm' AND o.k <= 2"
  "      THEN CASE o.k WHEN 1 THEN 'elbow_lateral' ELSE 'elbow_medial' END"
  "    WHEN o.role = 'static' AND o.segment = 'forearm' AND o.k <= 2"
  "      THEN CASE o.k WHEN 1 THEN 'wrist_radial' ELSE 'wrist_ulnar' END"
  "    WHEN o.role = 'static' AND o.segment = 'hand' AND o.k <= 2"
  "      THEN CASE o.k WHEN 1 THEN 'hand_radial' ELSE 'hand_ulnar' END"
  "    ELSE NULL END"
  "  FROM (SELECT protocol_id, marker_index, segment, role, row_number() OVER"
  "        (PARTITION BY protocol_id, segment, role ORDER BY marker_index) AS k"
  "        FROM protocol_markers) AS o"
  "  WHERE o.protocol_id = protocol_markers.protocol_id"
  "    AND o.marker_index = protocol_markers.marker_index);"
  "CREATE TABLE analysis_exclusions ("
  "  analysis_id INTEGER NOT NULL REFERENCES analyses (id) ON DELETE CASCADE,"
  "  stretch INTEGER NOT NULL CHECK (stretch >= 0),"       /* 0, 1… in frame order */
  "  first_frame INTEGER NOT NULL CHECK (first_frame >= 0)," /* frames of the analysis */
  "  last_frame INTEGER NOT NULL CHECK (last_frame >= first_frame),"
  "  t_first_s REAL NOT NULL, t_last_s REAL NOT NULL,"      /* trial time, s */
  "  cause TEXT NOT NULL CHECK (cause IN ('gap', 'collinear', 'fit_residual', 'short_run',"
  "    'model_fit', 'dynamics')),"
  "  segment TEXT CHECK (segment IS NULL OR segment IN ('arm', 'forearm', 'hand')),"
  "  missing_markers TEXT,"          /* gap: the names, space-separated */
  "  min_seen INTEGER,"              /* gap: fewest of the segment's markers seen */
  "  n_markers INTEGER,"             /* the segment's markers */
  "  value_m REAL,"                  /* fit_residual: RMS; model_fit: shoulder distance */
  "  PRIMARY KEY (analysis_id, stretch)"
  ") STRICT, WITHOUT ROWID;";

/* ISO C limits string literals to 4095 characters: a step is a list. */
const char *const ad_schema_step_v6[] = {schema_v6, NULL};
const char *const ad_schema_step_v7[] = {schema_v7, NULL};
const char *const ad_schema_step_v8[] = {schema_v8, NULL};
const char *const ad_schema_step_v9[] = {schema_v9, NULL};
