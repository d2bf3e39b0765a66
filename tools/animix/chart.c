/* Line charts with readable axes. */
#include "chart.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static const cli_color axis_color = {60, 60, 60};
static const cli_color grid_color = {228, 228, 228};
static const cli_color label_color = {40, 40, 40};

float cli_chart_x(const cli_chart *c, double x)
{
    return c->left + (float)((x - c->x0) / (c->x1 - c->x0)) * c->width;
}

float cli_chart_y(const cli_chart *c, double y)
{
    return c->top + c->height - (float)((y - c->y0) / (c->y1 - c->y0)) * c->height;
}

double cli_nice_step(double lo, double hi, int ticks)
{
    double span = hi - lo;
    if (!(span > 0.0) || !isfinite(span))
        return 1.0;
    double raw = span / (ticks > 0 ? ticks : 1);
    double power = pow(10.0, floor(log10(raw)));
    double f = raw / power;
    return (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0) * power;
}

void cli_nice_range(double *lo, double *hi, int ticks, double *step)
{
    if (!(*hi > *lo)) { /* a flat curve: give it some room */
        double pad = fabs(*lo) > 1e-9 ? fabs(*lo) * 0.1 : 1.0;
        *lo -= pad;
        *hi += pad;
    }
    *step = cli_nice_step(*lo, *hi, ticks);
    *lo = floor(*lo / *step + 1e-9) * *step;
    *hi = ceil(*hi / *step - 1e-9) * *step;
}

void cli_format_tick(double value, double step, char *out, size_t size)
{
    int decimals = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (decimals > 9)
        decimals = 9;
    if (fabs(value) < step * 1e-6)
        value = 0.0; /* no "-0.0" */
    snprintf(out, size, "%.*f", decimals, value);
}

static void draw_x_ticks(cli_image *img, const cli_chart *c, double step, float font_size)
{
    double first = ceil(c->x0 / step - 1e-9) * step;
    for (double x = first; x <= c->x1 + step * 1e-6; x += step) {
        float px = cli_chart_x(c, x);
        cli_fill_rect(img, px, c->top, 1.0f, c->height, grid_color);
        cli_fill_rect(img, px, c->top + c->height, 1.0f, 4.0f, axis_color);
        char text[32];
        cli_format_tick(x, step, text, sizeof text);
        cli_draw_text(img, px, c->top + c->height + 6.0f + font_size, text, font_size, label_color,
                      CLI_ALIGN_CENTER, CLI_FONT_REGULAR);
    }
}

static void draw_y_ticks(cli_image *img, const cli_chart *c, double step, float font_size)
{
    double first = ceil(c->y0 / step - 1e-9) * step;
    for (double y = first; y <= c->y1 + step * 1e-6; y += step) {
        float py = cli_chart_y(c, y);
        cli_fill_rect(img, c->left, py, c->width, 1.0f, grid_color);
        cli_fill_rect(img, c->left - 4.0f, py, 4.0f, 1.0f, axis_color);
        char text[32];
        cli_format_tick(y, step, text, sizeof text);
        cli_draw_text(img, c->left - 7.0f, py + font_size * 0.35f, text, font_size, label_color, CLI_ALIGN_RIGHT,
                      CLI_FONT_REGULAR);
    }
}

void cli_chart_draw_axes(cli_image *img, const cli_chart *c, double x_step, double y_step, const char *x_label,
                         const char *y_label, float font_size)
{
    if (x_step > 0.0)
        draw_x_ticks(img, c, x_step, font_size);
    if (y_step > 0.0)
        draw_y_ticks(img, c, y_step, font_size);
    cli_fill_rect(img, c->left, c->top + c->height, c->width + 1.0f, 1.0f, axis_color);
    cli_fill_rect(img, c->left, c->top, 1.0f, c->height + 1.0f, axis_color);
    if (x_label)
        cli_draw_text(img, c->left + c->width, c->top + c->height + 2.0f * font_size + 10.0f, x_label, font_size,
                      label_color, CLI_ALIGN_RIGHT, CLI_FONT_REGULAR);
    if (y_label)
        cli_draw_text(img, c->left, c->top - 8.0f, y_label, font_size, label_color, CLI_ALIGN_LEFT,
                      CLI_FONT_REGULAR);
}

void cli_chart_polyline(cli_image *img, const cli_chart *c, const double *xs, const double *ys, size_t n,
                        float width, float dash, cli_color color)
{
    if (n == 1)
        cli_fill_circle(img, cli_chart_x(c, xs[0]), cli_chart_y(c, ys[0]), width, color);
    float *px = malloc(n * sizeof *px), *py = malloc(n * sizeof *py);
    for (size_t i = 0; px && py && i < n; i++) {
        px[i] = cli_chart_x(c, xs[i]);
        py[i] = cli_chart_y(c, ys[i]);
    }
    if (px && py)
        cli_draw_polyline(img, px, py, n, width, dash, color);
    free(px);
    free(py);
}

float cli_draw_legend(cli_image *img, float x, float y, float max_width, const cli_legend_entry *entries,
                      size_t count, float font_size)
{
    float px = x, py = y, row = font_size + 8.0f, swatch = 22.0f;
    for (size_t i = 0; i < count; i++) {
        float w = swatch + 6.0f + cli_text_width(entries[i].label, font_size, CLI_FONT_REGULAR) + 18.0f;
        if (px > x && px + w > x + max_width) {
            px = x;
            py += row;
        }
        float mid = py + row * 0.5f;
        if (entries[i].dashed)
            cli_draw_dashed_line(img, px, mid, px + swatch, mid, 2.5f, 4.0f, entries[i].color);
        else
            cli_draw_line(img, px, mid, px + swatch, mid, 3.0f, entries[i].color);
        cli_draw_text(img, px + swatch + 6.0f, mid + font_size * 0.35f, entries[i].label, font_size, label_color,
                      CLI_ALIGN_LEFT, CLI_FONT_REGULAR);
        px += w;
    }
    return count ? py + row - y : 0.0f;
}
