/* Characters (character.h): a mixer, a play list, a skeleton instance and IK
 * jobs in one object, and the frame that runs them in order. */
#include <math.h>
#include <string.h>

#include "animix/character.h"
#include "internal.h"

typedef enum ik_kind { IK_TWO_BONE, IK_AIM } ik_kind;

typedef struct ik_entry {
    ik_kind kind;
    union {
        amx_ik_two_bone_job two_bone;
        amx_ik_aim_job aim;
    } job;
} ik_entry;

/* A slot's mask resolved to the mixer's channels. */
typedef struct slot_mask {
    uint32_t *channels;
    float *weights;
    uint32_t count;
} slot_mask;

struct amx_character {
    amx_allocator allocator;
    amx_mixer *mixer;
    amx_skeleton_instance *instance;
    amx_playlist playlist;
    ik_entry ik[AMX_CHARACTER_MAX_IK];
    uint32_t ik_count;
    slot_mask masks[AMX_MIXER_SLOT_COUNT];     /* count = the arrays' size */
    uint32_t mask_used[AMX_MIXER_SLOT_COUNT];  /* entries of masks[s] that name mixer channels */
};

static void free_mask(const amx_allocator *a, slot_mask *m)
{
    amx__free(a, m->channels, (size_t)m->count * sizeof *m->channels);
    amx__free(a, m->weights, (size_t)m->count * sizeof *m->weights);
    memset(m, 0, sizeof *m);
}

static amx_result fail(amx_error *err, amx_result r, const char *what)
{
    return amx__fail(err, r, "character: %s: %s", what, amx_result_str(r));
}

amx_result amx_character_create(const amx_character_desc *desc, const amx_allocator *allocator,
                                amx_character **out, amx_error *err)
{
    amx_allocator alloc;
    if (!desc || !desc->set || !desc->skeleton || !out)
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "character: NULL desc, set, skeleton or out");
    if (!amx__allocator_resolve(allocator, &alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "character: allocator with only one of alloc / free");
    amx_character *c = (amx_character *)amx__calloc(&alloc, sizeof *c, _Alignof(amx_character));
    if (!c)
        return fail(err, AMX_ERR_OUT_OF_MEMORY, "allocation");
    c->allocator = alloc;
    amx_mixer_desc md = {desc->set, desc->quat_blend, desc->mixer_flags};
    amx_skeleton_instance_desc id = {desc->lod_blend_distance, desc->skip};
    amx_result r = amx_mixer_create(&md, &alloc, &c->mixer);
    const char *what = "mixer";
    if (r == AMX_OK) {
        what = "skeleton instance";
        r = amx_skeleton_instance_create(desc->skeleton, &id, &alloc, &c->instance);
    }
    if (r == AMX_OK) {
        what = "registering the bones";
        r = amx_skeleton_instance_register(c->instance, c->mixer, desc->prefix);
    }
    if (r != AMX_OK) {
        amx_character_free(c);
        return fail(err, r, what);
    }
    amx_playlist_init(&c->playlist, desc->set);
    *out = c;
    return AMX_OK;
}

void amx_character_free(amx_character *character)
{
    if (!character)
        return;
    amx_allocator alloc = character->allocator;
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        free_mask(&alloc, &character->masks[s]);
    amx_mixer_free(character->mixer); /* first: it borrows the instance's values */
    amx_skeleton_instance_free(character->instance);
    amx__free(&alloc, character, sizeof *character);
}

amx_playlist *amx_character_playlist(amx_character *character) { return character ? &character->playlist : NULL; }
amx_mixer *amx_character_mixer(amx_character *character) { return character ? character->mixer : NULL; }
amx_skeleton_instance *amx_character_instance(amx_character *character)
{
    return character ? character->instance : NULL;
}

/* ---- masks ---- */

amx_result amx_character_set_mask(amx_character *character, uint32_t slot, const amx_weight_template *mask,
                                  bool invert)
{
    if (!character)
        return AMX_ERR_INVALID_ARGUMENT;
    if (slot >= AMX_MIXER_SLOT_COUNT)
        return AMX_ERR_INDEX_RANGE;
    slot_mask m;
    memset(&m, 0, sizeof m);
    uint32_t n = mask ? amx_weight_template_count(mask) : 0u;
    if (n > 0) {
        m.channels = (uint32_t *)amx__alloc(&character->allocator, (size_t)n * sizeof *m.channels, 4);
        m.weights = (float *)amx__alloc(&character->allocator, (size_t)n * sizeof *m.weights, 4);
        if (!m.channels || !m.weights) {
            m.count = n;
            free_mask(&character->allocator, &m);
            return AMX_ERR_OUT_OF_MEMORY;
        }
    }
    size_t count = 0;
    if (n > 0)
        (void)amx_mixer_template_channels(character->mixer, mask, invert, m.channels, m.weights, n, &count);
    free_mask(&character->allocator, &character->masks[slot]);
    m.count = n;
    character->masks[slot] = m;
    character->mask_used[slot] = (uint32_t)count;
    return AMX_OK;
}

static void apply_masks(amx_character *c)
{
    for (uint32_t s = 0; s < AMX_MIXER_SLOT_COUNT; s++)
        for (uint32_t e = 0; e < c->mask_used[s]; e++)
            (void)amx_mixer_set_channel_weight(c->mixer, s, c->masks[s].channels[e], c->masks[s].weights[e]);
}

/* ---- IK ---- */

static amx_result add_ik(amx_character *c, ik_entry *entry, uint32_t *out_index)
{
    if (c->ik_count >= AMX_CHARACTER_MAX_IK)
        return AMX_ERR_LIMIT;
    amx_result r = entry->kind == IK_TWO_BONE ? amx_ik_two_bone_validate(&entry->job.two_bone)
                                              : amx_ik_aim_validate(&entry->job.aim);
    if (r != AMX_OK)
        return r;
    c->ik[c->ik_count] = *entry;
    if (out_index)
        *out_index = c->ik_count;
    c->ik_count++;
    return AMX_OK;
}

/* The entry of kind `kind` at index, or NULL. */
static ik_entry *entry_of(amx_character *c, uint32_t index, ik_kind kind)
{
    return c && index < c->ik_count && c->ik[index].kind == kind ? &c->ik[index] : NULL;
}

amx_result amx_character_add_two_bone_ik(amx_character *character, const amx_ik_two_bone_job *job,
                                         uint32_t *out_index)
{
    ik_entry e;
    memset(&e, 0, sizeof e);
    if (!character || !job)
        return AMX_ERR_INVALID_ARGUMENT;
    e.kind = IK_TWO_BONE;
    e.job.two_bone = *job;
    e.job.two_bone.instance = character->instance;
    return add_ik(character, &e, out_index);
}

amx_result amx_character_add_aim_ik(amx_character *character, const amx_ik_aim_job *job, uint32_t *out_index)
{
    ik_entry e;
    memset(&e, 0, sizeof e);
    if (!character || !job)
        return AMX_ERR_INVALID_ARGUMENT;
    e.kind = IK_AIM;
    e.job.aim = *job;
    e.job.aim.instance = character->instance;
    return add_ik(character, &e, out_index);
}

amx_ik_two_bone_job *amx_character_two_bone_ik(amx_character *character, uint32_t index)
{
    ik_entry *e = entry_of(character, index, IK_TWO_BONE);
    return e ? &e->job.two_bone : NULL;
}

amx_ik_aim_job *amx_character_aim_ik(amx_character *character, uint32_t index)
{
    ik_entry *e = entry_of(character, index, IK_AIM);
    return e ? &e->job.aim : NULL;
}

void amx_character_clear_ik(amx_character *character)
{
    if (character)
        character->ik_count = 0;
}

/* ---- frames ---- */

amx_result amx_character_blend(amx_character *character, double global_time)
{
    if (!character)
        return AMX_ERR_INVALID_ARGUMENT;
    if (!isfinite(global_time))
        return AMX_ERR_NON_FINITE;
    amx_result r = amx_playlist_setup_mixer(&character->playlist, character->mixer, global_time);
    apply_masks(character);
    amx_mixer_eval(character->mixer, AMX_EVAL_ALL);
    return r;
}

amx_result amx_character_mix(amx_character *character, double global_time, const amx_mat34 *root_world)
{
    amx_result r = amx_character_blend(character, global_time);
    if (r != AMX_ERR_INVALID_ARGUMENT && r != AMX_ERR_NON_FINITE)
        amx_skeleton_instance_compute(character->instance, root_world);
    return r;
}

amx_result amx_character_solve(amx_character *character, const amx_mat34 *root_world)
{
    if (!character)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result first = AMX_OK;
    for (uint32_t i = 0; i < character->ik_count; i++) {
        ik_entry *e = &character->ik[i];
        amx_result r;
        if (e->kind == IK_TWO_BONE) {
            e->job.two_bone.instance = character->instance; /* whatever the caller did to the field */
            r = amx_ik_two_bone_run(&e->job.two_bone);
        } else {
            e->job.aim.instance = character->instance;
            r = amx_ik_aim_run(&e->job.aim);
        }
        if (first == AMX_OK)
            first = r;
    }
    if (character->ik_count > 0)
        amx_skeleton_instance_compute(character->instance, root_world);
    return first;
}

amx_result amx_character_advance(amx_character *character, double global_time, const amx_mat34 *root_world)
{
    amx_result r = amx_character_mix(character, global_time, root_world);
    if (r == AMX_ERR_INVALID_ARGUMENT || r == AMX_ERR_NON_FINITE)
        return r;
    amx_result s = amx_character_solve(character, root_world);
    return r != AMX_OK ? r : s;
}

amx_result amx_character_advance_range(amx_character *const *characters, uint32_t begin, uint32_t end,
                                       double global_time, const amx_mat34 *root_world)
{
    if (begin < end && !characters)
        return AMX_ERR_INVALID_ARGUMENT;
    amx_result first = AMX_OK;
    for (uint32_t i = begin; i < end; i++) {
        if (!characters[i])
            continue;
        amx_result r = amx_character_advance(characters[i], global_time, root_world);
        if (first == AMX_OK)
            first = r;
    }
    return first;
}

const amx_mat34 *amx_character_model_matrices(const amx_character *character)
{
    return character ? amx_skeleton_instance_model_matrices(character->instance) : NULL;
}

const amx_mat34 *amx_character_world_matrices(const amx_character *character)
{
    return character ? amx_skeleton_instance_world_matrices(character->instance) : NULL;
}

const amx_mat34 *amx_character_skin_matrices(const amx_character *character)
{
    return character ? amx_skeleton_instance_skin_matrices(character->instance) : NULL;
}

uint32_t amx_character_bone_count(const amx_character *character)
{
    return character ? amx_skeleton_bone_count(amx_skeleton_instance_skeleton(character->instance)) : 0u;
}
