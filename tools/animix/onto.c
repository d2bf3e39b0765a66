/* Bone-name maps and retargeting for `animix convert --onto` (onto.h). */
#include "onto.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "animix/gltf.h"
#include "cli.h"
#include "load.h"
#include "rig.h"

typedef struct bone_pair {
    const char *source, *target; /* into bone_map.text */
    uint32_t line;
} bone_pair;

typedef struct bone_map {
    const char *path;
    amx_buffer text; /* the file, its words NUL-terminated in place */
    bone_pair *pairs;
    uint32_t count;
} bone_map;

static void map_free(bone_map *map)
{
    amx_buffer_free(&map->text);
    free(map->pairs);
}

/* ---- names ---- */

/* Length of the node part of a track name: up to its last '.' (the value
 * names, "pos", "morph0", ..., have none), the whole name without one. */
static size_t node_length(const char *track)
{
    const char *dot = strrchr(track, '.');
    return dot ? (size_t)(dot - track) : strlen(track);
}

/* True when `name` is a bone of one of the asset's skeletons or the node of one of its tracks. */
static bool asset_has_name(const amx_asset *asset, const char *name)
{
    uint32_t index;
    for (uint32_t s = 0; s < amx_asset_skeleton_count(asset); s++)
        if (amx_skeleton_find_bone(amx_asset_skeleton(asset, s), name, &index) == AMX_OK)
            return true;
    const amx_animation_set *set = amx_asset_animation_set(asset);
    size_t n = strlen(name);
    for (uint32_t c = 0; c < amx_animation_set_channel_count(set); c++) {
        const char *channel = amx_animation_set_channel_name(set, c);
        if (node_length(channel) == n && strncmp(channel, name, n) == 0)
            return true;
    }
    return false;
}

/* The pair whose source is the first n bytes of name, or NULL. */
static const bone_pair *map_find(const bone_map *map, const char *name, size_t n)
{
    for (uint32_t i = 0; i < map->count; i++)
        if (strlen(map->pairs[i].source) == n && strncmp(map->pairs[i].source, name, n) == 0)
            return &map->pairs[i];
    return NULL;
}

/* ---- the map file ---- */

/* Splits line (NUL-terminated, modified) into at most 3 words. */
static int split_words(char *line, char **words)
{
    int n = 0;
    for (char *p = line; *p && n < 3;) {
        while (*p == ' ' || *p == '\t' || *p == '\r')
            *p++ = '\0';
        if (!*p)
            break;
        words[n++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r')
            p++;
    }
    return n;
}

static int add_pair(bone_map *map, char *source, char *target, uint32_t line, uint32_t *capacity)
{
    if (map->count == *capacity) {
        uint32_t grown = *capacity ? *capacity * 2 : 16;
        bone_pair *pairs = realloc(map->pairs, grown * sizeof *pairs);
        if (!pairs)
            return cli_data_error(map->path, "out of memory");
        map->pairs = pairs;
        *capacity = grown;
    }
    map->pairs[map->count++] = (bone_pair){source, target, line};
    return CLI_EXIT_OK;
}

/* Reads the map: pairs in file order (syntax checked here, names in check_map). */
static int read_map(const char *path, bone_map *map)
{
    memset(map, 0, sizeof *map);
    map->path = path;
    amx_error err = {0};
    amx_result r = amx_read_file(path, CLI_MAX_INPUT_SIZE, NULL, &map->text, &err);
    if (r != AMX_OK)
        return cli_data_error(path, "cannot read the bone map: %s", cli_without_path(cli_error_text(r, &err), path));
    char *text = (char *)map->text.data, subject[1100];
    uint32_t capacity = 0, line = 0;
    for (char *start = text, *end; start < text + map->text.size; start = end + 1) {
        end = memchr(start, '\n', map->text.size - (size_t)(start - text));
        end = end ? end : text + map->text.size;
        *end = '\0';
        line++;
        char *words[3];
        int n = split_words(start, words);
        if (n == 0 || words[0][0] == '#')
            continue;
        snprintf(subject, sizeof subject, "%s:%u", path, line);
        if (n != 2)
            return cli_data_error(subject, "expected 'SOURCE TARGET' (two names), got %s", n == 1 ? "one" : "more");
        if (add_pair(map, words[0], words[1], line, &capacity) != CLI_EXIT_OK)
            return CLI_EXIT_DATA;
    }
    return CLI_EXIT_OK;
}

/* The character's node names (amx_gltf_node_names: NUL-separated, *count of them). */
static int character_nodes(const char *path, amx_buffer *names, uint32_t *count)
{
    amx_buffer file = {0};
    amx_error err = {0};
    amx_result r = amx_read_file(path, CLI_MAX_INPUT_SIZE, NULL, &file, &err);
    if (r == AMX_OK)
        r = amx_gltf_node_names(file.data, file.size, NULL, names, count, &err);
    amx_buffer_free(&file);
    return r == AMX_OK ? CLI_EXIT_OK
                       : cli_data_error(path, "cannot read the character: %s",
                                        cli_without_path(cli_error_text(r, &err), path));
}

static bool names_have(const amx_buffer *names, uint32_t count, const char *name)
{
    const char *p = (const char *)names->data;
    for (uint32_t i = 0; i < count; i++, p += strlen(p) + 1)
        if (strcmp(p, name) == 0)
            return true;
    return false;
}

/* Pair i against ANIMS, the character and the pairs before it. */
static int check_pair(const bone_map *map, uint32_t i, const amx_asset *anims, const amx_buffer *nodes,
                      uint32_t node_count)
{
    const bone_pair *p = &map->pairs[i];
    char subject[1100];
    snprintf(subject, sizeof subject, "%s:%u", map->path, p->line);
    for (uint32_t j = 0; j < i; j++) {
        if (strcmp(map->pairs[j].source, p->source) == 0)
            return cli_data_error(subject, "'%s' is mapped twice (also on line %u)", p->source, map->pairs[j].line);
        if (strcmp(map->pairs[j].target, p->target) == 0)
            return cli_data_error(subject, "two bones onto '%s' ('%s' on line %u, '%s' here)", p->target,
                                  map->pairs[j].source, map->pairs[j].line, p->source);
    }
    if (!asset_has_name(anims, p->source))
        return cli_data_error(subject, "'%s' is no bone or animated node of the animations' file", p->source);
    if (!names_have(nodes, node_count, p->target))
        return cli_data_error(subject, "the character has no node '%s'", p->target);
    if (!map_find(map, p->target, strlen(p->target)) && asset_has_name(anims, p->target))
        return cli_data_error(subject, "'%s' already names a bone or node of the animations that the map leaves "
                              "as it is (two would drive one node)", p->target);
    return CLI_EXIT_OK;
}

static int check_map(const bone_map *map, const amx_asset *anims, const char *character_path)
{
    amx_buffer nodes = {0};
    uint32_t node_count = 0;
    int status = character_nodes(character_path, &nodes, &node_count);
    for (uint32_t i = 0; i < map->count && status == CLI_EXIT_OK; i++)
        status = check_pair(map, i, anims, &nodes, node_count);
    amx_buffer_free(&nodes);
    return status;
}

/* ---- renaming ---- */

/* "<target>.<value>" for a mapped track, else NULL (malloc'd; *failed on no memory). */
static char *renamed_track(const bone_map *map, const char *track, bool *failed)
{
    size_t n = node_length(track);
    const bone_pair *p = map_find(map, track, n);
    if (!p)
        return NULL;
    size_t t = strlen(p->target), rest = strlen(track + n);
    char *name = malloc(t + rest + 1);
    if (!name) {
        *failed = true;
        return NULL;
    }
    memcpy(name, p->target, t);
    memcpy(name + t, track + n, rest + 1);
    return name;
}

static amx_result rename_animation(const bone_map *map, const amx_animation *src, amx_animation **out,
                                   amx_error *err)
{
    uint32_t n = amx_animation_track_count(src);
    char **names = calloc(n ? n : 1, sizeof *names);
    bool failed = names == NULL;
    for (uint32_t i = 0; i < n && !failed; i++)
        names[i] = renamed_track(map, amx_animation_track_name(src, i), &failed);
    amx_result r = failed ? AMX_ERR_OUT_OF_MEMORY
                          : amx_animation_copy_renamed(src, NULL, (const char *const *)names, NULL, out, err);
    for (uint32_t i = 0; names && i < n; i++)
        free(names[i]);
    free(names);
    return r;
}

static amx_result rename_skeleton(const bone_map *map, const amx_skeleton *src, amx_skeleton **out, amx_error *err)
{
    uint32_t n = amx_skeleton_bone_count(src);
    const char **names = malloc(n * sizeof *names);
    if (!names)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t b = 0; b < n; b++) {
        const char *bone = amx_skeleton_bone_name(src, b);
        const bone_pair *p = map_find(map, bone, strlen(bone));
        names[b] = p ? p->target : NULL;
    }
    amx_result r = cli_copy_skeleton(src, names, out, err);
    free(names);
    return r;
}

typedef struct asset_parts {
    amx_animation **anims;
    amx_skeleton **skels;
    const char **skel_names;
    uint32_t anim_count, skel_count;
} asset_parts;

static void parts_free(asset_parts *p)
{
    for (uint32_t i = 0; p->anims && i < p->anim_count; i++)
        amx_animation_free(p->anims[i]);
    for (uint32_t s = 0; p->skels && s < p->skel_count; s++)
        amx_skeleton_free(p->skels[s]);
    free(p->anims);
    free(p->skels);
    free(p->skel_names);
}

static bool parts_alloc(asset_parts *p, uint32_t anims, uint32_t skels)
{
    memset(p, 0, sizeof *p);
    p->anims = calloc(anims ? anims : 1, sizeof *p->anims);
    p->skels = calloc(skels ? skels : 1, sizeof *p->skels);
    p->skel_names = calloc(skels ? skels : 1, sizeof *p->skel_names);
    return p->anims && p->skels && p->skel_names;
}

/* The parts into an asset (which takes them; the arrays are freed). */
static amx_result parts_to_asset(asset_parts *p, amx_asset **out, amx_error *err)
{
    amx_result r = cli_make_asset(p->anims, p->anim_count, p->skels, p->skel_names, p->skel_count, out, err);
    p->anim_count = p->skel_count = 0;
    parts_free(p);
    return r;
}

static int rename_asset(const char *path, const bone_map *map, const amx_asset *src, amx_asset **out)
{
    const amx_animation_set *set = amx_asset_animation_set(src);
    uint32_t na = amx_animation_set_animation_count(set), ns = amx_asset_skeleton_count(src);
    asset_parts p;
    amx_error err = {0};
    amx_result r = parts_alloc(&p, na, ns) ? AMX_OK : AMX_ERR_OUT_OF_MEMORY;
    for (; r == AMX_OK && p.anim_count < na; p.anim_count += r == AMX_OK)
        r = rename_animation(map, amx_animation_set_animation(set, p.anim_count), &p.anims[p.anim_count], &err);
    for (; r == AMX_OK && p.skel_count < ns; p.skel_count += r == AMX_OK) {
        p.skel_names[p.skel_count] = amx_asset_skeleton_name(src, p.skel_count);
        r = rename_skeleton(map, amx_asset_skeleton(src, p.skel_count), &p.skels[p.skel_count], &err);
    }
    if (r == AMX_OK)
        r = parts_to_asset(&p, out, &err);
    else
        parts_free(&p);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(path, "cannot rename the bones", r, &err);
}

/* ---- retargeting ---- */

/* The character's skeleton with the most bones named like bones of source (NULL when none is). */
static const amx_skeleton *matching_skeleton(const amx_asset *character, const amx_skeleton *source)
{
    const amx_skeleton *best = NULL;
    uint32_t best_count = 0, index;
    for (uint32_t s = 0; s < amx_asset_skeleton_count(character); s++) {
        const amx_skeleton *skel = amx_asset_skeleton(character, s);
        uint32_t count = 0;
        for (uint32_t b = 0; b < amx_skeleton_bone_count(skel); b++)
            count += amx_skeleton_find_bone(source, amx_skeleton_bone_name(skel, b), &index) == AMX_OK;
        if (count > best_count) {
            best = skel;
            best_count = count;
        }
    }
    return best;
}

static int retarget_with(const char *path, const amx_asset *src, const amx_skeleton *from, const amx_skeleton *to,
                         amx_asset **out)
{
    const amx_animation_set *set = amx_asset_animation_set(src);
    uint32_t na = amx_animation_set_animation_count(set);
    asset_parts p;
    amx_error err = {0};
    amx_result r = parts_alloc(&p, na, 0) ? AMX_OK : AMX_ERR_OUT_OF_MEMORY;
    for (; r == AMX_OK && p.anim_count < na; p.anim_count += r == AMX_OK) {
        amx_retarget_desc d = {0};
        d.source = from;
        d.target = to;
        d.animation = amx_animation_set_animation(set, p.anim_count);
        r = amx_retarget_animation(&d, NULL, &p.anims[p.anim_count], &err);
    }
    if (r == AMX_OK)
        r = parts_to_asset(&p, out, &err);
    else
        parts_free(&p);
    return r == AMX_OK ? CLI_EXIT_OK : cli_library_error(path, "cannot retarget", r, &err);
}

static int retarget_asset(const char *path, const amx_asset *src, const char *character_path, amx_asset **out)
{
    const amx_skeleton *from = cli_pick_skeleton(src, NULL);
    if (!from)
        return cli_data_error(path, "--retarget needs the skeleton the animations were made for, and the file has "
                              "none (without --retarget the tracks bind to the character's nodes by name)");
    amx_asset *character = NULL;
    amx_error err = {0};
    amx_result r = amx_gltf_load_file(character_path, NULL, NULL, &character, &err);
    if (r != AMX_OK)
        return cli_data_error(character_path, "cannot read the character: %s",
                              cli_without_path(cli_error_text(r, &err), character_path));
    const amx_skeleton *to = matching_skeleton(character, from);
    int status = to ? retarget_with(path, src, from, to, out)
                    : cli_data_error(character_path, "--retarget: %s", amx_asset_skeleton_count(character) == 0
                                         ? "the character has no skin to retarget onto"
                                         : "no bone of the character's skins is named like a bone of the "
                                           "animations' skeleton (--map FILE pairs other names)");
    amx_asset_free(character);
    return status;
}

int cli_onto_prepare(const char *anims_path, const amx_asset *anims, const char *character_path,
                     const char *map_path, bool retarget, amx_asset **out)
{
    bone_map map = {0};
    int status = map_path ? read_map(map_path, &map) : CLI_EXIT_OK;
    if (status == CLI_EXIT_OK && map_path)
        status = check_map(&map, anims, character_path);
    amx_asset *renamed = NULL;
    if (status == CLI_EXIT_OK)
        status = rename_asset(anims_path, &map, anims, &renamed);
    map_free(&map);
    if (status != CLI_EXIT_OK || !retarget) {
        *out = renamed;
        return status;
    }
    status = retarget_asset(anims_path, renamed, character_path, out);
    amx_asset_free(renamed);
    return status;
}
