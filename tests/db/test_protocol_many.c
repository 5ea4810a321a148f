/* Issue 10, "any number ≥ 3 per segment", in the store: protocols with
 * more markers on a segment than the old limit of 8 pass through
 * protocol_markers.analysis_role (schema v9, whose CHECK only asks for a
 * non-empty text: no schema step) and come back as the same analysis
 * protocol; roles beyond the limit of 32 and holes are refused naming the
 * protocol and the marker's row.
 *
 * Truth: the rows written here (the protocol a file would give), compared
 * field by field and byte for byte with what the store returns.
 */
#include "db-test.h"

#include <string.h>

enum { N_ARM = 12, N_FORE = AD_SEG_MARKERS_MAX };

/* The default protocol's 16 rows, arm_4 … arm_12, forearm_4 … forearm_32
 * and MC2 also as hand_4. */
static size_t many_rows(AdProtocolRow *r, gchar **owned)
{
  static const char *const base[][2] = {
      {"shoulder_centre", "SHO"}, {"elbow_lateral", "ELL"}, {"elbow_medial", "ELM"},
      {"wrist_radial", "WRR"},    {"wrist_ulnar", "WRU"},   {"hand_radial", "MC2"},
      {"hand_ulnar", "MC5"},      {"arm_1", "UA1"},         {"arm_2", "UA2"},
      {"arm_3", "UA3"},           {"forearm_1", "FA1"},     {"forearm_2", "FA2"},
      {"forearm_3", "FA3"},       {"hand_1", "HA1"},        {"hand_2", "HA2"},
      {"hand_3", "HA3"},          {"hand_4", "MC2"}};
  size_t n = 0, o = 0;
  for (size_t i = 0; i < G_N_ELEMENTS(base); i++, n++)
    r[n] = (AdProtocolRow){base[i][0], base[i][1], (long)n + 2};
  for (int s = 0; s < 2; s++)
    for (int k = 4; k <= (s == 0 ? N_ARM : N_FORE); k++, n++) {
      owned[o] = g_strdup_printf("%s_%d", s == 0 ? "arm" : "forearm", k);
      owned[o + 1] = g_strdup_printf("%s%d", s == 0 ? "UA" : "FA", k);
      r[n] = (AdProtocolRow){owned[o], owned[o + 1], (long)n + 2};
      o += 2;
    }
  return n;
}

static const AdProtocolMarker *by_label(const AdMarkerProtocol *mp, const char *label)
{
  for (guint i = 0; i < mp->markers->len; i++)
    if (strcmp(g_array_index(mp->markers, AdProtocolMarker, i).label, label) == 0)
      return &g_array_index(mp->markers, AdProtocolMarker, i);
  return NULL;
}

static void test_store_many(void)
{
  AdProtocolRow r[128];
  gchar *owned[128] = {0};
  size_t n = many_rows(r, owned);
  AdProtocol p, q;
  AdError e;
  ad_error_clear(&e);
  AD_CHECK_MSG(ad_protocol_from_rows(&p, r, n, "many.csv", &e) == AD_OK, "%s", e.message);
  AD_CHECK(ad_protocol_n_markers(&p, 0) == N_ARM && ad_protocol_n_markers(&p, 1) == N_FORE &&
           ad_protocol_n_markers(&p, 2) == 4);
  gchar *path = db_test_path("many.db");
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  g_free(path);
  AD_CHECK(db != NULL);
  if (db) {
    gint64 id = ad_marker_protocol_store(db, "many", &p, &err);
    AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
    g_clear_error(&err);
    AD_CHECK(ad_marker_protocol_store(db, "many", &p, NULL) == id); /* the same: reused */
    AdMarkerProtocol *mp = ad_marker_protocol_get(db, id, NULL);
    /* 16 + 9 + 29 roles, MC2 once with two */
    AD_CHECK_MSG(mp && mp->markers->len == 16 + (N_ARM - 3) + (N_FORE - 3), "%u markers",
                 mp ? mp->markers->len : 0);
    const AdProtocolMarker *m12 = mp ? by_label(mp, "UA12") : NULL;
    const AdProtocolMarker *m32 = mp ? by_label(mp, "FA32") : NULL;
    const AdProtocolMarker *mc2 = mp ? by_label(mp, "MC2") : NULL;
    AD_CHECK(m12 && m12->dynamic && m12->segment == AD_SEGMENT_ARM &&
             g_strcmp0(m12->analysis_role, "arm_12") == 0);
    AD_CHECK(m32 && m32->dynamic && m32->segment == AD_SEGMENT_FOREARM &&
             g_strcmp0(m32->analysis_role, "forearm_32") == 0);
    AD_CHECK(mc2 && g_strcmp0(mc2->analysis_role, "hand_radial hand_4") == 0);
    memset(&q, 0x5a, sizeof q);
    AD_CHECK(ad_marker_protocol_analysis_by_id(db, id, &q, &err));
    g_clear_error(&err);
    AD_CHECK_MSG(memcmp(&p, &q, sizeof p) == 0, "the stored protocol differs from the rows");
    for (int k = 0; k < N_FORE; k++) {
      gchar *want = g_strdup_printf("FA%d", k + 1);
      AD_CHECK_MSG(strcmp(ad_protocol_marker(&q, 1, k), want) == 0, "forearm %d: %s", k,
                   ad_protocol_marker(&q, 1, k));
      g_free(want);
    }
    ad_marker_protocol_free(mp);
    ad_db_close(db);
  }
  for (size_t i = 0; i < G_N_ELEMENTS(owned); i++)
    g_free(owned[i]);
}

/* A protocol of the window's kind: 7 landmarks and n_arm dynamic arm
 * markers, 3 forearm and 3 hand ones, no analysis_role (roles from the
 * segment and order). */
static AdMarkerProtocol *derived(int n_arm)
{
  AdMarkerProtocol *p = ad_marker_protocol_new("derived");
  static const char *const lm[] = {"S", "L", "M", "R", "U", "P2", "P5"};
  static const AdSegment lseg[] = {AD_SEGMENT_TRUNK,   AD_SEGMENT_ARM,  AD_SEGMENT_ARM,
                                   AD_SEGMENT_FOREARM, AD_SEGMENT_FOREARM, AD_SEGMENT_HAND,
                                   AD_SEGMENT_HAND};
  int i = 0;
  for (; i < 7; i++)
    ad_marker_protocol_add_marker(p, i, lm[i], lseg[i], FALSE);
  for (int k = 1; k <= n_arm; k++, i++) {
    gchar *l = g_strdup_printf("A%d", k);
    ad_marker_protocol_add_marker(p, i, l, AD_SEGMENT_ARM, TRUE);
    g_free(l);
  }
  for (int s = 1; s <= 2; s++)
    for (int k = 1; k <= 3; k++, i++) {
      gchar *l = g_strdup_printf("%c%d", s == 1 ? 'F' : 'H', k);
      ad_marker_protocol_add_marker(p, i, l, (AdSegment)s, TRUE);
      g_free(l);
    }
  return p;
}

static void test_derived_and_refused(void)
{
  AdProtocol q;
  GError *err = NULL;
  /* 12 arm markers without roles: arm_1 … arm_12 by order */
  AdMarkerProtocol *p = derived(12);
  AD_CHECK_MSG(ad_marker_protocol_to_analysis(p, &q, &err), "%s", err ? err->message : "");
  g_clear_error(&err);
  AD_CHECK(ad_protocol_n_markers(&q, 0) == 12 && strcmp(ad_protocol_marker(&q, 0, 11), "A12") == 0);
  ad_marker_protocol_free(p);
  /* 33: the 33rd (row 40) is beyond the limit, not silently left out */
  p = derived(33);
  AD_CHECK(!ad_marker_protocol_to_analysis(p, &q, &err));
  AD_CHECK_MSG(err && strstr(err->message, "“derived”, marker:40: role 'arm_33' is beyond the "
                                           "limit of 32 markers per segment"),
               "%s", err ? err->message : "");
  g_clear_error(&err);
  ad_marker_protocol_free(p);
  /* given roles: arm_40 beyond the limit; a hole (arm_4, arm_6) */
  p = derived(5);
  AdProtocolMarker *a4 = &g_array_index(p->markers, AdProtocolMarker, 10);
  AdProtocolMarker *a5 = &g_array_index(p->markers, AdProtocolMarker, 11);
  a4->analysis_role = g_strdup("arm_40");
  AD_CHECK(!ad_marker_protocol_to_analysis(p, &q, &err));
  AD_CHECK_MSG(err && strstr(err->message, "marker:11: role 'arm_40' is beyond the limit"), "%s",
               err ? err->message : "");
  g_clear_error(&err);
  g_free(a4->analysis_role);
  a4->analysis_role = g_strdup("arm_6");
  a5->analysis_role = g_strdup("arm_4");
  AD_CHECK_MSG(!ad_marker_protocol_to_analysis(p, &q, &err), "a hole accepted");
  AD_CHECK_MSG(err && strstr(err->message, "marker:11: role 'arm_6' given without 'arm_5'"),
               "%s", err ? err->message : "");
  g_clear_error(&err);
  ad_marker_protocol_free(p);
}

int main(void)
{
  AD_TEST_RUN(test_store_many);
  AD_TEST_RUN(test_derived_and_refused);
  db_test_cleanup();
  return ad_test_finish();
}
