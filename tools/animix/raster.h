/* raster.h - a tiny RGB raster library for the tool's pictures: antialiased
 * lines, discs and markers, rectangles, text, and PNG output.
 *
 * Coordinates are pixels, x to the right, y down; a pixel's centre is at
 * (x + 0.5, y + 0.5). Drawing outside the image is clipped. Text uses DejaVu
 * Sans (Debian's fonts-dejavu-core, or the folder in ANIMIX_FONT_DIR) through
 * stb_truetype, and falls back to stb_easy_font's built-in glyphs when the
 * font files are missing. PNG files are written with stb_image_write. */
#ifndef ANIMIX_RASTER_H
#define ANIMIX_RASTER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct cli_color {
    uint8_t r, g, b;
} cli_color;

typedef struct cli_image {
    int width, height;
    uint8_t *pixels; /* [height][width][3] */
} cli_image;

typedef enum cli_align {
    CLI_ALIGN_LEFT,
    CLI_ALIGN_CENTER,
    CLI_ALIGN_RIGHT,
    CLI_ALIGN_COUNT
} cli_align;

typedef enum cli_font_style {
    CLI_FONT_REGULAR,
    CLI_FONT_BOLD,
    CLI_FONT_STYLE_COUNT
} cli_font_style;

/* Colour helpers. */
cli_color cli_rgb(uint8_t r, uint8_t g, uint8_t b);
/* a + (b - a) * t, t in [0, 1]. */
cli_color cli_color_mix(cli_color a, cli_color b, float t);

/* false when out of memory or the size is not in 1..16384. */
bool cli_image_create(cli_image *img, int width, int height, cli_color background);
void cli_image_free(cli_image *img);

/* Mixes c into pixel (x, y) with coverage a in [0, 1]. */
void cli_blend_pixel(cli_image *img, int x, int y, cli_color c, float a);
void cli_fill_rect(cli_image *img, float x, float y, float w, float h, cli_color c);
/* A one-pixel outline. */
void cli_stroke_rect(cli_image *img, float x, float y, float w, float h, cli_color c);
/* An antialiased segment of the given width with round ends. */
void cli_draw_line(cli_image *img, float x0, float y0, float x1, float y1, float width, cli_color c);
/* Dashes of `dash` pixels separated by gaps of the same length. */
void cli_draw_dashed_line(cli_image *img, float x0, float y0, float x1, float y1, float width, float dash,
                          cli_color c);
/* A polyline through (x[i], y[i]), i < n, drawn in one pass (no darker
 * joints); dash > 0 draws dashes of that length along the whole path. */
void cli_draw_polyline(cli_image *img, const float *x, const float *y, size_t n, float width, float dash,
                       cli_color c);
void cli_fill_circle(cli_image *img, float cx, float cy, float r, cli_color c);
/* A key marker: a diamond of half-diagonal r, filled with c, outlined in white. */
void cli_draw_marker(cli_image *img, float cx, float cy, float r, cli_color c);

/* Draws UTF-8 text with its baseline at y, aligned on x; size is the font's
 * pixel height. Returns the text's width. */
float cli_draw_text(cli_image *img, float x, float y, const char *text, float size, cli_color c, cli_align align,
                    cli_font_style style);
float cli_text_width(const char *text, float size, cli_font_style style);

/* Writes the image as a PNG; CLI_EXIT_OK or CLI_EXIT_DATA after a message. */
int cli_image_write_png(const cli_image *img, const char *path);

#endif /* ANIMIX_RASTER_H */
