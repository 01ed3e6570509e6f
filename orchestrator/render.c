/* render.c: see render.h. */
#include "render.h"

#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>

#include "xalloc.h"

#define NULL_TEXT "—"

static int line_of(const char *text, const char *at)
{
    int line = 1;
    for (const char *p = text; p < at; p++) line += *p == '\n';
    return line;
}

/* One cell as Markdown text: NULL as an em dash, '|' escaped, newlines as spaces (a cell is one line). */
static void add_cell(struct sbuf *b, const unsigned char *t)
{
    if (!t) {
        sbuf_add(b, NULL_TEXT);
        return;
    }
    for (; *t; t++) {
        if (*t == '|') sbuf_add(b, "\\|");
        else if (*t == '\n' || *t == '\r') sbuf_addc(b, ' ');
        else sbuf_addc(b, (char)*t);
    }
}

/* Prepare exactly one statement from sql; trailing blanks and comments are allowed, a second statement is
 * not (it would run unseen). */
static sqlite3_stmt *prepare_one(sqlite3 *h, const char *sql, char **cause)
{
    sqlite3_stmt *st = NULL;
    const char *tail = NULL;
    if (sqlite3_prepare_v2(h, sql, -1, &st, &tail) != SQLITE_OK) {
        set_cause(cause, "%s", sqlite3_errmsg(h));
        return NULL;
    }
    if (!st) {
        set_cause(cause, "empty query");
        return NULL;
    }
    sqlite3_stmt *more = NULL;
    if (tail && *tail) { /* what follows may only be blanks and comments (they prepare to no statement) */
        int rc = sqlite3_prepare_v2(h, tail, -1, &more, NULL);
        if (rc != SQLITE_OK || more) {
            set_cause(cause, "more than one SQL statement%s%s", rc != SQLITE_OK ? ": " : "",
                      rc != SQLITE_OK ? sqlite3_errmsg(h) : "");
            sqlite3_finalize(more);
            sqlite3_finalize(st);
            return NULL;
        }
    }
    return st;
}

/* {{= SQL }}: exactly one row of one column. */
static int render_value(sqlite3 *h, const char *sql, struct sbuf *out, char **cause)
{
    sqlite3_stmt *st = prepare_one(h, sql, cause);
    if (!st) return -1;
    int rc = -1;
    if (sqlite3_column_count(st) != 1) {
        set_cause(cause, "a value query must return one column, this one returns %d", sqlite3_column_count(st));
        goto done;
    }
    int step = sqlite3_step(st);
    if (step == SQLITE_DONE) {
        set_cause(cause, "the value query returned no row");
        goto done;
    }
    if (step != SQLITE_ROW) {
        set_cause(cause, "%s", sqlite3_errmsg(h));
        goto done;
    }
    struct sbuf cell = {0};
    add_cell(&cell, sqlite3_column_text(st, 0));
    step = sqlite3_step(st);
    if (step == SQLITE_ROW) {
        sbuf_free(&cell);
        set_cause(cause, "the value query returned more than one row");
        goto done;
    }
    if (step != SQLITE_DONE) {
        sbuf_free(&cell);
        set_cause(cause, "%s", sqlite3_errmsg(h));
        goto done;
    }
    sbuf_add(out, sbuf_str(&cell));
    sbuf_free(&cell);
    rc = 0;
done:
    sqlite3_finalize(st);
    return rc;
}

/* {{table SQL }}: a Markdown table. */
static int render_table(sqlite3 *h, const char *sql, struct sbuf *out, char **cause)
{
    sqlite3_stmt *st = prepare_one(h, sql, cause);
    if (!st) return -1;
    int nc = sqlite3_column_count(st), rc = -1, rows = 0, step;
    if (nc < 1) {
        set_cause(cause, "a table query must return columns");
        goto done;
    }
    struct sbuf t = {0};
    sbuf_add(&t, "|");
    for (int i = 0; i < nc; i++) {
        sbuf_addc(&t, ' ');
        add_cell(&t, (const unsigned char *)sqlite3_column_name(st, i));
        sbuf_add(&t, " |");
    }
    sbuf_add(&t, "\n|");
    for (int i = 0; i < nc; i++) sbuf_add(&t, " --- |");
    sbuf_addc(&t, '\n');
    while ((step = sqlite3_step(st)) == SQLITE_ROW) {
        rows++;
        sbuf_add(&t, "|");
        for (int i = 0; i < nc; i++) {
            sbuf_addc(&t, ' ');
            add_cell(&t, sqlite3_column_text(st, i));
            sbuf_add(&t, " |");
        }
        sbuf_addc(&t, '\n');
    }
    if (step != SQLITE_DONE) {
        set_cause(cause, "%s", sqlite3_errmsg(h));
        sbuf_free(&t);
        goto done;
    }
    if (rows == 0) {
        sbuf_add(&t, "| (no rows) |");
        for (int i = 1; i < nc; i++) sbuf_add(&t, " |");
        sbuf_addc(&t, '\n');
    }
    /* the table ends with a newline; the template's own newline after "}}" would add a blank line, which
     * Markdown needs after a table anyway, so the last newline is dropped here */
    t.s[--t.len] = '\0';
    sbuf_add(out, sbuf_str(&t));
    sbuf_free(&t);
    rc = 0;
done:
    sqlite3_finalize(st);
    return rc;
}

int render_template(struct db *db, const char *name, const char *text, char **out, char **cause)
{
    sqlite3 *h = db_sql(db);
    struct sbuf b = {0};
    char *sql = NULL, *why = NULL;
    const char *p = text;
    *out = NULL;
    for (;;) {
        const char *open = strstr(p, "{{");
        if (!open) {
            sbuf_add(&b, p);
            break;
        }
        sbuf_addn(&b, p, (size_t)(open - p));
        const char *close = strstr(open + 2, "}}");
        if (!close) {
            set_cause(cause, "%s:%d: '{{' without a closing '}}'", name, line_of(text, open));
            goto fail;
        }
        const char *body = open + 2;
        int is_table = 0;
        if (*body == '=') {
            body += 1;
        } else if (!strncmp(body, "table", 5) && (body[5] == ' ' || body[5] == '\n' || body[5] == '\t')) {
            body += 5;
            is_table = 1;
        } else {
            set_cause(cause, "%s:%d: a placeholder starts with '{{=' (a value) or '{{table' (a table)", name,
                      line_of(text, open));
            goto fail;
        }
        free(sql);
        sql = xstrndup(body, (size_t)(close - body));
        int rc = is_table ? render_table(h, sql, &b, &why) : render_value(h, sql, &b, &why);
        if (rc != 0) {
            set_cause(cause, "%s:%d: %s", name, line_of(text, open), why);
            goto fail;
        }
        p = close + 2;
    }
    free(sql);
    free(why);
    *out = b.s ? sbuf_take(&b) : xstrdup("");
    return 0;
fail:
    free(sql);
    free(why);
    sbuf_free(&b);
    return -1;
}
