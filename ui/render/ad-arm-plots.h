/* ad-arm-plots.h — what each of the arm's standard plots shows (ui/render):
 * the quantities of "angles", "moments", "torques", "speed" and
 * "workspace", where each comes from (the column of the file that
 * `armdyn-cli analyse --out` writes, the series name that the store
 * keeps, app/cli/cli-db-store.c), its legend label and the factor from
 * the stored unit to the display unit (DESIGN §3: degrees, N·m, m/s,
 * cm). One table, so that `armdyn-cli plot`, the Results screen and the
 * report draw the same plots with the same words.
 */
#ifndef AD_ARM_PLOTS_H
#define AD_ARM_PLOTS_H

#include "ad-plot.h"

#include <stdbool.h>
#include <stddef.h>

typedef enum {
  AD_ARM_PLOT_ANGLES,    /* the 7 joint angles, ° */
  AD_ARM_PLOT_MOMENTS,   /* the 7 clinical net joint moments, N·m */
  AD_ARM_PLOT_TORQUES,   /* the 7 torque components of eq. 27, N·m */
  AD_ARM_PLOT_SPEED,     /* hand speed, m/s */
  AD_ARM_PLOT_WORKSPACE, /* hand path x, y, z, cm */
  AD_ARM_PLOT_THORAX,    /* issue 10: shoulder angles relative to the thorax, ° (when the
                            protocol has thorax markers) */
  AD_ARM_N_PLOTS
} AdArmPlotKind;

typedef struct {
  const char *column;  /* column of analyse --out, e.g. "elbow_flexion_deg" */
  const char *series;  /* stored series name, e.g. "elbow_flexion" */
  const char *label;   /* untranslated legend label (N_), see ad_arm_label() */
  double column_scale; /* column's unit → display unit */
  double series_scale; /* stored series' unit (SI) → display unit */
} AdArmQuantity;

/* The quantities of plot `k`, *n of them (static storage). */
const AdArmQuantity *ad_arm_plot_quantities(AdArmPlotKind k, size_t *n);

/* The translated legend label of a quantity. */
const char *ad_arm_label(const AdArmQuantity *q);

/* "angles" → AD_ARM_PLOT_ANGLES… (the names of `plot --what`); false for
 * an unknown name. */
bool ad_arm_plot_kind_from_name(const char *name, AdArmPlotKind *k);
const char *ad_arm_plot_name(AdArmPlotKind k);

/* A plot with the title, axis labels (units) and empty text of kind k,
 * translated; series none (the caller adds them, ad_arm_plot_series()
 * gives their colour and style). */
AdPlot ad_arm_plot_new(AdArmPlotKind k);
/* Colour and line style of the i-th quantity of a plot. */
void ad_arm_plot_style(size_t i, AdColor *color, AdLineStyle *style);

/* A workspace description with its plane titles, axis labels and legend
 * words translated; paths, hull and controls none. */
AdWorkspace ad_arm_workspace_new(void);

#endif
