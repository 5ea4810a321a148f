/* ad-demo-lab.h — private: the virtual-lab measurements of the demo store. */
#ifndef AD_DEMO_LAB_H
#define AD_DEMO_LAB_H

#include "ad-db.h"

/* Adds cameras, calibrations, a static and a dynamic trial with their
 * digitised points to `session_id`, inside the caller's transaction. */
gboolean ad_demo_add_measurements(AdDb *db, gint64 session_id, GError **error);

#endif
