/* Private to the BVH importer: the lexer, the parsed document and the three
 * stages (hierarchy, motion, asset). Not installed.
 *
 * The input is a byte range [begin, end) that is NOT NUL-terminated: every
 * read is bounded by `end`. Text for names lives in the input until the asset
 * builder copies it. */
#ifndef AMX_BVH_INTERNAL_H
#define AMX_BVH_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "animix/alloc.h"
#include "animix/asset.h"
#include "animix/math.h"
#include "animix/result.h"
#include "kernel/kernel_dquat.h"

/* ---- lexer ---- */

typedef struct bvh_lexer {
    const char *p;   /* next unread byte */
    const char *end; /* one past the last byte */
    uint32_t line;   /* 1-based line of p */
} bvh_lexer;

/* A whitespace-delimited word of the input (never empty when returned). */
typedef struct bvh_token {
    const char *text;
    size_t len;
    uint32_t line;
} bvh_token;

void amx__bvh_lexer_init(bvh_lexer *lx, const void *data, size_t size);
/* Next token, across line breaks; false at the end of the input. */
bool amx__bvh_next_token(bvh_lexer *lx, bvh_token *tok);
/* Next token on the current line; false at a line break (not consumed) or at
 * the end of the input. */
bool amx__bvh_next_token_on_line(bvh_lexer *lx, bvh_token *tok);
/* Skips the rest of the current line and its line break; false at the end of the input. */
bool amx__bvh_skip_line(bvh_lexer *lx);
/* Skips blank lines; false when only whitespace remains. On true lx->line is
 * the line of the next token. */
bool amx__bvh_skip_blank_lines(bvh_lexer *lx);
/* Bytes not yet read. */
size_t amx__bvh_remaining(const bvh_lexer *lx);

/* Case-insensitive comparison of the token with a keyword. */
bool amx__bvh_token_is(const bvh_token *tok, const char *keyword);
/* Decimal number with optional sign, fraction and exponent (locale-independent),
 * or nan / inf / infinity (any case, signed). False when the token is not a number. */
bool amx__bvh_parse_double(const char *text, size_t len, double *out);
/* Unsigned decimal integer, saturated at UINT64_MAX; false when not digits only. */
bool amx__bvh_parse_uint(const char *text, size_t len, uint64_t *out);
/* Length to print for a token in messages (longer ones are cut). */
int amx__bvh_token_print_len(const bvh_token *tok);

/* ---- document ---- */

typedef enum bvh_channel {
    BVH_CHANNEL_XPOS,
    BVH_CHANNEL_YPOS,
    BVH_CHANNEL_ZPOS,
    BVH_CHANNEL_XROT,
    BVH_CHANNEL_YROT,
    BVH_CHANNEL_ZROT
} bvh_channel;

#define BVH_MAX_CHANNELS 6u

typedef struct bvh_joint {
    const char *name; /* in the input, not NUL-terminated */
    size_t name_len;
    uint32_t line;    /* of the ROOT / JOINT keyword */
    int32_t parent;   /* -1 for a root */
    double offset[3];
    uint8_t channel_count;
    uint8_t channels[BVH_MAX_CHANNELS]; /* bvh_channel, in the file's order */
    uint32_t first_value;               /* index of its first value in a frame */
} bvh_joint;

typedef struct bvh_document {
    amx_allocator allocator;
    uint32_t max_joints, max_frames; /* effective limits */
    bvh_joint *joints;
    uint32_t joint_count, joint_capacity;
    uint32_t values_per_frame; /* sum of the channel counts */
    uint32_t frame_count;
    double frame_time; /* seconds, > 0 */
    float *values;     /* [frame_count * values_per_frame], frame-major */
    size_t values_size;
    float *times;      /* [frame_count]: k * frame_time, strictly increasing */
} bvh_document;

void amx__bvh_document_init(bvh_document *doc, const amx_allocator *allocator, uint32_t max_joints,
                       uint32_t max_frames);
void amx__bvh_document_free(bvh_document *doc);

/* Parses "HIERARCHY ... " up to and including the MOTION keyword. */
amx_result amx__bvh_parse_hierarchy(bvh_document *doc, bvh_lexer *lx, amx_error *err);
/* Parses the frame count, the frame time and the frames that follow MOTION. */
amx_result amx__bvh_parse_motion(bvh_document *doc, bvh_lexer *lx, amx_error *err);
/* The rotation of `degrees` about a rotation channel's axis (X, Y or Z), in double. */
amx__dquat amx__bvh_channel_rotation(uint8_t channel, double degrees);
/* The rotation of channels[count] (position channels skipped) at values
 * (degrees, one per channel): R = R_c1(v1) R_c2(v2) ..., first listed =
 * outermost, composed in double, normalised, rounded to float. The importer's
 * and the writer's (which checks that its angles read back to the same
 * quaternion) one formula. */
amx_quat amx__bvh_rotation(const uint8_t *channels, uint8_t count, const float *values);
/* Builds the skeleton, the animation, the set and the asset named `name`. */
amx_result amx__bvh_build_asset(const bvh_document *doc, const char *name, amx_asset **out, amx_error *err);

#endif /* AMX_BVH_INTERNAL_H */
