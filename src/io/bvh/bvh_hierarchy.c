/* BVH HIERARCHY section: ROOT / JOINT blocks with OFFSET and CHANNELS, End
 * Sites (parsed and dropped), nesting by braces. Parsed iteratively (no
 * recursion), so the nesting depth is bounded only by the joint limit.
 *
 *   HIERARCHY
 *   ROOT <name>            (<name>: the rest of the line, up to an optional '{')
 *   {
 *     OFFSET x y z
 *     CHANNELS n <channel>*n   (Xposition ... Zrotation, any order, each once)
 *     JOINT <name> { ... } | End Site { OFFSET x y z }   (any number)
 *   }
 *   [more ROOT blocks]
 *   MOTION */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bvh_internal.h"
#include "internal.h"

void amx__bvh_document_init(bvh_document *doc, const amx_allocator *allocator, uint32_t max_joints,
                       uint32_t max_frames)
{
    memset(doc, 0, sizeof *doc);
    doc->allocator = *allocator;
    doc->max_joints = max_joints;
    doc->max_frames = max_frames;
}

void amx__bvh_document_free(bvh_document *doc)
{
    amx__free(&doc->allocator, doc->joints, (size_t)doc->joint_capacity * sizeof(bvh_joint));
    amx__free(&doc->allocator, doc->values, doc->values_size);
    amx__free(&doc->allocator, doc->times, (size_t)doc->frame_count * sizeof(float));
    doc->joints = NULL;
    doc->values = NULL;
    doc->times = NULL;
}

/* Appends a zeroed joint (capacity doubles); returns its index or -1 when out of memory. */
static int32_t push_joint(bvh_document *doc)
{
    if (doc->joint_count == doc->joint_capacity) {
        uint32_t capacity = doc->joint_capacity ? doc->joint_capacity * 2u : 32u;
        if (capacity > doc->max_joints)
            capacity = doc->max_joints;
        bvh_joint *grown = (bvh_joint *)amx__alloc(&doc->allocator, (size_t)capacity * sizeof(bvh_joint),
                                                   _Alignof(bvh_joint));
        if (!grown)
            return -1;
        if (doc->joint_count)
            memcpy(grown, doc->joints, (size_t)doc->joint_count * sizeof(bvh_joint));
        amx__free(&doc->allocator, doc->joints, (size_t)doc->joint_capacity * sizeof(bvh_joint));
        doc->joints = grown;
        doc->joint_capacity = capacity;
    }
    memset(&doc->joints[doc->joint_count], 0, sizeof(bvh_joint));
    return (int32_t)doc->joint_count++;
}

static amx_result fail_eof(const bvh_lexer *lx, const char *expected, amx_error *err)
{
    return amx__fail(err, AMX_ERR_TRUNCATED, "line %u: unexpected end of data, expected %s", lx->line, expected);
}

static amx_result fail_found(const bvh_token *tok, const char *expected, amx_error *err)
{
    return amx__fail(err, AMX_ERR_PARSE, "line %u: expected %s, found '%.*s'", tok->line, expected,
                     amx__bvh_token_print_len(tok), tok->text);
}

/* Reads one token that must be `keyword`; `quoted` is how messages name it. */
static amx_result expect_keyword(bvh_lexer *lx, const char *keyword, const char *quoted, amx_error *err)
{
    bvh_token tok;
    if (!amx__bvh_next_token(lx, &tok))
        return fail_eof(lx, quoted, err);
    if (!amx__bvh_token_is(&tok, keyword))
        return fail_found(&tok, quoted, err);
    return AMX_OK;
}

/* "OFFSET x y z": three numbers, finite as floats. */
static amx_result read_offset(bvh_lexer *lx, double offset[3], amx_error *err)
{
    amx_result r = expect_keyword(lx, "OFFSET", "'OFFSET'", err);
    for (int i = 0; r == AMX_OK && i < 3; i++) {
        bvh_token tok;
        if (!amx__bvh_next_token(lx, &tok))
            return fail_eof(lx, "an OFFSET value", err);
        if (!amx__bvh_parse_double(tok.text, tok.len, &offset[i]))
            return fail_found(&tok, "a number for OFFSET", err);
        if (!isfinite(offset[i]) || !isfinite((float)offset[i]))
            return amx__fail(err, AMX_ERR_NON_FINITE, "line %u: OFFSET value '%.*s' is not a finite float",
                             tok.line, amx__bvh_token_print_len(&tok), tok.text);
    }
    return r;
}

static bool channel_from_token(const bvh_token *tok, uint8_t *channel)
{
    static const char *const names[BVH_MAX_CHANNELS] = {"Xposition", "Yposition", "Zposition",
                                                        "Xrotation", "Yrotation", "Zrotation"};
    for (uint8_t c = 0; c < BVH_MAX_CHANNELS; c++) {
        if (amx__bvh_token_is(tok, names[c])) {
            *channel = c;
            return true;
        }
    }
    return false;
}

/* "CHANNELS n name*n" into the joint; counts its values into the frame layout. */
static amx_result read_channels(bvh_document *doc, bvh_lexer *lx, bvh_joint *joint, amx_error *err)
{
    amx_result r = expect_keyword(lx, "CHANNELS", "'CHANNELS'", err);
    if (r != AMX_OK)
        return r;
    bvh_token tok;
    uint64_t count = 0;
    if (!amx__bvh_next_token(lx, &tok))
        return fail_eof(lx, "the number of channels", err);
    if (!amx__bvh_parse_uint(tok.text, tok.len, &count))
        return fail_found(&tok, "the number of channels", err);
    if (count > BVH_MAX_CHANNELS)
        return amx__fail(err, AMX_ERR_INVALID_DATA, "line %u: joint '%.*s' has %.*s channels, at most %u",
                         tok.line, (int)joint->name_len, joint->name, amx__bvh_token_print_len(&tok), tok.text,
                         BVH_MAX_CHANNELS);
    bool seen[BVH_MAX_CHANNELS] = {false};
    for (uint64_t i = 0; i < count; i++) {
        uint8_t channel = 0;
        if (!amx__bvh_next_token(lx, &tok))
            return fail_eof(lx, "a channel name", err);
        if (!channel_from_token(&tok, &channel))
            return amx__fail(err, AMX_ERR_PARSE, "line %u: unknown channel '%.*s' (expected Xposition ... Zrotation)",
                             tok.line, amx__bvh_token_print_len(&tok), tok.text);
        if (seen[channel])
            return amx__fail(err, AMX_ERR_INVALID_DATA, "line %u: channel '%.*s' listed twice for joint '%.*s'",
                             tok.line, amx__bvh_token_print_len(&tok), tok.text, (int)joint->name_len, joint->name);
        seen[channel] = true;
        joint->channels[joint->channel_count++] = channel;
    }
    joint->first_value = doc->values_per_frame;
    doc->values_per_frame += joint->channel_count;
    return AMX_OK;
}

static bool is_brace(const bvh_token *tok) { return tok->len == 1 && (tok->text[0] == '{' || tok->text[0] == '}'); }

/* The joint name: the tokens after the keyword on its line, up to an optional
 * '{' (consumed; *brace_read tells). */
static amx_result read_joint_name(bvh_lexer *lx, const bvh_token *keyword, bvh_joint *joint, bool *brace_read,
                                  amx_error *err)
{
    bvh_token tok;
    if (!amx__bvh_next_token_on_line(lx, &tok) || is_brace(&tok))
        return amx__fail(err, AMX_ERR_PARSE, "line %u: '%.*s' without a joint name", keyword->line,
                         amx__bvh_token_print_len(keyword), keyword->text);
    joint->name = tok.text;
    joint->name_len = tok.len;
    *brace_read = false;
    while (amx__bvh_next_token_on_line(lx, &tok)) {
        if (tok.len == 1 && tok.text[0] == '{') {
            *brace_read = true;
            break;
        }
        joint->name_len = (size_t)(tok.text + tok.len - joint->name);
    }
    return AMX_OK;
}

/* After ROOT / JOINT: name, '{', OFFSET, CHANNELS. *index receives the new joint. */
static amx_result parse_joint_header(bvh_document *doc, bvh_lexer *lx, const bvh_token *keyword, int32_t parent,
                                     int32_t *index, amx_error *err)
{
    if (doc->joint_count >= doc->max_joints)
        return amx__fail(err, AMX_ERR_LIMIT, "line %u: more than %u joints", keyword->line, doc->max_joints);
    bvh_joint joint;
    memset(&joint, 0, sizeof joint);
    joint.line = keyword->line;
    joint.parent = parent;
    bool brace_read = false;
    amx_result r = read_joint_name(lx, keyword, &joint, &brace_read, err);
    if (r == AMX_OK && !brace_read)
        r = expect_keyword(lx, "{", "'{'", err);
    if (r == AMX_OK)
        r = read_offset(lx, joint.offset, err);
    if (r == AMX_OK)
        r = read_channels(doc, lx, &joint, err);
    if (r != AMX_OK)
        return r;
    int32_t at = push_joint(doc);
    if (at < 0)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "line %u: out of memory for %u joints", keyword->line,
                         doc->joint_count + 1u);
    doc->joints[at] = joint;
    *index = at;
    return AMX_OK;
}

/* After "End": "Site { OFFSET x y z }". The end site is dropped. */
static amx_result parse_end_site(bvh_lexer *lx, amx_error *err)
{
    double offset[3];
    amx_result r = expect_keyword(lx, "Site", "'Site' after 'End'", err);
    if (r == AMX_OK)
        r = expect_keyword(lx, "{", "'{'", err);
    if (r == AMX_OK)
        r = read_offset(lx, offset, err);
    if (r == AMX_OK)
        r = expect_keyword(lx, "}", "'}' closing the End Site", err);
    return r;
}

static int compare_joint_names(const void *a, const void *b)
{
    const bvh_joint *ja = *(const bvh_joint *const *)a, *jb = *(const bvh_joint *const *)b;
    size_t n = ja->name_len < jb->name_len ? ja->name_len : jb->name_len;
    int c = memcmp(ja->name, jb->name, n);
    if (c != 0)
        return c;
    if (ja->name_len != jb->name_len)
        return ja->name_len < jb->name_len ? -1 : 1;
    return ja->line < jb->line ? -1 : (ja->line > jb->line ? 1 : 0);
}

/* Joint names are unique (they name the bones and the channels). O(n log n). */
static amx_result check_unique_names(const bvh_document *doc, amx_error *err)
{
    size_t size = (size_t)doc->joint_count * sizeof(const bvh_joint *);
    const bvh_joint **sorted = (const bvh_joint **)amx__alloc(&doc->allocator, size, _Alignof(const bvh_joint *));
    if (!sorted)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "bvh: out of memory (%zu bytes)", size);
    for (uint32_t i = 0; i < doc->joint_count; i++)
        sorted[i] = &doc->joints[i];
    qsort(sorted, doc->joint_count, sizeof *sorted, compare_joint_names);
    amx_result r = AMX_OK;
    for (uint32_t i = 1; i < doc->joint_count && r == AMX_OK; i++) {
        const bvh_joint *a = sorted[i - 1], *b = sorted[i];
        if (a->name_len == b->name_len && memcmp(a->name, b->name, a->name_len) == 0)
            r = amx__fail(err, AMX_ERR_DUPLICATE_NAME, "line %u: a second joint named '%.*s' (first on line %u)",
                          b->line, (int)b->name_len, b->name, a->line);
    }
    amx__free(&doc->allocator, (void *)sorted, size);
    return r;
}

/* One step inside joint `*current`: a child, an End Site or the closing brace. */
static amx_result parse_in_joint(bvh_document *doc, bvh_lexer *lx, const bvh_token *tok, int32_t *current,
                                 amx_error *err)
{
    if (amx__bvh_token_is(tok, "JOINT"))
        return parse_joint_header(doc, lx, tok, *current, current, err);
    if (amx__bvh_token_is(tok, "End"))
        return parse_end_site(lx, err);
    if (tok->len == 1 && tok->text[0] == '}') {
        *current = doc->joints[*current].parent;
        return AMX_OK;
    }
    return fail_found(tok, "'JOINT', 'End Site' or '}'", err);
}

amx_result amx__bvh_parse_hierarchy(bvh_document *doc, bvh_lexer *lx, amx_error *err)
{
    amx_result r = expect_keyword(lx, "HIERARCHY", "'HIERARCHY'", err);
    int32_t current = -1; /* the open joint, -1 between root blocks */
    while (r == AMX_OK) {
        bvh_token tok;
        const char *expected = current >= 0 ? "'JOINT', 'End Site' or '}'"
                               : doc->joint_count ? "'ROOT' or 'MOTION'"
                                                  : "'ROOT'";
        if (!amx__bvh_next_token(lx, &tok))
            return fail_eof(lx, expected, err);
        if (current >= 0)
            r = parse_in_joint(doc, lx, &tok, &current, err);
        else if (amx__bvh_token_is(&tok, "ROOT"))
            r = parse_joint_header(doc, lx, &tok, -1, &current, err);
        else if (doc->joint_count && amx__bvh_token_is(&tok, "MOTION"))
            return check_unique_names(doc, err);
        else
            r = fail_found(&tok, expected, err);
    }
    return r;
}
