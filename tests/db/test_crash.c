/* test_crash.c — crash safety: a child process saves digitised points in
 * a loop (single clicks and bulk tracking saves), reporting each
 * acknowledged write through a pipe, and is killed with SIGKILL. After
 * every kill the file must open (integrity check), pass ad_db_check, and
 * hold every point the child had reported as saved, with its exact values.
 *
 * Three kinds of kill, in turn:
 *  - during the open: the parent kills 0-15 ms after the fork;
 *  - at a random instant among the writes: after the first acknowledged
 *    write, 0-100 ms later (timing decides where it lands);
 *  - inside a write, by construction: the child wraps SQLite's file layer
 *    and kills itself with SIGKILL just before or just after its N-th
 *    write or sync of the database or WAL file (N random), so the kill hits
 *    the middle of a commit — WAL frames written but not synced, synced but
 *    not acknowledged — however loaded or slow (ASan, valgrind) the
 *    machine is. Such a kill must find the child inside a write (it said
 *    "starting" and not yet "done"); the test asserts it did, every time. */
#include "db-test.h"

#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#define KILLS 40

/* Messages on the pipe besides acknowledged keys (which are >= 0). */
#define MSG_READY ((gint64)-1) /* the file is open */
#define MSG_BEGIN ((gint64)-2) /* a write starts */

/* ---- the child's self-kill at its N-th file write or sync ---------------
 * Only ever set up in the forked child, after the fork: the parent's
 * SQLite is untouched. Globals are fine in a test's child. */
static sqlite3_vfs kill_vfs;
static const sqlite3_vfs *real_vfs;
/* The database, the WAL and the journals have different method tables
 * (the side files take no locks): each real table gets a wrapped copy. */
#define KILL_IO_KINDS 4
static const sqlite3_io_methods *real_io[KILL_IO_KINDS];
static sqlite3_io_methods kill_io[KILL_IO_KINDS];
static long io_left = -1; /* writes/syncs until the kill; < 0 = off */
static gboolean kill_after; /* kill after the call rather than before */

static const sqlite3_io_methods *real_methods(const sqlite3_file *f)
{
  for (int i = 0; i < KILL_IO_KINDS; i++)
    if (f->pMethods == &kill_io[i])
      return real_io[i];
  _exit(8);
}

static void maybe_kill(gboolean after)
{
  if (io_left == 0 && after == kill_after)
    raise(SIGKILL);
}

static void count_io(void)
{
  if (io_left > 0)
    io_left--;
  maybe_kill(FALSE);
}

static int kill_write(sqlite3_file *f, const void *buf, int n, sqlite3_int64 off)
{
  count_io();
  int rc = real_methods(f)->xWrite(f, buf, n, off);
  maybe_kill(TRUE);
  return rc;
}

static int kill_sync(sqlite3_file *f, int flags)
{
  count_io();
  int rc = real_methods(f)->xSync(f, flags);
  maybe_kill(TRUE);
  return rc;
}

static int kill_open(sqlite3_vfs *vfs, const char *name, sqlite3_file *f, int flags,
                     int *out_flags)
{
  (void)vfs;
  int rc = real_vfs->xOpen((sqlite3_vfs *)real_vfs, name, f, flags, out_flags);
  if (rc != SQLITE_OK || !f->pMethods)
    return rc;
  for (int i = 0; i < KILL_IO_KINDS; i++) {
    if (!real_io[i]) {
      real_io[i] = f->pMethods;
      kill_io[i] = *f->pMethods;
      kill_io[i].xWrite = kill_write;
      kill_io[i].xSync = kill_sync;
    }
    if (real_io[i] == f->pMethods) {
      f->pMethods = &kill_io[i];
      return rc;
    }
  }
  _exit(9); /* more kinds of file than expected */
}

/* Makes the wrapping file layer the default one; counting starts off. */
static void install_kill_vfs(void)
{
  real_vfs = sqlite3_vfs_find(NULL);
  kill_vfs = *real_vfs;
  kill_vfs.zName = "armdyn-crash-test";
  kill_vfs.xOpen = kill_open;
  if (sqlite3_vfs_register(&kill_vfs, 1) != SQLITE_OK)
    _exit(7);
}

static gint64 trial_id, camera_ids[2];

static AdPoint point_for(gint64 key)
{
  AdPoint p = {
    .marker_index = (int)(key % 9),
    .frame = (int)(key / 9),
    .u_px = (double)key * 0.25,
    .v_px = 1000.0 - (double)key * 0.5,
    .source = key % 3 == 0 ? AD_POINT_TRACKED : AD_POINT_MANUAL,
    .occluded = key % 17 == 0,
  };
  return p;
}

static gint64 camera_for(gint64 key)
{
  return camera_ids[key % 2];
}

static void setup(const char *path)
{
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  AdPatient *p = db_test_patient("Crash Test");
  gint64 pid = ad_patient_add(db, p, NULL);
  ad_patient_free(p);
  AdSession *s = ad_session_new();
  s->patient_id = pid;
  s->date = g_strdup("2024-01-01");
  gint64 sid = ad_session_add(db, s, NULL);
  ad_session_free(s);
  for (int c = 0; c < 2; c++) {
    AdCamera *cam = ad_camera_new();
    cam->session_id = sid;
    cam->camera_index = c;
    camera_ids[c] = ad_camera_add(db, cam, NULL);
    ad_camera_free(cam);
  }
  AdTrial *t = ad_trial_new();
  t->session_id = sid;
  t->frame_rate_hz = 60.0;
  t->frame_count = 600;
  trial_id = ad_trial_add(db, t, NULL);
  ad_trial_free(t);
  AD_CHECK(trial_id > 0 && camera_ids[0] > 0 && camera_ids[1] > 0);
  ad_db_close(db);
}

static void write_key(int fd, gint64 key)
{
  if (write(fd, &key, sizeof key) != (ssize_t)sizeof key)
    _exit(4);
}

/* The child: never returns. Keys start at `base` so that every run
 * writes points of its own. With io_kill > 0 it kills itself at its
 * io_kill-th file write or sync after the open (after the call when
 * `after`). Each write is announced (MSG_BEGIN) and acknowledged. */
G_GNUC_NORETURN static void child(const char *path, int fd, gint64 base, long io_kill,
                                  gboolean after)
{
  if (io_kill > 0)
    install_kill_vfs();
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, NULL);
  if (!db)
    _exit(3);
  write_key(fd, MSG_READY);
  kill_after = after;
  io_left = io_kill > 0 ? io_kill : -1;
  for (gint64 k = 0;; k++) {
    write_key(fd, MSG_BEGIN);
    if (k % 10 == 4) {
      /* A tracking run: 12 points of one camera in one transaction. */
      AdPoint batch[12];
      gint64 keys[12];
      int n = 0;
      for (gint64 j = 0; n < 12; j++) {
        gint64 key = base + k * 100 + j;
        if (camera_for(key) != camera_ids[0])
          continue;
        keys[n] = key;
        batch[n++] = point_for(key);
      }
      if (!ad_points_set_many(db, trial_id, camera_ids[0], batch, 12, NULL))
        _exit(5);
      for (int i = 0; i < 12; i++)
        write_key(fd, keys[i]);
    } else {
      gint64 key = base + k * 100;
      AdPoint p = point_for(key);
      if (!ad_points_set(db, trial_id, camera_for(key), &p, NULL))
        _exit(6);
      write_key(fd, key);
    }
  }
}

static gboolean same_point(const AdPoint *a, const AdPoint *b)
{
  if (a->marker_index != b->marker_index || a->frame != b->frame || a->source != b->source ||
      a->occluded != b->occluded)
    return FALSE;
  return a->occluded || (a->u_px == b->u_px && a->v_px == b->v_px);
}

static void test_kill_while_writing(void)
{
  gchar *path = db_test_path("crash.db");
  setup(path);
  GRand *rand = g_rand_new_with_seed(20261212);
  gint64 acked_total = 0;
  int random_in_write = 0, forced = 0, forced_in_write = 0;
  for (int run = 0; run < KILLS; run++) {
    int fds[2];
    AD_CHECK(pipe(fds) == 0);
    gint64 base = (gint64)run * 100000000;
    gboolean during_open = run % 5 == 0;
    /* Half the other runs kill inside a write by construction: at one of
     * the first 120 writes/syncs (some 40 single clicks, or a tracking
     * run), alternately before and after the call. */
    gboolean in_write = run % 5 >= 3;
    long io_kill = in_write ? (long)g_rand_int_range(rand, 1, 121) : 0;
    gboolean after = run % 2 == 1;
    pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      child(path, fds[1], base, io_kill, after);
    }
    close(fds[1]);
    GArray *acked = g_array_new(FALSE, FALSE, sizeof(gint64));
    gint64 key = MSG_READY;
    gint64 last = 0; /* the last message read */
    if (in_write) {
      /* The child kills itself. */
    } else if (during_open) {
      /* Anywhere in the first milliseconds: often inside the open. */
      g_usleep((gulong)g_rand_int_range(rand, 0, 15000));
    } else {
      /* Wait for the child's first acknowledged write, then 0 to 100 ms
       * more, so that the kill lands among the writes however slow the
       * machine (or valgrind) is. */
      while (read(fds[0], &key, sizeof key) == (ssize_t)sizeof key && key < 0)
        ;
      AD_CHECK_MSG(key >= 0, "run %d: the child acknowledged no write", run);
      if (key >= 0)
        g_array_append_val(acked, key);
      g_usleep((gulong)g_rand_int_range(rand, 0, 100000));
    }
    if (!in_write)
      kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    AD_CHECK_MSG(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL,
                 "run %d: the child stopped by itself (status %d)", run, status);
    while (read(fds[0], &key, sizeof key) == (ssize_t)sizeof key) {
      last = key;
      if (key >= 0)
        g_array_append_val(acked, key);
    }
    close(fds[0]);
    acked_total += acked->len;
    /* The child said a write started and never said it was done. */
    gboolean hit_write = last == MSG_BEGIN;
    if (in_write) {
      forced++;
      forced_in_write += hit_write;
      AD_CHECK_MSG(hit_write, "run %d: the kill at write/sync %ld missed the writes", run,
                   io_kill);
    } else if (!during_open) {
      random_in_write += hit_write;
    }

    GError *err = NULL;
    AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
    AD_CHECK_MSG(db != NULL, "run %d: %s", run, err ? err->message : "");
    g_clear_error(&err);
    if (!db) {
      g_array_unref(acked);
      break;
    }
    AD_CHECK_MSG(ad_db_check(db, NULL, &err), "run %d: %s", run, err ? err->message : "");
    g_clear_error(&err);
    GHashTable *stored = g_hash_table_new(g_int64_hash, g_int64_equal);
    GArray *cams[2];
    for (int c = 0; c < 2; c++) {
      cams[c] = ad_points_get(db, trial_id, camera_ids[c], NULL);
      AD_CHECK(cams[c] != NULL);
      for (guint i = 0; cams[c] && i < cams[c]->len; i++) {
        AdPoint *p = &g_array_index(cams[c], AdPoint, i);
        gint64 *k = g_new(gint64, 1);
        *k = (gint64)p->frame * 9 + p->marker_index;
        g_hash_table_insert(stored, k, p);
      }
    }
    int missing = 0;
    for (guint i = 0; i < acked->len; i++) {
      gint64 k = g_array_index(acked, gint64, i);
      AdPoint want = point_for(k);
      AdPoint *got = g_hash_table_lookup(stored, &k);
      if (!got || !same_point(got, &want))
        missing++;
    }
    AD_CHECK_MSG(missing == 0, "run %d: %d of %u acknowledged points lost", run, missing,
                 acked->len);
    GHashTableIter it;
    gpointer hk;
    g_hash_table_iter_init(&it, stored);
    while (g_hash_table_iter_next(&it, &hk, NULL))
      g_free(hk);
    g_hash_table_destroy(stored);
    for (int c = 0; c < 2; c++)
      if (cams[c])
        g_array_unref(cams[c]);
    g_array_unref(acked);
    ad_db_close(db);
  }
  /* The test means something only if the kills hit writes: the forced
   * ones always do (checked per run above); the random ones are reported. */
  printf("%lld acknowledged writes over %d kills; %d of %d forced kills inside a write, "
         "%d random kills among the writes landed inside one\n",
         (long long)acked_total, KILLS, forced_in_write, forced, random_in_write);
  AD_CHECK(forced == 2 * KILLS / 5 && forced_in_write == forced);
  g_rand_free(rand);
  g_free(path);
}

int main(void)
{
  AD_TEST_RUN(test_kill_while_writing);
  db_test_cleanup();
  return ad_test_finish();
}
