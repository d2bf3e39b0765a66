/* The mixer, play list and channel values behind every command. */
#include "rig.h"

#include <stdlib.h>
#include <string.h>

/* ---- rest values of value channels ---- */

/* The rest track of "<bone>.<value>" in one of the asset's skeletons, or NULL. */
static const amx_track *bone_rest_track(const amx_asset *asset, const char *channel, amx_type type)
{
    const char *dot = strrchr(channel, '.');
    if (!dot || dot == channel)
        return NULL;
    char bone[512];
    size_t len = (size_t)(dot - channel);
    if (len >= sizeof bone)
        return NULL;
    memcpy(bone, channel, len);
    bone[len] = '\0';
    for (int v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
        if (strcmp(dot + 1, amx_transform_value_name((amx_transform_value)v)) != 0)
            continue;
        for (uint32_t s = 0; s < amx_asset_skeleton_count(asset); s++) {
            const amx_skeleton *skel = amx_asset_skeleton(asset, s);
            uint32_t index;
            if (amx_skeleton_find_bone(skel, bone, &index) != AMX_OK)
                continue;
            const amx_track *track = amx_skeleton_default_track(skel, index, (amx_transform_value)v);
            if (track && amx_track_get_type(track) == type)
                return track;
        }
    }
    return NULL;
}

/* A neutral rest value: 0, identity, or 1 for scales; created tracks go to *owned. */
static amx_result neutral_track(const char *channel, amx_type type, const amx_track **out, amx_track **owned)
{
    amx_value value;
    switch (type) {
    case AMX_TYPE_FLOAT: *out = amx_track_default_zero_float(); return AMX_OK;
    case AMX_TYPE_QUAT: *out = amx_track_default_identity_quat(); return AMX_OK;
    case AMX_TYPE_VEC3:
        {
            const char *dot = strrchr(channel, '.');
            bool scale = dot && strcmp(dot, ".scale") == 0;
            *out = scale ? amx_track_default_one_vec3() : amx_track_default_zero_vec3();
            return AMX_OK;
        }
    case AMX_TYPE_INT: value = amx_value_int(0); break;
    case AMX_TYPE_RGBA: value = amx_value_rgba((amx_rgba){0, 0, 0, 0}); break;
    case AMX_TYPE_BOOL: value = amx_value_bool(false); break;
    case AMX_TYPE_STRING: value = amx_value_string(""); break;
    case AMX_TYPE_COUNT:
    default: return AMX_ERR_INVALID_ARGUMENT;
    }
    amx_result r = amx_track_create_default(&value, NULL, owned);
    *out = *owned;
    return r;
}

static amx_result add_value_channels(cli_rig *rig, const amx_asset *asset)
{
    uint32_t n = amx_animation_set_channel_count(rig->set);
    rig->values = calloc(n ? n : 1, sizeof *rig->values);
    rig->owned_tracks = calloc(n ? n : 1, sizeof *rig->owned_tracks);
    if (!rig->values || !rig->owned_tracks)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t c = 0; c < n; c++) {
        const char *name = amx_animation_set_channel_name(rig->set, c);
        amx_type type = amx_animation_set_channel_type(rig->set, c);
        const amx_track *rest = bone_rest_track(asset, name, type);
        amx_result r = rest ? AMX_OK : neutral_track(name, type, &rest, &rig->owned_tracks[c]);
        if (r != AMX_OK)
            return r;
        rig->values[c].type = type;
        amx_channel_desc desc = {0};
        desc.name = name;
        desc.value = &rig->values[c];
        desc.default_track = rest;
        r = amx_mixer_add_channel(rig->mixer, &desc, NULL);
        if (r != AMX_OK)
            return r;
    }
    return AMX_OK;
}

/* ---- creation ---- */

static amx_result create_rig(const amx_animation_set *set, const amx_asset *asset, const amx_skeleton *skeleton,
                             cli_rig **out)
{
    cli_rig *rig = calloc(1, sizeof *rig);
    if (!rig)
        return AMX_ERR_OUT_OF_MEMORY;
    rig->set = set;
    amx_result r;
    if (skeleton) {
        amx_character_desc cd = {0};
        cd.set = set;
        cd.skeleton = skeleton;
        cd.skip = AMX_SKELETON_SKIP_LOCAL | AMX_SKELETON_SKIP_WORLD | AMX_SKELETON_SKIP_SKIN; /* the tool draws model matrices */
        r = amx_character_create(&cd, NULL, &rig->character, NULL);
        if (r == AMX_OK) {
            rig->mixer = amx_character_mixer(rig->character);
            rig->playlist = amx_character_playlist(rig->character);
            rig->instance = amx_character_instance(rig->character);
        }
    } else {
        amx_playlist_init(&rig->own_playlist, rig->set);
        rig->playlist = &rig->own_playlist;
        amx_mixer_desc desc = {0};
        desc.set = rig->set;
        r = amx_mixer_create(&desc, NULL, &rig->mixer);
        if (r == AMX_OK)
            r = add_value_channels(rig, asset);
    }
    if (r != AMX_OK) {
        cli_rig_free(rig);
        return r;
    }
    *out = rig;
    return AMX_OK;
}

amx_result cli_rig_create(const amx_asset *asset, const amx_skeleton *skeleton, cli_rig **out)
{
    return create_rig(amx_asset_animation_set(asset), asset, skeleton, out);
}

amx_result cli_rig_create_with_set(const amx_animation_set *set, const amx_skeleton *skeleton, cli_rig **out)
{
    return skeleton ? create_rig(set, NULL, skeleton, out) : AMX_ERR_INVALID_ARGUMENT;
}

static void free_masks(cli_rig *rig)
{
    for (int s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        free(rig->masks[s].channels);
        free(rig->masks[s].weights);
        memset(&rig->masks[s], 0, sizeof rig->masks[s]);
    }
}

void cli_rig_free(cli_rig *rig)
{
    if (!rig)
        return;
    if (rig->character)
        amx_character_free(rig->character);
    else
        amx_mixer_free(rig->mixer);
    if (rig->owned_tracks)
        for (uint32_t c = 0; c < amx_animation_set_channel_count(rig->set); c++)
            amx_track_free(rig->owned_tracks[c]);
    free(rig->owned_tracks);
    free(rig->values);
    free_masks(rig);
    free(rig);
}

/* ---- the mix ---- */

/* The mask's entries that name channels of the mixer (a rig without a
 * skeleton; a character resolves its own masks, amx_character_set_mask). */
static amx_result resolve_mask(cli_rig *rig, uint32_t s, const amx_weight_template *mask)
{
    if (rig->character)
        return amx_character_set_mask(rig->character, s, mask, false);
    cli_slot_mask *out = &rig->masks[s];
    uint32_t n = amx_weight_template_count(mask);
    out->channels = malloc((n ? n : 1) * sizeof *out->channels);
    out->weights = malloc((n ? n : 1) * sizeof *out->weights);
    if (!out->channels || !out->weights)
        return AMX_ERR_OUT_OF_MEMORY;
    return amx_mixer_template_channels(rig->mixer, mask, false, out->channels, out->weights, n, &out->count);
}

static amx_result set_slot(cli_rig *rig, uint32_t s, const cli_slot *slot, const cli_mix *mix)
{
    amx_playlist *pl = rig->playlist;
    amx_result r = amx_playlist_set_animation(pl, s, (int32_t)slot->animation);
    if (r == AMX_OK && slot->fade_to > slot->fade_from) {
        r = amx_playlist_set_start_weight(pl, s, 0.0f, slot->fade_from);
        if (r == AMX_OK)
            r = amx_playlist_set_end_weight(pl, s, slot->weight, slot->fade_to);
    } else if (r == AMX_OK) {
        r = amx_playlist_set_weight(pl, s, slot->weight);
    }
    if (r == AMX_OK)
        r = amx_playlist_set_additive(pl, s, slot->additive);
    if (r == AMX_OK)
        r = amx_playlist_set_time_origin(pl, s, slot->origin);
    if (r == AMX_OK)
        r = amx_playlist_set_wrap_mode(pl, s, mix->wrap);
    if (r == AMX_OK)
        r = amx_playlist_set_template(pl, s, slot->template_index, slot->template_invert);
    if (r == AMX_OK && mix->sync)
        r = amx_playlist_set_sync_group(pl, s, 0);
    if (r == AMX_OK && slot->mask)
        r = resolve_mask(rig, s, slot->mask);
    return r;
}

/* ik[i]'s bones from the end bone's name, and its weight curve in fade slot i. */
static amx_result set_ik(cli_rig *rig, uint32_t i, const cli_ik *ik)
{
    const amx_skeleton *skel = amx_skeleton_instance_skeleton(rig->instance);
    amx_ik_two_bone_job job;
    memset(&job, 0, sizeof job);
    if (amx_skeleton_find_bone(skel, ik->end_bone, &job.end_bone) != AMX_OK)
        return AMX_ERR_NOT_FOUND;
    int32_t mid = amx_skeleton_bone_parent(skel, job.end_bone);
    int32_t start = mid >= 0 ? amx_skeleton_bone_parent(skel, (uint32_t)mid) : -1;
    if (start < 0)
        return AMX_ERR_PARENT_ORDER;
    job.mid_bone = (uint32_t)mid;
    job.start_bone = (uint32_t)start;
    job.target = ik->target;
    rig->ik_specs[i] = *ik;
    if (ik->follow_bone >= (int32_t)amx_skeleton_bone_count(skel))
        return AMX_ERR_INDEX_RANGE;
    uint32_t index = 0;
    amx_result added = amx_character_add_two_bone_ik(rig->character, &job, &index);
    if (added != AMX_OK)
        return added;
    rig->ik[i] = amx_character_two_bone_ik(rig->character, index);
    bool fades = ik->fade_to > ik->fade_from;
    amx_result r = amx_playlist_set_start_weight(&rig->ik_fades, i, fades ? 0.0f : ik->weight, ik->fade_from);
    return r == AMX_OK ? amx_playlist_set_end_weight(&rig->ik_fades, i, ik->weight, fades ? ik->fade_to : ik->fade_from)
                       : r;
}

amx_result cli_rig_set_mix(cli_rig *rig, const cli_mix *mix)
{
    amx_playlist_clear(rig->playlist);
    amx_playlist_init(&rig->ik_fades, NULL);
    free_masks(rig);
    rig->ik_count = 0;
    if (rig->character)
        amx_character_clear_ik(rig->character);
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) { /* forget the last mix's masks */
        (void)amx_mixer_reset_template(rig->mixer, s);
        if (rig->character)
            (void)amx_character_set_mask(rig->character, s, NULL, false);
    }
    for (uint32_t s = 0; s < mix->slot_count; s++) {
        amx_result r = set_slot(rig, s, &mix->slots[s], mix);
        if (r != AMX_OK)
            return r;
    }
    if (mix->ik_count > 0 && !rig->instance)
        return AMX_ERR_INVALID_ARGUMENT;
    for (uint32_t i = 0; i < mix->ik_count && i < CLI_MAX_IK; i++) {
        amx_result r = set_ik(rig, i, &mix->ik[i]);
        if (r != AMX_OK)
            return r;
        rig->ik_count = i + 1;
    }
    return AMX_OK;
}

static void apply_masks(cli_rig *rig)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++) {
        const cli_slot_mask *m = &rig->masks[s];
        for (size_t i = 0; i < m->count; i++)
            amx_mixer_set_channel_weight(rig->mixer, s, m->channels[i], m->weights[i]);
    }
}

amx_result cli_rig_mix(cli_rig *rig, double t)
{
    if (rig->character)
        return amx_character_blend(rig->character, t);
    amx_result r = amx_playlist_setup_mixer(rig->playlist, rig->mixer, t);
    if (r != AMX_OK)
        return r;
    apply_masks(rig);
    amx_mixer_eval(rig->mixer, AMX_EVAL_ALL);
    return AMX_OK;
}

void cli_rig_compute(cli_rig *rig)
{
    if (rig->instance)
        amx_skeleton_instance_compute(rig->instance, NULL);
}

/* The IK jobs' inputs at time t (targets following a bone's joint in the
 * animated pose, weights from their fades), then the character's IK and
 * matrices (the jobs share one compute: each job's bones must not be below
 * another job's). */
static amx_result run_ik(cli_rig *rig, double t)
{
    const amx_mat34 *model = amx_skeleton_instance_model_matrices(rig->instance);
    for (uint32_t i = 0; i < rig->ik_count; i++) {
        const cli_ik *spec = &rig->ik_specs[i];
        if (spec->follow_bone >= 0) {
            const amx_mat34 *m = &model[spec->follow_bone];
            amx_vec3 moved = amx_vec3_sub(amx_vec3_make(m->m[9], m->m[10], m->m[11]), spec->follow_origin);
            rig->ik[i]->target = amx_vec3_add(spec->target, amx_vec3_mul(spec->follow_axes, moved));
        }
        rig->ik[i]->weight = amx_ik_playlist_weight(&rig->ik_fades, i, t);
    }
    return amx_character_solve(rig->character, NULL);
}

amx_result cli_rig_eval(cli_rig *rig, double t)
{
    if (!rig->character)
        return cli_rig_mix(rig, t);
    amx_result r = amx_character_mix(rig->character, t, NULL); /* setup, masks, eval, matrices */
    return r == AMX_OK ? run_ik(rig, t) : r;
}

const amx_value *cli_rig_value(const cli_rig *rig, uint32_t channel)
{
    return rig->values && channel < amx_animation_set_channel_count(rig->set) ? &rig->values[channel] : NULL;
}

void cli_rig_used_channels(cli_rig *rig, const uint32_t **channels, size_t *count)
{
    amx_mixer_used_channels(rig->mixer, rig->instance ? AMX_EVAL_DETAIL : AMX_EVAL_GLOBAL, channels, count);
}

float cli_rig_contribution(const cli_rig *rig, uint32_t slot, uint32_t channel)
{
    if (amx_mixer_slot_animation(rig->mixer, slot) < 0)
        return 0.0f;
    float w = amx_mixer_slot_weight(rig->mixer, slot);
    return w > 0.0f ? w * amx_mixer_channel_weight(rig->mixer, slot, channel) : 0.0f;
}

/* ---- skeletons ---- */

uint32_t cli_animated_bone_count(const amx_skeleton *skeleton, const amx_animation_set *set)
{
    uint32_t count = 0;
    for (uint32_t b = 0; b < amx_skeleton_bone_count(skeleton); b++) {
        const char *bone = amx_skeleton_bone_name(skeleton, b);
        for (int v = 0; v < AMX_TRANSFORM_VALUE_COUNT; v++) {
            uint32_t channel;
            char suffix[16];
            suffix[0] = '.';
            strcpy(suffix + 1, amx_transform_value_name((amx_transform_value)v));
            if (amx_animation_set_find_channel2(set, bone, suffix, &channel) == AMX_OK) {
                count++;
                break;
            }
        }
    }
    return count;
}

const amx_skeleton *cli_pick_skeleton(const amx_asset *asset, const char *name)
{
    uint32_t n = amx_asset_skeleton_count(asset), index;
    if (name)
        return amx_asset_find_skeleton(asset, name, &index) == AMX_OK ? amx_asset_skeleton(asset, index) : NULL;
    const amx_skeleton *best = NULL;
    uint32_t best_count = 0;
    for (uint32_t s = 0; s < n; s++) {
        const amx_skeleton *skel = amx_asset_skeleton(asset, s);
        uint32_t count = cli_animated_bone_count(skel, amx_asset_animation_set(asset));
        if (!best || count > best_count) {
            best = skel;
            best_count = count;
        }
    }
    return best;
}

amx_result cli_copy_skeleton(const amx_skeleton *src, const char *const *names, amx_skeleton **out, amx_error *err)
{
    uint32_t n = amx_skeleton_bone_count(src);
    amx_bone_desc *bones = malloc(n * sizeof *bones);
    if (!bones)
        return AMX_ERR_OUT_OF_MEMORY;
    for (uint32_t b = 0; b < n; b++) {
        amx_skeleton_bone(src, b, &bones[b]);
        if (names && names[b])
            bones[b].name = names[b];
    }
    amx_result r = amx_skeleton_create(bones, n, NULL, out, err);
    free(bones);
    return r;
}
