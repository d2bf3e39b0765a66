/* Slots, templates and bone masks from the command line. */
#include "mixspec.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* ---- "not found": the file's animations, the closest first ---- */

#define DISTANCE_CHARS 64 /* names compared on their first 64 bytes */
#define LISTED_NAMES 8

static int lower(int c) { return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c; }

/* Levenshtein distance of a and b, ignoring ASCII case. */
static size_t edit_distance(const char *a, const char *b)
{
    size_t n = strnlen(a, DISTANCE_CHARS), m = strnlen(b, DISTANCE_CHARS);
    size_t row[DISTANCE_CHARS + 1];
    for (size_t j = 0; j <= m; j++)
        row[j] = j;
    for (size_t i = 1; i <= n; i++) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= m; j++) {
            size_t above = row[j];
            size_t substitute = diagonal + (lower((unsigned char)a[i - 1]) != lower((unsigned char)b[j - 1]));
            size_t best = above + 1 < row[j - 1] + 1 ? above + 1 : row[j - 1] + 1;
            row[j] = substitute < best ? substitute : best;
            diagonal = above;
        }
    }
    return row[m];
}

typedef struct ranked_name {
    size_t distance;
    uint32_t index;
} ranked_name;

static int by_distance(const void *a, const void *b)
{
    const ranked_name *x = (const ranked_name *)a, *y = (const ranked_name *)b;
    if (x->distance != y->distance)
        return x->distance < y->distance ? -1 : 1;
    return x->index < y->index ? -1 : x->index > y->index;
}

/* "animation 'Wlak' not found; the file has Walk, Run, ... (closest first)". */
static int animation_not_found(const char *path, const amx_animation_set *set, const char *name)
{
    uint32_t n = amx_animation_set_animation_count(set);
    ranked_name *ranks = n ? (ranked_name *)malloc(n * sizeof *ranks) : NULL;
    if (n == 0 || !ranks) {
        free(ranks);
        return cli_data_error(path, "animation '%s' not found%s", name, n ? "" : ": the file has no animation");
    }
    for (uint32_t i = 0; i < n; i++)
        ranks[i] = (ranked_name){edit_distance(name, amx_animation_name(amx_animation_set_animation(set, i))), i};
    qsort(ranks, n, sizeof *ranks, by_distance);
    char list[768] = "";
    size_t used = 0;
    for (uint32_t i = 0; i < n && i < LISTED_NAMES && used < sizeof list; i++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s'%s'", i ? ", " : "",
                                 amx_animation_name(amx_animation_set_animation(set, ranks[i].index)));
    free(ranks);
    if (n > LISTED_NAMES && used < sizeof list)
        snprintf(list + used, sizeof list - used, " and %u more", n - LISTED_NAMES);
    return cli_data_error(path, "animation '%s' not found; the file has %s%s", name, list,
                          n > 1 ? " (closest first)" : "");
}

int cli_find_animation(const char *path, const amx_animation_set *set, const char *name, uint32_t *index)
{
    if (amx_animation_set_find_animation(set, name, index) == AMX_OK)
        return CLI_EXIT_OK;
    return animation_not_found(path, set, name);
}

int cli_anim_or_first(const char *path, const amx_animation_set *set, const char *name, uint32_t *index)
{
    if (name)
        return cli_find_animation(path, set, name, index);
    if (amx_animation_set_animation_count(set) == 0)
        return cli_data_error(path, "the file has no animation");
    *index = 0;
    return CLI_EXIT_OK;
}

int cli_parse_wrap(const char *command, const char *text, amx_wrap_mode fallback, amx_wrap_mode *out)
{
    static const char *const names[] = {"clamp", "repeat"};
    int choice = 0;
    if (!text) {
        *out = fallback;
        return CLI_EXIT_OK;
    }
    int status = cli_parse_choice(command, "wrap", text, names, 2, &choice);
    *out = choice == 0 ? AMX_WRAP_MODE_CLAMP : AMX_WRAP_MODE_REPEAT;
    return status;
}

static bool parse_number(const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
        return false;
    *out = v;
    return true;
}

/* "ANIM[:WEIGHT[:OFFSET]]": the longest prefix that names an animation wins,
 * so animation names may contain ':'. */
static int resolve_slot_text(const char *path, const amx_animation_set *set, const char *text, cli_slot *out)
{
    size_t len = strlen(text);
    char *name = malloc(len + 1);
    if (!name)
        return cli_data_error(path, "out of memory");
    memcpy(name, text, len + 1);
    double numbers[2];
    int stripped = 0, status = CLI_EXIT_DATA;
    for (;;) {
        if (amx_animation_set_find_animation(set, name, &out->animation) == AMX_OK) {
            status = CLI_EXIT_OK;
            break;
        }
        char *colon = strrchr(name, ':');
        if (stripped == 2 || !colon || !parse_number(colon + 1, &numbers[stripped]))
            break;
        *colon = '\0';
        stripped++;
    }
    out->weight = stripped == 0 ? 1.0f : (float)numbers[stripped - 1];
    out->origin = stripped == 2 ? numbers[0] : 0.0;
    if (status != CLI_EXIT_OK)
        animation_not_found(path, set, name);
    free(name);
    return status;
}

static int find_bone_skeleton(const char *path, const amx_asset *asset, const char *bone,
                              const amx_skeleton **out)
{
    uint32_t n = amx_asset_skeleton_count(asset), index;
    if (n == 0)
        return cli_data_error(path, "bone '%s': the file has no skeleton", bone);
    for (uint32_t s = 0; s < n; s++)
        if (amx_skeleton_find_bone(amx_asset_skeleton(asset, s), bone, &index) == AMX_OK) {
            *out = amx_asset_skeleton(asset, s);
            return CLI_EXIT_OK;
        }
    return cli_data_error(path, "bone '%s' not found", bone);
}

int cli_add_bone_mask(const char *path, const amx_asset *asset, const char *bone, bool invert,
                      amx_weight_template **mask)
{
    const amx_skeleton *skel = NULL;
    int status = find_bone_skeleton(path, asset, bone, &skel);
    if (status != CLI_EXIT_OK)
        return status;
    amx_weight_template *subtree = NULL, *combined = NULL;
    amx_error err = {0};
    amx_result r = amx_weight_template_from_subtree(skel, "mask", "", bone, invert ? 0.0f : 1.0f,
                                                    invert ? 1.0f : 0.0f, 0, NULL, &subtree, &err);
    if (r != AMX_OK)
        return cli_library_error(path, "mask", r, &err);
    if (!*mask) {
        *mask = subtree;
        return CLI_EXIT_OK;
    }
    r = amx_weight_template_combine(*mask, subtree, AMX_TEMPLATE_OP_MULTIPLY, "mask", NULL, &combined, &err);
    amx_weight_template_free(subtree);
    if (r != AMX_OK)
        return cli_library_error(path, "mask", r, &err);
    amx_weight_template_free(*mask);
    *mask = combined;
    return CLI_EXIT_OK;
}

/* Checks a --template/--mask target's slot and that a slot gets templates or masks, not both. */
static int check_target(const char *command, const cli_opts *opts, uint32_t i, const cli_mix *mix,
                        const cli_mix_masks *masks)
{
    const cli_slot_target *t = &opts->targets[i];
    const char *option = t->option == CLI_OPT_TEMPLATE ? "template"
                         : t->option == CLI_OPT_MASK   ? "mask"
                                                       : "mask-invert";
    if (t->slot >= mix->slot_count)
        return cli_usage_error(command, "--%s %s@%u: there is no slot %u (%u --slot given)", option, t->name,
                               t->slot, t->slot, mix->slot_count);
    const cli_slot *slot = &mix->slots[t->slot];
    bool has_template = slot->template_index >= 0, has_mask = masks->slot[t->slot] != NULL;
    if ((t->option == CLI_OPT_TEMPLATE && (has_template || has_mask)) ||
        (t->option != CLI_OPT_TEMPLATE && has_template))
        return cli_usage_error(command, "slot %u: one --template, or --mask/--mask-invert options, not both",
                               t->slot);
    return CLI_EXIT_OK;
}

static int apply_target(const char *command, const char *path, const amx_asset *asset, const cli_opts *opts,
                        uint32_t i, cli_mix *mix, cli_mix_masks *masks)
{
    const cli_slot_target *t = &opts->targets[i];
    int status = check_target(command, opts, i, mix, masks);
    if (status != CLI_EXIT_OK)
        return status;
    if (t->option != CLI_OPT_TEMPLATE)
        return cli_add_bone_mask(path, asset, t->name, t->option == CLI_OPT_MASK_INVERT, &masks->slot[t->slot]);
    uint32_t index;
    if (amx_animation_set_find_template(amx_asset_animation_set(asset), t->name, &index) != AMX_OK)
        return cli_data_error(path, "template '%s' not found", t->name);
    mix->slots[t->slot].template_index = (int32_t)index;
    return CLI_EXIT_OK;
}

int cli_mix_from_opts(const char *command, const char *path, const amx_asset *asset, const cli_opts *opts,
                      cli_mix *mix, cli_mix_masks *masks)
{
    memset(mix, 0, sizeof *mix);
    memset(masks, 0, sizeof *masks);
    if (opts->slot_count == 0)
        return cli_usage_error(command, "at least one --slot ANIM[:WEIGHT[:OFFSET]] is needed");
    int status = cli_parse_wrap(command, opts->wrap, AMX_WRAP_MODE_REPEAT, &mix->wrap);
    const amx_animation_set *set = amx_asset_animation_set(asset);
    for (uint32_t s = 0; s < opts->slot_count && status == CLI_EXIT_OK; s++) {
        mix->slots[s].template_index = -1;
        status = resolve_slot_text(path, set, opts->slots[s], &mix->slots[s]);
        mix->slot_count = s + 1;
    }
    for (uint32_t i = 0; i < opts->target_count && status == CLI_EXIT_OK; i++)
        status = apply_target(command, path, asset, opts, i, mix, masks);
    for (uint32_t s = 0; s < mix->slot_count; s++)
        mix->slots[s].mask = masks->slot[s];
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT && status == CLI_EXIT_OK; s++) {
        if (!(opts->additive_slots & (1u << s)))
            continue;
        if (s >= mix->slot_count)
            return cli_usage_error(command, "--additive %u: there is no slot %u (%u --slot given)", s, s,
                                   mix->slot_count);
        mix->slots[s].additive = true;
    }
    mix->sync = opts->seen[CLI_OPT_SYNC];
    return status;
}

void cli_mix_masks_free(cli_mix_masks *masks)
{
    for (int s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        amx_weight_template_free(masks->slot[s]);
        masks->slot[s] = NULL;
    }
}

int cli_mix_add_ik(const char *path, const amx_asset *asset, const cli_opts *opts, cli_mix *mix)
{
    for (uint32_t i = 0; i < opts->ik_count && i < CLI_MAX_IK; i++) {
        const amx_skeleton *skel = NULL;
        int status = find_bone_skeleton(path, asset, opts->ik[i].bone, &skel);
        if (status != CLI_EXIT_OK)
            return status;
        cli_ik *ik = &mix->ik[mix->ik_count++];
        memset(ik, 0, sizeof *ik);
        ik->end_bone = opts->ik[i].bone;
        ik->target = opts->ik[i].target;
        ik->weight = opts->ik[i].weight;
        ik->follow_bone = -1;
    }
    return CLI_EXIT_OK;
}
