/* armdyn-db.h — the whole public API of the ArmDyn store (db/).
 * Include this, or the one header of the aggregate you use. */
#ifndef ARMDYN_DB_H
#define ARMDYN_DB_H

#include "ad-db.h"
#include "ad-patient.h"
#include "ad-session.h"
#include "ad-camera.h"
#include "ad-calibration-save.h"
#include "ad-calibration-draft.h"
#include "ad-trial.h"
#include "ad-points.h"
#include "ad-point-views.h"
#include "ad-analysis.h"
#include "ad-analysis-exclusions.h"
#include "ad-trial-analyse.h"
#include "ad-trial-settings.h"
#include "ad-trial-markers.h"
#include "ad-report.h"
#include "ad-protocol.h"
#include "ad-audit.h"

#endif
