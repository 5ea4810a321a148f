/* ad-arm-plots.c — the table behind ad-arm-plots.h: the arm's standard
 * plots, their quantities and words (ui/render). Column names are those
 * of app/cli/cmd-analyse.c, series names those of app/cli/cli-db-store.c.
 */
#include "config.h"

#include "ad-arm-plots.h"

#include <glib/gi18n-lib.h>
#include <string.h>

#define DEG (180.0 / 3.14159265358979323846)

static const AdArmQuantity angles[] = {
    {"shoulder_flexion_deg", "shoulder_flexion", N_("Shoulder flexion"), 1, DEG},
    {"shoulder_abduction_deg", "shoulder_abduction", N_("Shoulder abduction"), 1, DEG},
    {"shoulder_rotation_deg", "shoulder_rotation", N_("Shoulder internal rotation"), 1, DEG},
    {"elbow_flexion_deg", "elbow_flexion", N_("Elbow flexion"), 1, DEG},
    {"pronation_deg", "pronation", N_("Forearm pronation"), 1, DEG},
    {"wrist_flexion_deg", "wrist_flexion", N_("Wrist flexion"), 1, DEG},
    {"wrist_radial_deviation_deg", "wrist_deviation", N_("Wrist radial deviation"), 1, DEG},
};

static const AdArmQuantity moments[] = {
    {"shoulder_flexion_Nm", "shoulder_flexion_moment", N_("Shoulder flexion"), 1, 1},
    {"shoulder_abduction_Nm", "shoulder_abduction_moment", N_("Shoulder abduction"), 1, 1},
    {"shoulder_int_rotation_Nm", "shoulder_int_rotation_moment", N_("Shoulder internal rotation"),
     1, 1},
    {"elbow_flexion_Nm", "elbow_flexion_moment", N_("Elbow flexion"), 1, 1},
    {"elbow_pronation_Nm", "elbow_pronation_moment", N_("Forearm pronation"), 1, 1},
    {"wrist_flexion_Nm", "wrist_flexion_moment", N_("Wrist flexion"), 1, 1},
    {"wrist_radial_dev_Nm", "wrist_radial_dev_moment", N_("Wrist radial deviation"), 1, 1},
};

/* The eq. 27 symbols are the labels: they are the paper's names. */
static const AdArmQuantity torques[] = {
    {"T10x1", "T10x1", "T10x1", 1, 1}, {"T10y1", "T10y1", "T10y1", 1, 1},
    {"T10z1", "T10z1", "T10z1", 1, 1}, {"T12y1", "T12y1", "T12y1", 1, 1},
    {"T21x2", "T21x2", "T21x2", 1, 1}, {"T32y2", "T32y2", "T32y2", 1, 1},
    {"T32z2", "T32z2", "T32z2", 1, 1},
};

static const AdArmQuantity speed[] = {
    {"hand_speed_m_s", "hand_speed", N_("Hand speed"), 1, 1},
};

static const AdArmQuantity workspace[] = {
    {"hand_x_m", "hand_x", N_("Hand X"), 100, 100},
    {"hand_y_m", "hand_y", N_("Hand Y"), 100, 100},
    {"hand_z_m", "hand_z", N_("Hand Z"), 100, 100},
};

/* Issue 10: with ISB thorax markers (app/cli/cli-exclusions.c's columns,
 * db ad_analysis_record_add_thorax's series). */
static const AdArmQuantity thorax[] = {
    {"shoulder_flexion_thorax_deg", "shoulder_flexion_thorax",
     N_("Shoulder flexion (thorax)"), 1, DEG},
    {"shoulder_abduction_thorax_deg", "shoulder_abduction_thorax",
     N_("Shoulder abduction (thorax)"), 1, DEG},
    {"shoulder_rotation_thorax_deg", "shoulder_rotation_thorax",
     N_("Shoulder internal rotation (thorax)"), 1, DEG},
};

#define N(a) (sizeof a / sizeof a[0])

static const struct {
  const char *name;
  const AdArmQuantity *q;
  size_t n;
} plots[AD_ARM_N_PLOTS] = {
    [AD_ARM_PLOT_ANGLES] = {"angles", angles, N(angles)},
    [AD_ARM_PLOT_MOMENTS] = {"moments", moments, N(moments)},
    [AD_ARM_PLOT_TORQUES] = {"torques", torques, N(torques)},
    [AD_ARM_PLOT_SPEED] = {"speed", speed, N(speed)},
    [AD_ARM_PLOT_WORKSPACE] = {"workspace", workspace, N(workspace)},
    [AD_ARM_PLOT_THORAX] = {"thorax", thorax, N(thorax)},
};

const AdArmQuantity *ad_arm_plot_quantities(AdArmPlotKind k, size_t *n)
{
  if ((int)k < 0 || k >= AD_ARM_N_PLOTS) {
    *n = 0;
    return NULL;
  }
  *n = plots[k].n;
  return plots[k].q;
}

const char *ad_arm_label(const AdArmQuantity *q)
{
  return q->label[0] == 'T' && q->label[1] >= '0' && q->label[1] <= '9' ? q->label
                                                                        : _(q->label);
}

bool ad_arm_plot_kind_from_name(const char *name, AdArmPlotKind *k)
{
  for (int i = 0; i < AD_ARM_N_PLOTS; i++)
    if (name && strcmp(name, plots[i].name) == 0) {
      *k = (AdArmPlotKind)i;
      return true;
    }
  return false;
}

const char *ad_arm_plot_name(AdArmPlotKind k)
{
  return (int)k >= 0 && k < AD_ARM_N_PLOTS ? plots[k].name : "";
}

void ad_arm_plot_style(size_t i, AdColor *color, AdLineStyle *style)
{
  *color = ad_color_for_index(i);
  *style = ad_line_style_for_index(i);
}

AdPlot ad_arm_plot_new(AdArmPlotKind k)
{
  AdPlot p = ad_plot_default();
  p.x_label = _("Time (s)");
  p.empty_text = _("No analysed frame to plot");
  switch (k) {
  case AD_ARM_PLOT_ANGLES:
    p.title = _("Joint angles");
    p.y_label = _("Angle (°)");
    break;
  case AD_ARM_PLOT_MOMENTS:
    p.title = _("Net joint moments");
    p.y_label = _("Moment (N·m)");
    break;
  case AD_ARM_PLOT_TORQUES:
    p.title = _("Joint torques (eq. 27)");
    p.y_label = _("Torque (N·m)");
    break;
  case AD_ARM_PLOT_THORAX:
    p.title = _("Shoulder angles relative to the thorax");
    p.y_label = _("Angle (°)");
    break;
  case AD_ARM_PLOT_SPEED:
    p.title = _("Hand speed");
    p.y_label = _("Speed (m/s)");
    break;
  case AD_ARM_PLOT_WORKSPACE:
  default:
    p.title = _("Hand position");
    p.y_label = _("Position (cm)");
    break;
  }
  return p;
}

AdWorkspace ad_arm_workspace_new(void)
{
  AdWorkspace ws = ad_workspace_default();
  ws.title = _("Workspace of the hand");
  ws.plane_titles[AD_WS_PLANE_SAGITTAL] = _("Sagittal");
  ws.plane_titles[AD_WS_PLANE_FRONTAL] = _("Frontal");
  ws.plane_titles[AD_WS_PLANE_TRANSVERSE] = _("Transverse");
  ws.axis_labels[0] = _("X anterior (cm)");
  ws.axis_labels[1] = _("Y left (cm)");
  ws.axis_labels[2] = _("Z up (cm)");
  ws.hull_label = _("Hull");
  ws.reachable_label = _("Reachable");
  ws.not_reached_label = _("Not reached in the trials");
  ws.unreachable_label = _("Out of reach");
  ws.empty_text = _("No hand position to plot");
  return ws;
}
