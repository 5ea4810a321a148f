/* bench-app-startup.c — the two GUI figures of DESIGN §6:
 *   1. start to usable window: `armdyn --db FILE` is started as a new
 *      process and timed until it reports its first frame drawn with the
 *      patient list filled (ARMDYN_EXIT_WHEN_READY; goal ≤ 0.5 s);
 *   2. patient search among 100 000: the time from setting the search text
 *      of the real AdPatientList widget to its rows being there (the
 *      store's query plus the list refill; goal ≤ 50 ms).
 * Needs an X display (run under xvfb-run). The 100 000-patient store is
 * made once in /dev/shm (or the temporary folder) and reused.
 * usage: bench-app-startup [ARMDYN]
 */
#include "config.h"

#include "ad-application.h"
#include "ad-patient-list.h"
#include "armdyn-db.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define N_PATIENTS 100000
#define N_RUNS 7

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static const char *first_names[] = {"Maria", "Giulia", "Luca", "Marco", "Anna", "José",
                                    "Zoë", "Jörg", "Niccolò", "Chiara", "Élodie", "Paolo"};
static const char *last_names[] = {"Rossi", "Bianchi", "Müller", "Muñoz", "Ferrari", "Esposito",
                                   "Lindqvist", "Russo", "Romano", "Gallo", "Conti", "Bruno"};

static char *big_store(void)
{
  const char *dir = g_file_test("/dev/shm", G_FILE_TEST_IS_DIR) ? "/dev/shm" : g_get_tmp_dir();
  char *path = g_build_filename(dir, "armdyn-bench-100k.db", NULL);
  g_autoptr(GError) error = NULL;
  g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  if (!db) {
    fprintf(stderr, "bench: %s\n", error->message);
    exit(1);
  }
  gint64 have = ad_patient_count(db, NULL);
  if (have >= N_PATIENTS)
    return path;
  printf("making %d patients in %s (once)…\n", N_PATIENTS, path);
  fflush(stdout);
  gint64 t0 = g_get_monotonic_time();
  for (gint64 i = have; i < N_PATIENTS; i++) {
    g_autoptr(AdPatient) p = ad_patient_new();
    /* Unique names: first + last + a number, so a search for a number or a
     * rare combination returns a handful of rows. */
    p->name = g_strdup_printf("%s %s %" G_GINT64_FORMAT, first_names[i % 12],
                              last_names[(i / 12) % 12], i);
    p->code = g_strdup_printf("R%06" G_GINT64_FORMAT, i);
    p->birth_date = g_strdup_printf("%04d-%02d-%02d", 1930 + (int)(i % 80), 1 + (int)(i % 12),
                                    1 + (int)(i % 28));
    p->sex = i % 2 ? AD_SEX_MALE : AD_SEX_FEMALE;
    p->mass_kg = 50.0 + (double)(i % 50);
    p->height_m = 1.50 + 0.01 * (double)(i % 40);
    if (ad_patient_add(db, p, &error) <= 0) {
      fprintf(stderr, "bench: %s\n", error->message);
      exit(1);
    }
  }
  printf("  %.1f s\n", (double)(g_get_monotonic_time() - t0) / 1e6);
  return path;
}

static char *bench_home; /* XDG folders of the started processes */

static double start_once(const char *app, const char *db, double *first_ms)
{
  g_autofree char *schema_dir = g_build_filename(BUILD_ROOT, "data", NULL);
  char **env = g_get_environ();
  env = g_environ_setenv(env, "ARMDYN_EXIT_WHEN_READY", "1", TRUE);
  env = g_environ_setenv(env, "GSETTINGS_BACKEND", "memory", TRUE);
  env = g_environ_setenv(env, "GSETTINGS_SCHEMA_DIR", schema_dir, FALSE);
  env = g_environ_setenv(env, "GDK_BACKEND", "x11", TRUE);
  env = g_environ_setenv(env, "NO_AT_BRIDGE", "1", TRUE);
  env = g_environ_setenv(env, "XDG_DATA_HOME", bench_home, TRUE);
  env = g_environ_setenv(env, "XDG_CONFIG_HOME", bench_home, TRUE);
  const char *argv[] = {app, "--db", db, NULL};
  g_autoptr(GError) error = NULL;
  g_autofree char *out = NULL;
  int status = 0;
  gint64 t0 = g_get_monotonic_time();
  g_autofree char *t0_text = g_strdup_printf("%" G_GINT64_FORMAT, t0);
  env = g_environ_setenv(env, "ARMDYN_BENCH_T0", t0_text, TRUE);
  gboolean ok = g_spawn_sync(NULL, (char **)argv, env, G_SPAWN_DEFAULT, NULL, NULL, &out, NULL,
                             &status, &error);
  g_strfreev(env);
  const char *ready = out ? g_strrstr(out, "armdyn: ready at ") : NULL;
  const char *first = out ? g_strrstr(out, "armdyn: first frame at ") : NULL;
  if (!ok || !ready || !first) {
    fprintf(stderr, "bench: armdyn did not report ready: %s\n",
            error ? error->message : (out ? out : "no output"));
    return -1.0;
  }
  /* Both times are measured by the application against our t0 (one
   * monotonic clock for every process). */
  *first_ms = g_ascii_strtod(first + strlen("armdyn: first frame at "), NULL);
  return g_ascii_strtod(ready + strlen("armdyn: ready at "), NULL);
}

static void bench_startup(const char *app, const char *label, const char *db)
{
  double ms[N_RUNS], first[N_RUNS];
  for (int i = 0; i < N_RUNS; i++) {
    ms[i] = start_once(app, db, &first[i]);
    if (ms[i] < 0)
      return;
  }
  qsort(ms, N_RUNS, sizeof ms[0], cmp_double);
  qsort(first, N_RUNS, sizeof first[0], cmp_double);
  printf("start, %s: first frame median %.0f ms (best %.0f); patients listed and drawn "
         "median %.0f ms (best %.0f, worst %.0f); %d runs, goal <= 500 ms\n",
         label, first[N_RUNS / 2], first[0], ms[N_RUNS / 2], ms[0], ms[N_RUNS - 1], N_RUNS);
}

static void bench_search(const char *path)
{
  g_autoptr(GError) error = NULL;
  g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  if (!db) {
    fprintf(stderr, "bench: %s\n", error->message);
    return;
  }
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 1000, 700);
  AdPatientList *list = AD_PATIENT_LIST(ad_patient_list_new());
  gtk_container_add(GTK_CONTAINER(win), GTK_WIDGET(list));
  gtk_widget_show_all(win);
  ad_patient_list_set_db(list, db);
  while (gtk_events_pending())
    gtk_main_iteration();

  const char *queries[] = {"rossi 4711", "niccolo", "MULLER", "R012345", "zoe lindqvist 99",
                           "nobody", ""};
  for (size_t q = 0; q < G_N_ELEMENTS(queries); q++) {
    double ms[N_RUNS];
    guint rows = 0;
    for (int i = 0; i < N_RUNS; i++) {
      ad_patient_list_set_search_text(list, "x"); /* a change every time */
      gint64 t0 = g_get_monotonic_time();
      ad_patient_list_set_search_text(list, queries[q]);
      /* Until the list has drawn its new rows. */
      while (gtk_events_pending())
        gtk_main_iteration();
      ms[i] = (double)(g_get_monotonic_time() - t0) / 1e3;
      rows = ad_patient_list_get_n_rows(list);
    }
    qsort(ms, N_RUNS, sizeof ms[0], cmp_double);
    /* The store's query alone, as the list makes it: what of the figure
     * is the store's and what is the list's. */
    double qms[N_RUNS];
    for (int i = 0; i < N_RUNS; i++) {
      gint64 t0 = g_get_monotonic_time();
      g_autoptr(GPtrArray) r = ad_patient_search(db, queries[q], AD_PATIENT_SORT_NAME, FALSE,
                                                 AD_PATIENT_LIST_MAX_ROWS + 1, NULL);
      qms[i] = (double)(g_get_monotonic_time() - t0) / 1e3;
    }
    qsort(qms, N_RUNS, sizeof qms[0], cmp_double);
    printf("search among %d patients for \"%s\": median %.1f ms, worst %.1f ms, %u rows shown "
           "(goal <= 50 ms); the store's query alone: median %.1f ms\n",
           N_PATIENTS, queries[q], ms[N_RUNS / 2], ms[N_RUNS - 1], rows, qms[N_RUNS / 2]);
  }
  ad_patient_list_set_db(list, NULL);
  gtk_widget_destroy(win);
}

int main(int argc, char **argv)
{
  if (!g_getenv("DISPLAY")) {
    printf("bench-app-startup: no X display; run it under xvfb-run.\n");
    return 0;
  }
  g_autofree char *schema_dir = g_build_filename(BUILD_ROOT, "data", NULL);
  g_setenv("GSETTINGS_SCHEMA_DIR", schema_dir, FALSE);
  g_setenv("GSETTINGS_BACKEND", "memory", TRUE);
  gtk_init(&argc, &argv);
  ad_application_load_style();
  const char *app = argc > 1 ? argv[1] : BUILD_ROOT "/app/armdyn";

  g_autofree char *tmp = g_dir_make_tmp("armdyn-bench-XXXXXX", NULL);
  bench_home = g_build_filename(tmp, "home", NULL);
  g_autofree char *demo = g_build_filename(tmp, "demo.db", NULL);
  g_autoptr(GError) error = NULL;
  if (!ad_db_create_demo(demo, &error)) {
    fprintf(stderr, "bench: %s\n", error->message);
    return 1;
  }
  g_autofree char *big = big_store();
  bench_startup(app, "demo store (3 patients)", demo);
  bench_startup(app, "100 000 patients (first 1000 listed)", big);
  bench_search(big);
  g_autofree char *wal = g_strconcat(demo, "-wal", NULL);
  g_autofree char *shm = g_strconcat(demo, "-shm", NULL);
  g_unlink(wal);
  g_unlink(shm);
  g_unlink(demo);
  /* The demo's videos, beside it. */
  g_autofree char *vids = g_strconcat(demo, "-videos", NULL);
  GDir *vd = g_dir_open(vids, 0, NULL);
  for (const char *n = vd ? g_dir_read_name(vd) : NULL; n; n = g_dir_read_name(vd)) {
    g_autofree char *f = g_build_filename(vids, n, NULL);
    g_unlink(f);
  }
  if (vd)
    g_dir_close(vd);
  g_rmdir(vids);
  /* What the started processes left there (recent files). */
  g_autofree char *recent = g_build_filename(bench_home, "recently-used.xbel", NULL);
  g_unlink(recent);
  g_rmdir(bench_home);
  g_free(bench_home);
  g_rmdir(tmp);
  return 0;
}
