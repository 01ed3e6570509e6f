/* dbq.h: one-value SQL queries for the orchestrator's C tests. */
#ifndef COHESIM_TESTS_DBQ_H
#define COHESIM_TESTS_DBQ_H
#include <sqlite3.h>

#include "db.h"

/* q1: the first column of the first row of sql as an integer; -1 when the query fails or returns no row. */
static inline long long q1(struct db *db, const char *sql)
{
    sqlite3_stmt *st = NULL;
    long long v = -1;
    if (sqlite3_prepare_v2(db_sql(db), sql, -1, &st, NULL) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
        v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return v;
}
#endif
