/* demo_store.h — the demo store for the tests that want a fresh one
 * (db-probe demo for the UI tests; the db tests).
 *
 * ad_db_create_demo takes seconds of CPU (it renders and encodes the demo
 * videos). With $ARMDYN_DEMO_TEMPLATE_DIR set (meson sets it for the db and
 * UI tests), the store is made once in that folder, in a subfolder named
 * after the size and time of the files listed in $ARMDYN_DEMO_KEY
 * (separated by ':'; tests/meson.build: what the template is made from, so
 * that a changed one makes a new template) or, without it, of the running
 * program; made beside and renamed, so that tests running at once see all
 * of it or none. Each call then copies it to `path` with its
 * videos (`path`-videos), and rewrites the copy's absolute paths of the
 * videos folder (the videos, the cube pictures, a session's notes) to the
 * copy's. The copy's SQL equals a fresh store's but for those paths and
 * the times of its making; mode 0600; never over an existing file (as
 * ad_db_create_demo). Without the variable: ad_db_create_demo(path).
 */
#ifndef AD_TEST_DEMO_STORE_H
#define AD_TEST_DEMO_STORE_H

#include "armdyn-db.h"

gboolean ad_test_demo_store(const char *path, GError **error);

#endif
