/* plot.h: PNG figures through gnuplot (an external program, run with fork/exec; nothing is linked).
 * Opaque handle: plot_create / plot_destroy. A figure collects series (copied) and gnuplot functions, then
 * plot_render writes NAME.gp, a self-contained script with the data inline (datablocks, gnuplot ≥ 5), next
 * to NAME.png and runs `gnuplot NAME.gp`. The terminal is pngcairo when gnuplot has it, else png.
 * $GNUPLOT names another gnuplot executable. Axis labels and titles use gnuplot's enhanced text (write
 * N_c^{eff}); series titles are printed literally. */
#ifndef SWEEP_PLOT_H
#define SWEEP_PLOT_H
#include <stddef.h>

enum plot_style {
    PLOT_POINTS,
    PLOT_LINES,
    PLOT_LINESPOINTS,
    PLOT_YERRORBARS, /* points with error bars, joined: the third array is the y error */
    PLOT_IMAGE,      /* a regular grid (x, y, value) as a colour map: the third array is the value */
};

struct plot;

struct plot *plot_create(const char *title, const char *xlabel, const char *ylabel);
void plot_destroy(struct plot *p);
void plot_set_log(struct plot *p, int logx, int logy);
/* plot_set_range: NaN bounds stay automatic */
void plot_set_range(struct plot *p, double xmin, double xmax, double ymin, double ymax);
void plot_set_cblabel(struct plot *p, const char *label);
/* plot_add: a series of n points (copied). third: the y error (PLOT_YERRORBARS) or the value (PLOT_IMAGE),
 * else NULL. Non-finite points are written as gaps; on a log axis points ≤ 0 are dropped. */
void plot_add(struct plot *p, int style, const char *title, const double *x, const double *y,
              const double *third, size_t n);
/* plot_add_function: a gnuplot expression in x, e.g. "0.44*x + 1.31" (drawn as a dashed line) over the
 * whole x axis; plot_add_function_range: only over [xlo, xhi] (gnuplot's `sample`). */
void plot_add_function(struct plot *p, const char *title, const char *expr);
void plot_add_function_range(struct plot *p, const char *title, const char *expr, double xlo, double xhi);
/* plot_set_cbrange: the colour range of an image (NaN bounds stay automatic). */
void plot_set_cbrange(struct plot *p, double lo, double hi);
/* plot_set_key: gnuplot's key placement, e.g. "inside left top" (default "outside right top"). */
void plot_set_key(struct plot *p, const char *spec);
/* plot_literal: s with the characters that enhanced text interprets (_ ^ { } @ & ~ \) escaped, for data
 * strings (a model name) inside a title or axis label. Fresh string. */
char *plot_literal(const char *s);
/* plot_render: 0 when png_path was written; 1 when there was nothing to draw (no point survived; nothing
 * is written); -1 with *cause (the script could not be written, gnuplot failed: its last lines). */
int plot_render(struct plot *p, const char *png_path, char **cause);
/* plot_available: 1 when gnuplot runs (`gnuplot --version` exits 0), else 0 with *why set. */
int plot_available(char **why);
#endif
