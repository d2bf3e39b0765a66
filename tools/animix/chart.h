/* chart.h - line charts: a data range mapped onto a pixel rectangle, axes
 * with tick values and grid lines, polylines, legends. */
#ifndef ANIMIX_CHART_H
#define ANIMIX_CHART_H

#include <stddef.h>

#include "raster.h"

typedef struct cli_chart {
    float left, top, width, height; /* the plot area, pixels */
    double x0, x1, y0, y1;          /* the data shown, x0 < x1 and y0 < y1 */
} cli_chart;

float cli_chart_x(const cli_chart *c, double x);
float cli_chart_y(const cli_chart *c, double y);

/* A tick step of 1, 2 or 5 times a power of ten giving about `ticks`
 * intervals over [lo, hi]; the range is widened to multiples of it. */
double cli_nice_step(double lo, double hi, int ticks);
void cli_nice_range(double *lo, double *hi, int ticks, double *step);
/* A tick value as text with as many decimals as the step needs. */
void cli_format_tick(double value, double step, char *out, size_t size);

/* Grid lines, the frame, tick values every x_step / y_step and the axis
 * labels (either may be NULL). */
void cli_chart_draw_axes(cli_image *img, const cli_chart *c, double x_step, double y_step, const char *x_label,
                         const char *y_label, float font_size);
/* The curve through (xs[i], ys[i]); dash > 0 for a dashed one. */
void cli_chart_polyline(cli_image *img, const cli_chart *c, const double *xs, const double *ys, size_t n,
                        float width, float dash, cli_color color);

typedef struct cli_legend_entry {
    const char *label;
    cli_color color;
    bool dashed;
} cli_legend_entry;

/* Legend entries laid out in rows from (x, y) within max_width; returns the
 * height used. */
float cli_draw_legend(cli_image *img, float x, float y, float max_width, const cli_legend_entry *entries,
                      size_t count, float font_size);

#endif /* ANIMIX_CHART_H */
