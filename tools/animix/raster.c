/* Raster drawing with coverage-based antialiasing, text, PNG output. */
#include "raster.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>
#include <stb/stb_truetype.h>

#include "animix/animix.h"
#include "cli.h"

#ifndef AMX_CLI_FONT_DIR
#define AMX_CLI_FONT_DIR "/usr/share/fonts/truetype/dejavu"
#endif

/* ---- colours and pixels ---- */

cli_color cli_rgb(uint8_t r, uint8_t g, uint8_t b) { return (cli_color){r, g, b}; }

static uint8_t mix_channel(uint8_t a, uint8_t b, float t)
{
    float v = (float)a + ((float)b - (float)a) * t;
    return (uint8_t)(v < 0.0f ? 0.0f : v > 255.0f ? 255.0f : v + 0.5f);
}

cli_color cli_color_mix(cli_color a, cli_color b, float t)
{
    t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
    return (cli_color){mix_channel(a.r, b.r, t), mix_channel(a.g, b.g, t), mix_channel(a.b, b.b, t)};
}

bool cli_image_create(cli_image *img, int width, int height, cli_color background)
{
    memset(img, 0, sizeof *img);
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        return false;
    img->pixels = malloc((size_t)width * (size_t)height * 3);
    if (!img->pixels)
        return false;
    img->width = width;
    img->height = height;
    for (size_t i = 0; i < (size_t)width * (size_t)height; i++) {
        img->pixels[3 * i] = background.r;
        img->pixels[3 * i + 1] = background.g;
        img->pixels[3 * i + 2] = background.b;
    }
    return true;
}

void cli_image_free(cli_image *img)
{
    free(img->pixels);
    memset(img, 0, sizeof *img);
}

void cli_blend_pixel(cli_image *img, int x, int y, cli_color c, float a)
{
    if (x < 0 || y < 0 || x >= img->width || y >= img->height || !(a > 0.0f))
        return;
    uint8_t *p = img->pixels + ((size_t)y * (size_t)img->width + (size_t)x) * 3;
    if (a > 1.0f)
        a = 1.0f;
    p[0] = mix_channel(p[0], c.r, a);
    p[1] = mix_channel(p[1], c.g, a);
    p[2] = mix_channel(p[2], c.b, a);
}

/* Integer pixel range [lo, hi) covering [a, b], clipped to [0, limit). */
static void pixel_span(float a, float b, int limit, int *lo, int *hi)
{
    float l = floorf(a), h = ceilf(b);
    *lo = l < 0.0f ? 0 : l > (float)limit ? limit : (int)l;
    *hi = h < 0.0f ? 0 : h > (float)limit ? limit : (int)h;
}

void cli_fill_rect(cli_image *img, float x, float y, float w, float h, cli_color c)
{
    int x0, x1, y0, y1;
    pixel_span(roundf(x), roundf(x + w) - 1.0f, img->width, &x0, &x1);
    pixel_span(roundf(y), roundf(y + h) - 1.0f, img->height, &y0, &y1);
    for (int py = y0; py <= y1 && py < img->height; py++)
        for (int px = x0; px <= x1 && px < img->width; px++)
            cli_blend_pixel(img, px, py, c, 1.0f);
}

void cli_stroke_rect(cli_image *img, float x, float y, float w, float h, cli_color c)
{
    cli_fill_rect(img, x, y, w, 1.0f, c);
    cli_fill_rect(img, x, y + h - 1.0f, w, 1.0f, c);
    cli_fill_rect(img, x, y, 1.0f, h, c);
    cli_fill_rect(img, x + w - 1.0f, y, 1.0f, h, c);
}

/* ---- shapes ---- */

static float segment_distance(float px, float py, float x0, float y0, float x1, float y1)
{
    float dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
    float t = len2 > 0.0f ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0.0f;
    t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
    float ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
    return sqrtf(ex * ex + ey * ey);
}

static bool finite4(float a, float b, float c, float d)
{
    return isfinite(a) && isfinite(b) && isfinite(c) && isfinite(d);
}

void cli_draw_line(cli_image *img, float x0, float y0, float x1, float y1, float width, cli_color c)
{
    if (!finite4(x0, y0, x1, y1) || !(width > 0.0f))
        return;
    float half = width * 0.5f, pad = half + 1.0f;
    int ax, bx, ay, by;
    pixel_span(fminf(x0, x1) - pad, fmaxf(x0, x1) + pad, img->width, &ax, &bx);
    pixel_span(fminf(y0, y1) - pad, fmaxf(y0, y1) + pad, img->height, &ay, &by);
    for (int py = ay; py < by; py++)
        for (int px = ax; px < bx; px++) {
            float d = segment_distance((float)px + 0.5f, (float)py + 0.5f, x0, y0, x1, y1);
            cli_blend_pixel(img, px, py, c, half + 0.5f - d);
        }
}

void cli_draw_dashed_line(cli_image *img, float x0, float y0, float x1, float y1, float width, float dash,
                          cli_color c)
{
    float dx = x1 - x0, dy = y1 - y0, len = sqrtf(dx * dx + dy * dy);
    if (!(len > 0.0f) || !(dash > 0.0f))
        return;
    for (float s = 0.0f; s < len; s += 2.0f * dash) {
        float e = fminf(s + dash, len);
        cli_draw_line(img, x0 + dx * s / len, y0 + dy * s / len, x0 + dx * e / len, y0 + dy * e / len, width, c);
    }
}

/* A coverage buffer over a clipped pixel rectangle. */
typedef struct coverage {
    int x0, y0, w, h;
    float *alpha;
} coverage;

static void coverage_add_segment(coverage *cv, float x0, float y0, float x1, float y1, float half)
{
    float pad = half + 1.0f;
    int ax, bx, ay, by;
    pixel_span(fminf(x0, x1) - pad - (float)cv->x0, fmaxf(x0, x1) + pad - (float)cv->x0, cv->w, &ax, &bx);
    pixel_span(fminf(y0, y1) - pad - (float)cv->y0, fmaxf(y0, y1) + pad - (float)cv->y0, cv->h, &ay, &by);
    for (int py = ay; py < by; py++)
        for (int px = ax; px < bx; px++) {
            float d = segment_distance((float)(px + cv->x0) + 0.5f, (float)(py + cv->y0) + 0.5f, x0, y0, x1, y1);
            float a = half + 0.5f - d;
            float *dst = &cv->alpha[(size_t)py * (size_t)cv->w + (size_t)px];
            if (a > *dst)
                *dst = a > 1.0f ? 1.0f : a;
        }
}

/* Adds the "on" parts of a dashed path's segment; *s is the distance along the path. */
static void coverage_add_dashed(coverage *cv, float x0, float y0, float x1, float y1, float half, float dash,
                                float *s)
{
    float dx = x1 - x0, dy = y1 - y0, len = sqrtf(dx * dx + dy * dy);
    float at = 0.0f;
    while (at < len) {
        float in_period = fmodf(*s + at, 2.0f * dash);
        float piece = fminf((in_period < dash ? dash : 2.0f * dash) - in_period, len - at);
        if (in_period < dash && len > 0.0f)
            coverage_add_segment(cv, x0 + dx * at / len, y0 + dy * at / len, x0 + dx * (at + piece) / len,
                                 y0 + dy * (at + piece) / len, half);
        at += piece > 1e-4f ? piece : 1e-4f;
    }
    *s += len;
}

void cli_draw_polyline(cli_image *img, const float *x, const float *y, size_t n, float width, float dash,
                       cli_color c)
{
    if (n < 2 || !(width > 0.0f))
        return;
    float lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY, half = width * 0.5f;
    for (size_t i = 0; i < n; i++) {
        if (!finite4(x[i], y[i], 0.0f, 0.0f))
            return;
        lo_x = fminf(lo_x, x[i]);
        hi_x = fmaxf(hi_x, x[i]);
        lo_y = fminf(lo_y, y[i]);
        hi_y = fmaxf(hi_y, y[i]);
    }
    coverage cv;
    int x1, y1;
    pixel_span(lo_x - half - 1.0f, hi_x + half + 1.0f, img->width, &cv.x0, &x1);
    pixel_span(lo_y - half - 1.0f, hi_y + half + 1.0f, img->height, &cv.y0, &y1);
    cv.w = x1 - cv.x0;
    cv.h = y1 - cv.y0;
    if (cv.w <= 0 || cv.h <= 0 || !(cv.alpha = calloc((size_t)cv.w * (size_t)cv.h, sizeof *cv.alpha)))
        return;
    float along = 0.0f;
    for (size_t i = 1; i < n; i++) {
        if (dash > 0.0f)
            coverage_add_dashed(&cv, x[i - 1], y[i - 1], x[i], y[i], half, dash, &along);
        else
            coverage_add_segment(&cv, x[i - 1], y[i - 1], x[i], y[i], half);
    }
    for (int py = 0; py < cv.h; py++)
        for (int px = 0; px < cv.w; px++)
            cli_blend_pixel(img, cv.x0 + px, cv.y0 + py, c, cv.alpha[(size_t)py * (size_t)cv.w + (size_t)px]);
    free(cv.alpha);
}

void cli_fill_circle(cli_image *img, float cx, float cy, float r, cli_color c)
{
    if (!finite4(cx, cy, r, 0.0f) || !(r > 0.0f))
        return;
    int ax, bx, ay, by;
    pixel_span(cx - r - 1.0f, cx + r + 1.0f, img->width, &ax, &bx);
    pixel_span(cy - r - 1.0f, cy + r + 1.0f, img->height, &ay, &by);
    for (int py = ay; py < by; py++)
        for (int px = ax; px < bx; px++) {
            float ex = (float)px + 0.5f - cx, ey = (float)py + 0.5f - cy;
            cli_blend_pixel(img, px, py, c, r + 0.5f - sqrtf(ex * ex + ey * ey));
        }
}

/* Coverage of a diamond |x| + |y| <= r at a pixel, about one pixel soft. */
static void fill_diamond(cli_image *img, float cx, float cy, float r, cli_color c)
{
    int ax, bx, ay, by;
    pixel_span(cx - r - 1.0f, cx + r + 1.0f, img->width, &ax, &bx);
    pixel_span(cy - r - 1.0f, cy + r + 1.0f, img->height, &ay, &by);
    for (int py = ay; py < by; py++)
        for (int px = ax; px < bx; px++) {
            float d = (fabsf((float)px + 0.5f - cx) + fabsf((float)py + 0.5f - cy) - r) * 0.7071f;
            cli_blend_pixel(img, px, py, c, 0.5f - d);
        }
}

void cli_draw_marker(cli_image *img, float cx, float cy, float r, cli_color c)
{
    if (!finite4(cx, cy, r, 0.0f) || !(r > 0.0f))
        return;
    fill_diamond(img, cx, cy, r + 1.5f, cli_rgb(255, 255, 255));
    fill_diamond(img, cx, cy, r, c);
}

/* ---- text ---- */

/* The fonts, loaded on first use (the tool draws from one thread). */
typedef struct font_face {
    bool tried, loaded;
    amx_buffer file;
    stbtt_fontinfo info;
} font_face;

static font_face faces[CLI_FONT_STYLE_COUNT];

static const font_face *get_face(cli_font_style style)
{
    static const char *const files[CLI_FONT_STYLE_COUNT] = {"DejaVuSans.ttf", "DejaVuSans-Bold.ttf"};
    font_face *f = &faces[style];
    if (f->tried)
        return f->loaded ? f : NULL;
    f->tried = true;
    const char *dir = getenv("ANIMIX_FONT_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir && dir[0] ? dir : AMX_CLI_FONT_DIR, files[style]);
    if (amx_read_file(path, (size_t)64 << 20, NULL, &f->file, NULL) != AMX_OK)
        return NULL;
    const unsigned char *data = (const unsigned char *)f->file.data;
    int offset = stbtt_GetFontOffsetForIndex(data, 0);
    f->loaded = offset >= 0 && stbtt_InitFont(&f->info, data, offset) != 0;
    return f->loaded ? f : NULL;
}

/* Next code point of UTF-8 text (U+FFFD for bad bytes); advances *s. */
static int next_codepoint(const char **s)
{
    const unsigned char *p = (const unsigned char *)*s;
    int len = p[0] < 0x80 ? 1 : (p[0] >> 5) == 6 ? 2 : (p[0] >> 4) == 14 ? 3 : (p[0] >> 3) == 30 ? 4 : 0;
    if (len == 0) {
        *s += 1;
        return 0xFFFD;
    }
    int cp = len == 1 ? p[0] : p[0] & (0x7F >> len);
    for (int i = 1; i < len; i++) {
        if ((p[i] & 0xC0) != 0x80) {
            *s += i;
            return 0xFFFD;
        }
        cp = (cp << 6) | (p[i] & 0x3F);
    }
    *s += len;
    return cp;
}

static void draw_glyph(cli_image *img, const stbtt_fontinfo *info, int cp, float x, float y, float scale,
                       cli_color c)
{
    float shift = x - floorf(x);
    int x0, y0, x1, y1;
    stbtt_GetCodepointBitmapBoxSubpixel(info, cp, scale, scale, shift, 0.0f, &x0, &y0, &x1, &y1);
    int w = x1 - x0, h = y1 - y0;
    unsigned char bitmap[96 * 96];
    if (w <= 0 || h <= 0 || w > 96 || h > 96)
        return;
    stbtt_MakeCodepointBitmapSubpixel(info, bitmap, w, h, w, scale, scale, shift, 0.0f, cp);
    int ox = (int)floorf(x) + x0, oy = (int)roundf(y) + y0;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++)
            cli_blend_pixel(img, ox + i, oy + j, c, (float)bitmap[j * w + i] / 255.0f);
}

/* Lays out (and with img, draws) text at pen position x; returns the advance. */
static float truetype_text(cli_image *img, const font_face *f, float x, float y, const char *text, float size,
                           cli_color c)
{
    float scale = stbtt_ScaleForPixelHeight(&f->info, size), pen = x;
    int prev = 0;
    for (const char *s = text; *s;) {
        int cp = next_codepoint(&s);
        if (prev)
            pen += scale * (float)stbtt_GetCodepointKernAdvance(&f->info, prev, cp);
        if (img)
            draw_glyph(img, &f->info, cp, pen, y, scale, c);
        int advance, bearing;
        stbtt_GetCodepointHMetrics(&f->info, cp, &advance, &bearing);
        pen += scale * (float)advance;
        prev = cp;
    }
    return pen - x;
}

/* The fallback font's stand-in for a non-ASCII code point. */
static char ascii_stand_in(int cp)
{
    switch (cp) {
    case 0x2014: return '-'; /* em dash */
    case 0x00D7: return 'x'; /* multiplication sign */
    case 0x25C6: return '*'; /* diamond */
    default: return '?';
    }
}

/* ASCII copy of text for the fallback font ("->" for arrows). */
static void ascii_copy(const char *text, char *out, size_t size)
{
    size_t n = 0;
    for (const char *s = text; *s && n + 3 < size;) {
        int cp = next_codepoint(&s);
        if (cp == 0x2192) {
            out[n++] = '-';
            out[n++] = '>';
        } else {
            out[n++] = cp < 0x80 ? (char)cp : ascii_stand_in(cp);
        }
    }
    out[n] = '\0';
}

/* stb_easy_font: quads of a 7-pixel-high font, scaled to size. */
static float easy_font_text(cli_image *img, float x, float y, const char *text, float size, cli_color c)
{
    char ascii[512];
    ascii_copy(text, ascii, sizeof ascii);
    float scale = size / 10.0f;
    float width = (float)stb_easy_font_width(ascii) * scale;
    if (!img)
        return width;
    static char quads[64000];
    int count = stb_easy_font_print(0.0f, 0.0f, ascii, NULL, quads, (int)sizeof quads);
    for (int q = 0; q < count; q++) {
        const float *v = (const float *)(void *)(quads + (size_t)q * 64);
        float qx = v[0], qy = v[1], qw = v[8] - v[0], qh = v[9] - v[1];
        cli_fill_rect(img, x + qx * scale, y - 7.0f * scale + qy * scale, qw * scale, qh * scale, c);
    }
    return width;
}

static float measure_or_draw(cli_image *img, float x, float y, const char *text, float size, cli_color c,
                             cli_font_style style)
{
    const font_face *f = get_face(style);
    if (!f)
        f = get_face(CLI_FONT_REGULAR);
    return f ? truetype_text(img, f, x, y, text, size, c) : easy_font_text(img, x, y, text, size, c);
}

float cli_text_width(const char *text, float size, cli_font_style style)
{
    return measure_or_draw(NULL, 0.0f, 0.0f, text, size, cli_rgb(0, 0, 0), style);
}

float cli_draw_text(cli_image *img, float x, float y, const char *text, float size, cli_color c, cli_align align,
                    cli_font_style style)
{
    float width = cli_text_width(text, size, style);
    float start = align == CLI_ALIGN_CENTER ? x - width * 0.5f : align == CLI_ALIGN_RIGHT ? x - width : x;
    measure_or_draw(img, roundf(start), y, text, size, c, style);
    return width;
}

/* ---- PNG ---- */

/* PNG size: the pictures are flat colours with antialiased edges, which
 * compress best unfiltered and with 32 levels per channel (invisible in
 * antialiasing; white stays white). */
#define PNG_LEVEL_STEP 8

int cli_image_write_png(const cli_image *img, const char *path)
{
    size_t n = (size_t)img->width * (size_t)img->height * 3;
    uint8_t *quantised = malloc(n);
    if (!quantised)
        return cli_data_error(path, "out of memory");
    for (size_t i = 0; i < n; i++) {
        int v = (img->pixels[i] + PNG_LEVEL_STEP / 2) / PNG_LEVEL_STEP * PNG_LEVEL_STEP;
        quantised[i] = (uint8_t)(v > 255 ? 255 : v);
    }
    stbi_write_force_png_filter = 0;
    stbi_write_png_compression_level = 9;
    errno = 0;
    int ok = stbi_write_png(path, img->width, img->height, 3, quantised, img->width * 3);
    int saved = errno;
    free(quantised);
    if (ok)
        return CLI_EXIT_OK;
    remove(path);
    return cli_data_error(path, "cannot write the PNG: %s", saved ? strerror(saved) : "write failed");
}
