/* render.h: `sweep render`: a Markdown template whose numbers and tables are SQL queries on a database.
 *
 * A document that states results (docs/results.md) is generated from a template (docs/results.md.in), so
 * every number in it is the answer of a query that a reader can see and rerun, and a test can regenerate the
 * document from the shipped database and compare it byte for byte.
 *
 * Template syntax: the text is copied unchanged except for two kinds of placeholders, which may span lines:
 *   {{= SQL }}      the value of a query that returns exactly one row of one column (NULL prints as "—");
 *                   zero rows, several rows or several columns are an error (a stated number must exist
 *                   exactly once);
 *   {{table SQL }}  a Markdown table: a header of the column names, one row per result row, NULL as "—",
 *                   '|' in a value escaped as "\|"; no rows gives the header and one row "(no rows)".
 * The SQL ends at the first "}}". "{{" followed by anything else is an error, so a typo never passes
 * silently. Queries run on a read-only connection (db_open DB_READONLY is query_only).
 *
 * Failure: render_template returns -1 with *cause naming the template line and the reason; *out is then
 * NULL. Nothing is written by this module: the caller decides where the text goes. */
#ifndef SWEEP_RENDER_H
#define SWEEP_RENDER_H

#include "db.h"

/* render_template: expand the template text (NUL-terminated) against db. On success *out is the rendered
 * text (caller frees) and the return is 0. name is used in messages (the template's path). */
int render_template(struct db *db, const char *name, const char *text, char **out, char **cause);
#endif
