/* ad-schema-steps.h — the schema steps kept outside ad-schema.c (private
 * to db/src): each a NULL-terminated list of SQL texts, as
 * ad_db_schema_step returns them. */
#ifndef AD_SCHEMA_STEPS_H
#define AD_SCHEMA_STEPS_H

/* ad-schema-v6-v9.c */
extern const char *const ad_schema_step_v6[];
extern const char *const ad_schema_step_v7[];
extern const char *const ad_schema_step_v8[];
extern const char *const ad_schema_step_v9[];

/* ad-schema-v10.c */
extern const char *const ad_schema_step_v10[];

/* ad-schema-v11.c */
extern const char *const ad_schema_step_v11[];

#endif
