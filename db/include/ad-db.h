/* ad-db.h — the ArmDyn store: one SQLite file per workshop.
 *
 * Where it sits: below the GTK application and armdyn-cli, above core/.
 * db/ is the only code that speaks SQL; callers see typed structs (one
 * header per aggregate: ad-patient.h, ad-session.h, …) and GError.
 *
 * Connection rules (STYLE §5): WAL, foreign keys, busy timeout,
 * synchronous=FULL, application_id stamped and checked, schema versioned by
 * PRAGMA user_version with migrations N→N+1, integrity check on open, a
 * corrupt or foreign file is refused and never written to.
 *
 * Thread-safety: an AdDb is one SQLite connection and must be used by one
 * thread at a time. A worker thread opens its own AdDb on the same file;
 * several connections and processes on one file are supported (they wait
 * on each other up to the busy timeout instead of failing).
 */
#ifndef AD_DB_H
#define AD_DB_H

#include <glib.h>

G_BEGIN_DECLS

#define AD_DB_ERROR (ad_db_error_quark())
GQuark ad_db_error_quark(void);

/* Codes of the AD_DB_ERROR domain. Messages are complete sentences that
 * name the file, the field or the SQLite reason (extended code + message). */
typedef enum {
  AD_DB_ERROR_SQLITE,    /* SQLite reported an error (message has code + reason) */
  AD_DB_ERROR_IO,        /* the file or its folder could not be created/read */
  AD_DB_ERROR_CORRUPT,   /* the integrity check failed: the file is left untouched */
  AD_DB_ERROR_FOREIGN,   /* not an ArmDyn database: the file is left untouched */
  AD_DB_ERROR_TOO_NEW,   /* written by a newer ArmDyn (schema version above ours) */
  AD_DB_ERROR_INVALID,   /* a value was refused; the message names the field */
  AD_DB_ERROR_NOT_FOUND, /* no row with that id */
  AD_DB_ERROR_BUSY,      /* another connection held the lock beyond the timeout */
  AD_DB_ERROR_CONSTRAINT /* the change would break a relation (e.g. unknown patient) */
} AdDbErrorCode;

/* The schema version this code writes (PRAGMA user_version). */
#define AD_DB_SCHEMA_VERSION 11
/* PRAGMA application_id of every ArmDyn file: 'ArmD' in ASCII. */
#define AD_DB_APPLICATION_ID 0x41726d44

/* How long a connection waits for another one's lock before failing with
 * AD_DB_ERROR_BUSY. */
#define AD_DB_BUSY_TIMEOUT_MS 10000

typedef struct _AdDb AdDb;

typedef enum {
  AD_DB_OPEN_DEFAULT = 0,
  /* Create the file (mode 0600, folders 0700) when it does not exist;
   * without it a missing file is AD_DB_ERROR_IO. */
  AD_DB_OPEN_CREATE = 1 << 0,
  /* Skip the full integrity check on open (quick_check instead). For
   * benchmarks on huge files only; the application never sets it. */
  AD_DB_OPEN_QUICK_CHECK = 1 << 1
} AdDbOpenFlags;

/* Default file: $XDG_DATA_HOME/armdyn/armdyn.db (g_get_user_data_dir()).
 * Returns a newly allocated path (g_free). */
gchar *ad_db_default_path(void);

/* The file to use: `override` (the --db option, may be NULL or ""), else
 * the ARMDYN_DB environment variable, else ad_db_default_path().
 * Returns a newly allocated path (g_free). */
gchar *ad_db_resolve_path(const char *override);

/* Opens (and with AD_DB_OPEN_CREATE creates) the store at `path`.
 * On open: integrity check, application id check, then migrations to
 * AD_DB_SCHEMA_VERSION; before the first migration of an existing file a
 * backup copy "<path>.v<N>.<UTC time>.bak" (mode 0600) is written beside it.
 * Errors: AD_DB_ERROR_IO (missing file, folder not creatable),
 * AD_DB_ERROR_CORRUPT, AD_DB_ERROR_FOREIGN, AD_DB_ERROR_TOO_NEW,
 * AD_DB_ERROR_SQLITE. Returns a new AdDb (ad_db_close) or NULL. */
AdDb *ad_db_open(const char *path, AdDbOpenFlags flags, GError **error);

/* Finalizes every statement and closes the connection. NULL accepted. */
void ad_db_close(AdDb *db);
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdDb, ad_db_close)

/* The file this connection is on (owned by db). */
const char *ad_db_get_path(const AdDb *db);

/* The schema version of the open file (always AD_DB_SCHEMA_VERSION after
 * a successful open). */
int ad_db_get_schema_version(const AdDb *db);

/* Who is recorded in the audit log for the changes made through db.
 * Defaults to the login name (g_get_user_name()). `actor` is copied. */
void ad_db_set_actor(AdDb *db, const char *actor);
const char *ad_db_get_actor(const AdDb *db);

/* Groups several changes made through db into one transaction (all or
 * nothing), e.g. the calibrations of every camera of a session. Levels
 * nest; the outermost ad_db_transaction_end() commits when `ok` was TRUE
 * at every level, and rolls everything back otherwise (returning FALSE,
 * with error set — also when only an inner level failed).
 * Every API function already runs in its own transaction when called
 * outside one. */
gboolean ad_db_transaction_begin(AdDb *db, GError **error);
gboolean ad_db_transaction_end(AdDb *db, gboolean ok, GError **error);

/* Full check: PRAGMA integrity_check and foreign_key_check. Returns TRUE
 * when both are clean. When `problems` is non-NULL it receives a new array
 * of strings (g_ptr_array_unref), one per problem found (empty when clean).
 * Returns FALSE with AD_DB_ERROR_CORRUPT when problems were found, or
 * another code when the check itself could not run. */
gboolean ad_db_check(AdDb *db, GPtrArray **problems, GError **error);

/* Copies the whole store, consistent at one instant, to `dest_path` with
 * sqlite3_backup (mode 0600), as one self-contained file (rollback
 * journal, no -wal beside it). Refuses an existing destination
 * (AD_DB_ERROR_IO) so that a backup never overwrites anything. */
gboolean ad_db_backup(AdDb *db, const char *dest_path, GError **error);

/* Checks a file without writing to it (read-only): an ArmDyn store, not
 * newer than this program, integrity and foreign keys clean. Used to
 * verify a backup. `schema_version` (may be NULL) receives its version. */
gboolean ad_db_verify_file(const char *path, int *schema_version, GError **error);

/* Replaces the whole content of the open store with the backup file at
 * `backup_path` (sqlite3_backup), after checking that the backup is a
 * sound ArmDyn store (application id, integrity, version not newer). The
 * current content is first copied to "<path>.before-restore.<UTC time>".
 * A backup of an older schema version is migrated after the restore.
 * Errors: AD_DB_ERROR_FOREIGN, _CORRUPT, _TOO_NEW for the backup;
 * _IO, _SQLITE, _BUSY otherwise (the store is then unchanged). */
gboolean ad_db_restore(AdDb *db, const char *backup_path, GError **error);

/* How the user's language writes dates: a strftime format of %d, %m, %Y
 * and the characters between them ("%d/%m/%Y" in Italian), translated. */
const char *ad_db_date_format(void);
/* An ISO "YYYY-MM-DD" day in that format ("18/12/2026" in Italian), for
 * the window (ui's ad_format_date; the store's own messages show ISO, as the CLI
 * types it); the text itself when it is not a calendar day. The store keeps
 * ISO. g_free the result. */
gchar *ad_db_format_date(const char *iso_date);
/* Reads an ISO "YYYY-MM-DD" calendar day (exactly that shape: ten
 * characters, digits and two '-') into `date`; FALSE, `date` untouched,
 * when it is not one. The one reader of the store's dates (db and ui). */
gboolean ad_db_parse_iso_day(const char *iso, GDate *date);
/* Whether an ISO day is after today (the local calendar); FALSE when
 * `iso` is not a calendar day. Puts today's ISO day in `today`. */
gboolean ad_db_date_is_future(const char *iso, char today[11]);

/* Counts of what an aggregate holds, for delete confirmations. */
typedef struct {
  gint64 sessions;
  gint64 calibrations;
  gint64 trials;
  gint64 points;   /* digitised 2D points */
  gint64 analyses;
  gint64 reports;
} AdDbCounts;

/* "2 sessions, 7 trials": the non-zero counts in that order, translated
 * (ngettext); an empty string when everything is zero. g_free the result. */
gchar *ad_db_counts_describe(const AdDbCounts *counts);

/* Adds the demo material to an open store: a few demo patients (names
 * start with "Demo"), each with sessions; the first session also holds two
 * calibrated cameras and a static and a dynamic trial digitised in both
 * views (made by the core's virtual lab), the second the same cameras and
 * trials with their videos only. The videos are rendered first into the
 * folder <store file>-videos (a few seconds; AD_DB_ERROR_IO when the store
 * has no file, the folder cannot be made or no video encoder exists), then
 * everything is added in one transaction. Returns the number of patients
 * added, or -1 with error. */
int ad_db_add_demo(AdDb *db, GError **error);

/* Creates a new demo store at `path` (refuses an existing file with
 * AD_DB_ERROR_IO) and fills it with ad_db_add_demo(). */
gboolean ad_db_create_demo(const char *path, GError **error);

G_END_DECLS

#endif
