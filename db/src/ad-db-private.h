/* ad-db-private.h — what the modules of db/ share and nobody else sees:
 * the connection struct, the statement cache, transactions, SQLite error
 * conversion, the audit log writer and the validation helpers.
 */
#ifndef AD_DB_PRIVATE_H
#define AD_DB_PRIVATE_H

#include "ad-db.h"

#include "config.h"

#include <glib/gi18n-lib.h>
#include <sqlite3.h>
#include <sys/types.h>

struct _AdDb {
  sqlite3 *conn;          /* the one connection; NULL after close */
  gchar *path;            /* file name as opened */
  gchar *actor;           /* who the audit log names */
  int schema_version;     /* PRAGMA user_version after open/migration */
  GHashTable *stmts;      /* SQL text (static string) → prepared sqlite3_stmt* */
  int tx_depth;           /* nesting of ad_db_begin() */
  gboolean tx_failed;     /* an inner level asked for a rollback */
  /* ad-db-guard.c: the -wal and -shm opened, and the file's guard */
  gboolean files_known, guarded;
  dev_t wal_dev, shm_dev, guard_dev;
  ino_t wal_ino, shm_ino, guard_ino;
};

/* ad-db-guard.c: protects the store's locks from the process's own opens
 * of its files outside SQLite (GIO sniffing a content type). take: after
 * open, in WAL mode; release: before sqlite3_close; check: before each
 * write transaction, FALSE with error when the -wal or -shm was removed or
 * replaced since the open. */
void ad_db_guard_take(AdDb *db);
void ad_db_guard_release(AdDb *db);
gboolean ad_db_guard_check(AdDb *db, GError **error);

/* The cached, reset statement for `sql` (a string literal: the cache keys
 * on its text), prepared once with SQLITE_PREPARE_PERSISTENT. Bindings are
 * cleared. NULL with error on failure. */
sqlite3_stmt *ad_db_stmt(AdDb *db, const char *sql, GError **error);

/* The AdDbErrorCode for an SQLite result code (primary code of `rc`). */
AdDbErrorCode ad_db_code_for_sqlite(int rc);

/* Sets *error from the connection's current extended code and message,
 * read at once; `what` says what was being done ("adding the patient").
 * Maps BUSY/LOCKED to AD_DB_ERROR_BUSY, CONSTRAINT to ..._CONSTRAINT,
 * CORRUPT/NOTADB to ..._CORRUPT. Always returns FALSE. */
gboolean ad_db_fail(AdDb *db, GError **error, const char *what);

/* Steps a statement that returns no rows; anything but SQLITE_DONE is an
 * error. The statement is reset afterwards. */
gboolean ad_db_step_done(AdDb *db, sqlite3_stmt *st, GError **error, const char *what);

/* Runs `sql` (a literal, cached) with ?1 bound to `id`; *out receives the
 * first column of its one row (a count). FALSE with error otherwise. */
gboolean ad_db_count(AdDb *db, const char *sql, gint64 id, gint64 *out, GError **error,
                     const char *what);

/* Runs SQL without parameters (schema scripts, PRAGMAs). */
gboolean ad_db_exec(AdDb *db, const char *sql, GError **error, const char *what);

/* Transactions: BEGIN IMMEDIATE at the outermost level; ad_db_end()
 * commits when every level succeeded, else rolls back. Returns FALSE (with
 * error) when `ok` was FALSE or the commit failed; error may already be set
 * by the caller when ok is FALSE (it is then left as it is). */
gboolean ad_db_begin(AdDb *db, GError **error);
gboolean ad_db_end(AdDb *db, gboolean ok, GError **error);

/* Appends an audit entry inside the current transaction. action is
 * "insert", "update" or "delete"; detail may be NULL. */
gboolean ad_db_audit(AdDb *db, const char *action, const char *entity, gint64 entity_id,
                     const char *detail, GError **error);

/* Appends `column` to the comma-separated list `changed` when `differs`:
 * the audit detail of an update ("mass_kg,notes"). */
void ad_db_note_change(GString *changed, gboolean differs, const char *column);

/* g_string_append_printf in the C locale: the store's texts (settings,
 * model, uncertainty parameters) hold numbers with a decimal point
 * whatever the process' LC_NUMERIC, as the CLI writes them. */
void ad_db_append_c(GString *g, const char *fmt, ...) G_GNUC_PRINTF(2, 3);

/* The point indices `sql` selects (one int column; ?1 bound to key, ?2 to
 * key2 when key2 >= 0), as a new GArray of int; NULL with error. The
 * skipped calibration points of a calibration or a draft (schema 10). */
GArray *ad_db_skipped_points(AdDb *db, const char *sql, gint64 key, gint64 key2, GError **error);

/* Now in UTC as "YYYY-MM-DDTHH:MM:SSZ" (g_free). */
gchar *ad_db_now_utc(void);

/* Text binding that keeps the bytes exactly (NULL binds SQL NULL). */
int ad_db_bind_text(sqlite3_stmt *st, int index, const char *text);
/* A number, or SQL NULL when it is not finite (NaN: "not given"). */
int ad_db_bind_double_or_null(sqlite3_stmt *st, int index, double v);
/* Column as a new string, NULL for SQL NULL; exact bytes. */
gchar *ad_db_column_text(sqlite3_stmt *st, int col);

/* REAL column, NAN for SQL NULL (values that were "not computed"). */
double ad_db_column_double_or_nan(sqlite3_stmt *st, int col);

/* Validation helpers: each sets AD_DB_ERROR_INVALID naming `field`. */
gboolean ad_db_check_text(const char *text, gboolean required, const char *field, GError **error);
/* Strict "YYYY-MM-DD" of a real calendar day; when not_future, not after
 * today's local date. */
gboolean ad_db_check_date(const char *date, gboolean required, gboolean not_future,
                          const char *field, GError **error);
gboolean ad_db_check_finite_range(double v, double lo, double hi, const char *field,
                                  const char *unit, GError **error);

/* Opening (ad-db.c), shared with ad-db-check.c. */
/* A new, empty file at `path` readable by its owner only (0600); fails
 * when it exists. */
gboolean ad_db_create_private_file(const char *path, GError **error);
/* A closed AdDb for `path` (no connection yet; ad_db_close frees it). */
AdDb *ad_db_alloc(const char *path);
/* Recognises the open file before anything is written to it: ours
 * (*is_new FALSE), new and empty (*is_new TRUE), or refused with error. */
gboolean ad_db_identify(AdDb *db, gboolean *is_new, GError **error);
/* A path beside `path` that does not exist yet: path + infix + a time
 * stamp (+ a counter) + suffix (g_free). */
gchar *ad_db_fresh_copy_path(const char *path, const char *infix, const char *suffix);

/* Checks (ad-db-check.c), shared with ad_db_open. */
/* The problems integrity_check (quick_check when `quick`) and, when
 * foreign_keys, foreign_key_check report: an empty array when clean (free
 * with g_ptr_array_unref), NULL with error when the check cannot run. */
GPtrArray *ad_db_integrity_problems(AdDb *db, gboolean quick, gboolean foreign_keys,
                                    GError **error);
/* Sets AD_DB_ERROR_CORRUPT naming db's file and its first problems;
 * returns FALSE. */
gboolean ad_db_set_corrupt_error(AdDb *db, GPtrArray *problems, GError **error);

/* Schema (ad-schema.c) and migrations (ad-migrate.c). */
/* SQL scripts (NULL-terminated list, run in order) that make version
 * `version` from version - 1 (1 ≤ version ≤ AD_DB_SCHEMA_VERSION). Used by
 * the migrations and by the tests that make files of every old version. */
const char *const *ad_db_schema_step(int version);
/* Migrates the open connection to AD_DB_SCHEMA_VERSION, each step in its
 * own BEGIN IMMEDIATE … COMMIT that also sets user_version. */
gboolean ad_db_migrate(AdDb *db, GError **error);

#endif
