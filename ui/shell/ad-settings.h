/* ad-settings.h — names of the GSettings keys of org.armdyn.ArmDyn.
 *
 * The schema is data/org.armdyn.ArmDyn.gschema.xml; every key is read and
 * written through these names so that a typo is a compile error.
 */
#ifndef AD_SETTINGS_H
#define AD_SETTINGS_H

#define AD_SETTINGS_ANGLE_UNIT "angle-unit"             /* enum: degrees, radians */
#define AD_SETTINGS_LENGTH_UNIT "length-unit"           /* enum: centimetres, millimetres, metres */
#define AD_SETTINGS_CUTOFF_HZ "cutoff-hz"               /* double, Hz, 1–30 */
#define AD_SETTINGS_WORKSHOP_NAME "workshop-name"       /* string */
#define AD_SETTINGS_WORKSHOP_ADDRESS "workshop-address" /* string, may hold newlines */
#define AD_SETTINGS_WORKSHOP_LOGO "workshop-logo"       /* string, file path or "" */
#define AD_SETTINGS_LAST_TECHNICIAN "last-technician"   /* string, "" for none */
#define AD_SETTINGS_RECENT_DATABASES "recent-databases" /* as, most recent first */
#define AD_SETTINGS_FIRST_RUN "first-run"               /* boolean */
#define AD_SETTINGS_WINDOW_WIDTH "window-width"         /* int, px */
#define AD_SETTINGS_WINDOW_HEIGHT "window-height"       /* int, px */
#define AD_SETTINGS_WINDOW_MAXIMIZED "window-maximized" /* boolean */
#define AD_SETTINGS_LAST_EXPORT_FOLDER "last-export-folder" /* string, folder path or "" */

/* How many recent databases the menu lists. */
#define AD_RECENT_DATABASES_MAX 8

#endif
