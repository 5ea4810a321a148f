/* test-digitiser-track-clusters.c — the digitiser's tracking job groups
 * the markers into rigid clusters by the trial's protocol (issue 10: a
 * 4th/5th cluster marker was tracked ungrouped because the job used the
 * default protocol's names).
 *   test-digitiser-track-clusters clusters-thorax.csv
 * Truth: the protocol file itself (arm_4 = UA4 on the upper arm,
 * forearm_4 = FA4 on the forearm, hand_4 = MC2 on the hand), read by the
 * core protocol reader; the default protocol knows none of those. */
#include "ad-digitiser-track.h"

#include <glib.h>
#include <string.h>

static int failures;

static void expect(int cond, const char *what)
{
  if (!cond) {
    g_printerr("FAIL: %s\n", what);
    failures++;
  }
}

int main(int argc, char **argv)
{
  if (argc != 2) {
    g_printerr("usage: test-digitiser-track-clusters PROTOCOL.csv\n");
    return 2;
  }
  AdProtocol p;
  AdError err;
  ad_error_clear(&err);
  if (ad_protocol_read(&p, argv[1], &err) != AD_OK) {
    g_printerr("FAIL: %s\n", err.message);
    return 1;
  }
  const char *labels[] = {"UA1", "UA2", "UA3", "UA4", "FA1", "FA4", "HA1", "MC2", "SHO", "C7"};
  const int want[] = {0, 0, 0, 0, 1, 1, 2, 2, -1, -1};
  const int n = (int)G_N_ELEMENTS(labels);
  AdDigTrackJob job;
  memset(&job, 0, sizeof job);
  job.n_markers = n;
  /* The trial's protocol: every cluster marker on its segment. */
  ad_dig_track_job_set_markers(&job, labels, &p);
  expect(job.cluster != NULL, "clusters set");
  for (int k = 0; job.cluster && k < n; k++) {
    g_autofree char *what = g_strdup_printf("%s: cluster %d, want %d", labels[k],
                                            job.cluster[k], want[k]);
    expect(job.cluster[k] == want[k], what);
  }
  /* No protocol: the default's names, as before (UA4 and FA4 ungrouped;
   * MC2 is the default's static hand landmark: the hand). */
  ad_dig_track_job_set_markers(&job, labels, NULL);
  expect(job.cluster && job.cluster[3] == -1 && job.cluster[5] == -1 && job.cluster[0] == 0,
         "default protocol: UA4, FA4 ungrouped");
  /* NULL labels: no clusters. */
  ad_dig_track_job_set_markers(&job, NULL, &p);
  expect(job.cluster == NULL, "no labels: no clusters");
  g_free(job.cluster);
  if (failures == 0)
    g_print("digitiser track clusters: %d markers grouped by the trial's protocol\n", n);
  return failures ? 1 : 0;
}
