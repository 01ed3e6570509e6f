/* schema_sql.h: the SQL of schema/NNN-name.sql as NUL-terminated strings (see schema_sql.c). */
#ifndef SWEEP_SCHEMA_SQL_H
#define SWEEP_SCHEMA_SQL_H
extern const char sweep_schema_001[]; /* schema/001-core.sql: campaigns, jobs, attempts, runners, lease */
extern const char sweep_schema_002[]; /* schema/002-results.sql: results, profiles, views */
#endif
