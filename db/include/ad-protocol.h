/* ad-protocol.h — marker protocols and calibration cube definitions, kept
 * as data in the store (DESIGN §4): a trial names its protocol, a
 * calibration its cube. The default protocol of DESIGN §4 is present in
 * every store ("armdyn-default"); cube definitions come from the data
 * files of the calibration stage and are stored when first used.
 */
#ifndef AD_PROTOCOL_H
#define AD_PROTOCOL_H

#include "ad-db.h"

#include "armdyn/protocol.h"

G_BEGIN_DECLS

typedef enum {
  AD_SEGMENT_ARM = 0,
  AD_SEGMENT_FOREARM,
  AD_SEGMENT_HAND,
  AD_SEGMENT_TRUNK
} AdSegment;

typedef struct {
  int index;          /* marker index used by the digitised points */
  gchar *label;       /* "UA1", "ELL"… unique within the protocol */
  AdSegment segment;
  gboolean dynamic;   /* FALSE: static trial only; TRUE: also in dynamic trials */
  gchar *analysis_role; /* schema 9: the analysis role(s) (core protocol.h names, two
                           separated by a space: one static, one dynamic), or NULL =
                           from its segment and order (ad_marker_protocol_to_analysis) */
} AdProtocolMarker;

typedef struct {
  gint64 id;
  gchar *name;         /* unique */
  gchar *description;  /* may be NULL */
  GArray *markers;     /* of AdProtocolMarker, by index */
  int shoulder_method; /* schema 9: core AdShoulderMethod (acromion, score) */
} AdMarkerProtocol;

AdMarkerProtocol *ad_marker_protocol_new(const char *name);
void ad_marker_protocol_free(AdMarkerProtocol *p); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdMarkerProtocol, ad_marker_protocol_free)
void ad_marker_protocol_add_marker(AdMarkerProtocol *p, int index, const char *label,
                                   AdSegment segment, gboolean dynamic);

/* Sets the analysis role(s) of the marker added last (copied; NULL = none). */
void ad_marker_protocol_set_role(AdMarkerProtocol *p, const char *analysis_role);

/* Saves a protocol with its markers in one transaction (name, index and
 * label unique). Returns the id or 0. */
gint64 ad_marker_protocol_add(AdDb *db, AdMarkerProtocol *p, GError **error);
/* By id, or NULL with AD_DB_ERROR_NOT_FOUND. */
AdMarkerProtocol *ad_marker_protocol_get(AdDb *db, gint64 id, GError **error);
/* By name, or NULL with AD_DB_ERROR_NOT_FOUND. */
AdMarkerProtocol *ad_marker_protocol_get_by_name(AdDb *db, const char *name, GError **error);

#define AD_DEFAULT_PROTOCOL_NAME "armdyn-default"

/* ad-protocol-analysis.c: the analysis protocol (core protocol.h: which
 * marker label plays which role, 3 to 32 dynamic markers per segment, the
 * thorax, the shoulder-centre method) of a stored protocol. A marker
 * without analysis_role gets one from its segment and order among the
 * markers of its segment and kind that have none: dynamic arm_1, arm_2… (forearm_…,
 * hand_…); static shoulder_centre (trunk), elbow_lateral then
 * elbow_medial (arm), wrist_radial, wrist_ulnar (forearm), hand_radial,
 * hand_ulnar (hand); further ones none. FALSE with INVALID naming the
 * protocol and the reason (a role missing, given twice, unknown). */
gboolean ad_marker_protocol_to_analysis(const AdMarkerProtocol *p, AdProtocol *out,
                                        GError **error);
/* Stores an analysis protocol (e.g. a protocol file of the CLI, core
 * ad_protocol_read) as `name`: one marker per name with its role(s) as
 * analysis_role (a name with a static and a dynamic role: both, and
 * dynamic), segments from the roles (shoulder centre and thorax: trunk),
 * and its shoulder method. When a protocol of that name is stored
 * already, it must hold the same roles (then its id is returned), else
 * INVALID. Returns the id or 0. */
gint64 ad_marker_protocol_store(AdDb *db, const char *name, const AdProtocol *p, GError **error);
/* Sets trial_id's protocol (audited as an update of the trial, detail
 * "protocol"); NOT_FOUND for an unknown trial or protocol. */
gboolean ad_trial_set_protocol(AdDb *db, gint64 trial_id, gint64 protocol_id, GError **error);

/* The same for a stored protocol by id (0 = the default protocol, as a
 * trial without one). */
gboolean ad_marker_protocol_analysis_by_id(AdDb *db, gint64 protocol_id, AdProtocol *out,
                                           GError **error);

typedef struct {
  int index;
  gchar *label;
  double x_m, y_m, z_m; /* control point in the cube's frame, m */
} AdCubePoint;

typedef struct {
  gint64 id;
  gchar *name;          /* unique, e.g. "cube-1m" */
  gchar *description;
  GArray *points;       /* of AdCubePoint */
} AdCubeDefinition;

AdCubeDefinition *ad_cube_definition_new(const char *name);
void ad_cube_definition_free(AdCubeDefinition *c); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdCubeDefinition, ad_cube_definition_free)
void ad_cube_definition_add_point(AdCubeDefinition *c, int index, const char *label, double x_m,
                                  double y_m, double z_m);

/* Saves a cube with its points in one transaction (at least 6 points,
 * finite coordinates, unique indices). Returns the id or 0. */
gint64 ad_cube_definition_add(AdDb *db, AdCubeDefinition *c, GError **error);
AdCubeDefinition *ad_cube_definition_get_by_name(AdDb *db, const char *name, GError **error);

G_END_DECLS

#endif
