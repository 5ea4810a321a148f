/* ad-db-guard.c — keeps an open store safe from the process's own opens
 * of its files outside SQLite (db layer, beside ad-db.c).
 *
 * SQLite locks the store with POSIX record locks, which belong to the
 * process and all vanish when the process closes ANY descriptor of the
 * file. GIO does just that when a file chooser or the recent-files list
 * sniffs the content type of the store (or of its -shm): a second process
 * (armdyn-cli, sqlite3) then believes it is the last connection, and on
 * closing checkpoints and deletes the -wal and -shm the application is
 * still writing to — every later write is lost.
 *
 * The guard holds open-file-description (OFD) read locks, which belong to
 * one descriptor of ours and survive other closes, on the two ranges that
 * decide "last connection": the main file's SHARED range (a closing
 * connection must lock it exclusively to delete the WAL) and the -shm's
 * DMS byte (an opening one must lock it exclusively to reset the index).
 * Both are read locks, so readers and writers elsewhere are not hindered.
 * The byte offsets are SQLite's unix VFS file format (os_unix.c), fixed
 * since 3.7.0.
 *
 * One guard per file per process, shared by every AdDb on it: closing its
 * descriptors drops the process's SQLite locks too, so they are closed
 * only when the last AdDb on that file goes.
 *
 * As a last check, ad_db_guard_check() (before each write transaction)
 * compares the -wal and -shm on disk with the ones opened: when they were
 * removed or replaced anyway, nothing more is written and the message says
 * to reopen the store.
 */
#define _GNU_SOURCE
#include "ad-db-private.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

enum {
  SQLITE_SHARED_FIRST = 0x40000002, /* PENDING_BYTE + 2 */
  SQLITE_SHARED_SIZE = 510,
  SQLITE_SHM_DMS = 128, /* (22 + 8) * 4 + 8 */
};

typedef struct {
  dev_t dev;
  ino_t ino;
  int users;
  int db_fd, shm_fd;
} Guard;

static GMutex guards_lock;
static GPtrArray *guards; /* Guard*, one per store file in use */

static gboolean ofd_read_lock(int fd, off_t start, off_t len)
{
#ifdef F_OFD_SETLK
  struct flock fl = {.l_type = F_RDLCK, .l_whence = SEEK_SET, .l_start = start, .l_len = len};
  return fcntl(fd, F_OFD_SETLK, &fl) == 0;
#else
  (void)fd;
  (void)start;
  (void)len;
  return FALSE;
#endif
}

static gboolean same_file(const char *path, dev_t dev, ino_t ino)
{
  struct stat st;
  return stat(path, &st) == 0 && st.st_dev == dev && st.st_ino == ino;
}

/* Records the -wal and -shm opened now (the connection is in WAL mode and
 * has read once) and takes the guard. A failure to guard is not an error
 * (another file system, no OFD locks): the store works as before. */
void ad_db_guard_take(AdDb *db)
{
  gchar *wal = g_strconcat(db->path, "-wal", NULL);
  gchar *shm = g_strconcat(db->path, "-shm", NULL);
  struct stat st_db, st_wal, st_shm;
  if (stat(db->path, &st_db) != 0 || stat(wal, &st_wal) != 0 || stat(shm, &st_shm) != 0)
    goto out;
  db->wal_dev = st_wal.st_dev;
  db->wal_ino = st_wal.st_ino;
  db->shm_dev = st_shm.st_dev;
  db->shm_ino = st_shm.st_ino;
  db->files_known = TRUE;
  g_mutex_lock(&guards_lock);
  if (!guards)
    guards = g_ptr_array_new();
  Guard *g = NULL;
  for (guint i = 0; i < guards->len && !g; i++) {
    Guard *c = g_ptr_array_index(guards, i);
    if (c->dev == st_db.st_dev && c->ino == st_db.st_ino)
      g = c;
  }
  if (!g) {
    /* Without OFD locks (another system, a file system without them) the
     * descriptors are kept all the same: closing them now would drop
     * SQLite's locks. */
    g = g_new0(Guard, 1);
    g->dev = st_db.st_dev;
    g->ino = st_db.st_ino;
    g->db_fd = open(db->path, O_RDONLY | O_CLOEXEC);
    g->shm_fd = open(shm, O_RDONLY | O_CLOEXEC);
    if (g->db_fd < 0 || g->shm_fd < 0 || !ofd_read_lock(g->db_fd, SQLITE_SHARED_FIRST, SQLITE_SHARED_SIZE) ||
        !ofd_read_lock(g->shm_fd, SQLITE_SHM_DMS, 1))
      g_debug("%s: no guard for the store's locks (%s)", db->path, g_strerror(errno));
    g_ptr_array_add(guards, g);
  }
  g->users++;
  db->guarded = TRUE;
  db->guard_dev = g->dev;
  db->guard_ino = g->ino;
  g_mutex_unlock(&guards_lock);
out:
  g_free(wal);
  g_free(shm);
}

/* Before sqlite3_close: the last AdDb on the file closes the guard, so
 * that its own close may checkpoint and remove the WAL as usual. */
void ad_db_guard_release(AdDb *db)
{
  if (!db->guarded)
    return;
  db->guarded = FALSE;
  g_mutex_lock(&guards_lock);
  for (guint i = 0; guards && i < guards->len; i++) {
    Guard *g = g_ptr_array_index(guards, i);
    if (g->dev != db->guard_dev || g->ino != db->guard_ino || --g->users > 0)
      continue;
    if (g->db_fd >= 0)
      close(g->db_fd);
    if (g->shm_fd >= 0)
      close(g->shm_fd);
    g_ptr_array_remove_index_fast(guards, i);
    g_free(g);
    break;
  }
  g_mutex_unlock(&guards_lock);
}

gboolean ad_db_guard_check(AdDb *db, GError **error)
{
  if (!db->files_known)
    return TRUE;
  gchar *wal = g_strconcat(db->path, "-wal", NULL);
  gchar *shm = g_strconcat(db->path, "-shm", NULL);
  gboolean ok = same_file(wal, db->wal_dev, db->wal_ino) && same_file(shm, db->shm_dev, db->shm_ino);
  if (!ok)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("%s: another program removed or replaced the database's journal (%s) while ArmDyn had "
                  "it open; nothing more was written. Close the database and open it again."),
                db->path, wal);
  g_free(wal);
  g_free(shm);
  return ok;
}
