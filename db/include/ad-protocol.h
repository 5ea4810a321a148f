/* ad-protocol.h — marker protocols and calibration cube definitions, kept
 * as data in the store (DESIGN §4): a trial names its protocol, a
 * calibration its cube. The default protocol of DESIGN §4 is present in
 * every store ("armdyn-default"); cube definitions come from the data
 * files of the calibration stage and are stored when first used.
 */
#ifndef AD_PROTOCOL_H
#define AD_PROTOCOL_H

#include "ad-db.h"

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
} AdProtocolMarker;

typedef struct {
  gint64 id;
  gchar *name;         /* unique */
  gchar *description;  /* may be NULL */
  GArray *markers;     /* of AdProtocolMarker, by index */
} AdMarkerProtocol;

AdMarkerProtocol *ad_marker_protocol_new(const char *name);
void ad_marker_protocol_free(AdMarkerProtocol *p); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdMarkerProtocol, ad_marker_protocol_free)
void ad_marker_protocol_add_marker(AdMarkerProtocol *p, int index, const char *label,
                                   AdSegment segment, gboolean dynamic);

/* Saves a protocol with its markers in one transaction (name, index and
 * label unique). Returns the id or 0. */
gint64 ad_marker_protocol_add(AdDb *db, AdMarkerProtocol *p, GError **error);
/* By id, or NULL with AD_DB_ERROR_NOT_FOUND. */
AdMarkerProtocol *ad_marker_protocol_get(AdDb *db, gint64 id, GError **error);
/* By name, or NULL with AD_DB_ERROR_NOT_FOUND. */
AdMarkerProtocol *ad_marker_protocol_get_by_name(AdDb *db, const char *name, GError **error);

#define AD_DEFAULT_PROTOCOL_NAME "armdyn-default"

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
