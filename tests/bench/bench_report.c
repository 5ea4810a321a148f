/* bench_report.c — the PDF report of the demo session (issue 14, DESIGN §6:
 * goal ≤ 1 s). Not a test: it prints figures.
 *
 * The demo database with an analysis of its lift trial shaped as
 * `armdyn-cli analyse --trial` stores it (240 frames at 60 Hz: torques,
 * angles, moments, hand path and speed, 15 peaks, the subject model), or
 * the store given as argument (e.g. a demo database analysed with the
 * CLI). Times: reading the store into the report model and laying out
 * the pages; writing the PDF; drawing one page for the preview; all of it
 * as `armdyn-cli report` does. Medians of 15 runs, wall and CPU.
 * Run: build/tests/bench/bench-report [STORE SESSION_ID]
 */
#include "ad-report-doc.h"

#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define RUNS 15

static double now_ms(void) { return (double)g_get_monotonic_time() / 1000.0; }

static double cpu_ms(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n)
{
  qsort(v, (size_t)n, sizeof *v, cmp);
  return v[n / 2];
}

/* An analysis of the demo's lift trial as the CLI stores it. */
static void add_analysis(AdDb *db, gint64 session_id)
{
  g_autoptr(GPtrArray) trials = ad_trial_list(db, session_id, NULL);
  gint64 trial = 0;
  for (guint i = 0; trials && i < trials->len; i++)
    if (((AdTrial *)trials->pdata[i])->kind == AD_TRIAL_DYNAMIC)
      trial = ((AdTrial *)trials->pdata[i])->id;
  g_autoptr(AdAnalysisRecord) a = ad_analysis_record_new();
  a->trial_id = trial;
  a->parameters = g_strdup(
      "--mass=62\n--height=1.66\n--trial=2\nmodel=1.736 0.117 0.151 0.00389 0.01297 0.01297 "
      "0.992 0.1142 0.1514 0.00193 0.00642 0.00642 0.372 0.0388 0.0379 0.000116 0.000193 "
      "0.000193 1.659 0 0 -9.81 0 0 0 0.5 0.4 1.2\n");
  a->engine_version = g_strdup("armdyn bench");
  static const char *const series[] = {
      "T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2", "shoulder_flexion",
      "shoulder_abduction", "shoulder_rotation", "elbow_flexion", "pronation", "wrist_flexion",
      "wrist_deviation", "rcond", "hand_x", "hand_y", "hand_z", "hand_speed",
      "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
      "elbow_flexion_moment", "elbow_pronation_moment", "wrist_flexion_moment",
      "wrist_radial_dev_moment", "near_singular"};
  enum { N = 240 };
  double v[N];
  for (size_t k = 0; k < G_N_ELEMENTS(series); k++) {
    for (int i = 0; i < N; i++) {
      double t = i / 60.0;
      v[i] = k == 14 ? 0.3 : k == 26 ? 0 : k >= 15 && k <= 17 ? 0.5 + 0.3 * sin(t + (double)k)
                                                               : sin(1.5 * t + (double)k);
    }
    ad_analysis_record_add_series(a, series[k], "N.m", 0, 60, v, N);
  }
  for (size_t k = 0; k < G_N_ELEMENTS(series); k++) {
    if (k == 14 || (k >= 7 && k <= 13) || (k >= 15 && k <= 17) || k == 26)
      continue;
    g_autofree gchar *name =
        g_strdup_printf("peak %s", k == 18 ? "hand speed" : series[k]);
    ad_analysis_record_add_peak(a, name, k == 18 ? "m/s" : "N.m", 1.0 + (double)k, 1.0);
  }
  if (!ad_analysis_add(db, a, NULL))
    fprintf(stderr, "bench-report: could not store the analysis\n");
}

int main(int argc, char **argv)
{
  g_autofree gchar *dir = g_dir_make_tmp("armdyn-bench-report-XXXXXX", NULL);
  g_autofree gchar *path = NULL;
  gint64 session = 1;
  if (argc >= 3) {
    path = g_strdup(argv[1]);
    session = g_ascii_strtoll(argv[2], NULL, 10);
  } else {
    path = g_build_filename(dir, "demo.db", NULL);
    if (!ad_db_create_demo(path, NULL)) {
      fprintf(stderr, "bench-report: cannot make the demo store\n");
      return 1;
    }
  }
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  if (!db) {
    fprintf(stderr, "bench-report: %s\n", err->message);
    return 1;
  }
  if (argc < 3)
    add_analysis(db, session);
  g_autofree gchar *pdf = g_build_filename(dir, "report.pdf", NULL);
  double load_w[RUNS], load_c[RUNS], pdf_w[RUNS], pdf_c[RUNS], page_w[RUNS], all_w[RUNS];
  guint pages = 0;
  gsize bytes = 0;
  cairo_surface_t *screen = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 600, 850);
  for (int r = 0; r < RUNS; r++) {
    AdReportOptions opt = {"Officina Mobilità Torino", "Via Roma 1\n10100 Torino", NULL, 0};
    double w0 = now_ms(), c0 = cpu_ms();
    AdReportDoc *doc = ad_report_doc_load(db, session, NULL, 0, &opt, &err);
    double w1 = now_ms(), c1 = cpu_ms();
    if (!doc) {
      fprintf(stderr, "bench-report: %s\n", err->message);
      return 1;
    }
    if (!ad_report_doc_write_pdf(doc, pdf, &err)) {
      fprintf(stderr, "bench-report: %s\n", err->message);
      return 1;
    }
    double w2 = now_ms(), c2 = cpu_ms();
    cairo_t *cr = cairo_create(screen);
    cairo_scale(cr, 600 / AD_REPORT_PAGE_WIDTH, 600 / AD_REPORT_PAGE_WIDTH);
    ad_report_doc_draw_page(doc, cr, 1);
    cairo_destroy(cr);
    cairo_surface_flush(screen);
    double w3 = now_ms();
    pages = ad_report_doc_n_pages(doc);
    ad_report_doc_free(doc);
    load_w[r] = w1 - w0, load_c[r] = c1 - c0;
    pdf_w[r] = w2 - w1, pdf_c[r] = c2 - c1;
    page_w[r] = w3 - w2;
    all_w[r] = w2 - w0;
  }
  g_autofree gchar *contents = NULL;
  g_file_get_contents(pdf, &contents, &bytes, NULL);
  cairo_surface_destroy(screen);
  printf("report of session %lld: %u pages, %zu bytes of PDF (%d runs, medians)\n",
         (long long)session, pages, (size_t)bytes, RUNS);
  printf("  store → model → pages laid out   %7.1f ms wall  %7.1f ms CPU\n",
         median(load_w, RUNS), median(load_c, RUNS));
  printf("  PDF drawn and written            %7.1f ms wall  %7.1f ms CPU\n",
         median(pdf_w, RUNS), median(pdf_c, RUNS));
  printf("  whole report (goal <= 1000 ms)   %7.1f ms wall\n", median(all_w, RUNS));
  printf("  one page for the preview (600 px wide) %5.1f ms wall\n", median(page_w, RUNS));
  ad_db_close(db);
  g_unlink(pdf);
  if (argc < 3) {
    g_autofree gchar *wal = g_strconcat(path, "-wal", NULL);
    g_autofree gchar *shm = g_strconcat(path, "-shm", NULL);
    g_unlink(path), g_unlink(wal), g_unlink(shm);
  }
  g_rmdir(dir);
  return 0;
}
