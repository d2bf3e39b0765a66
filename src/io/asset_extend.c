/* amx_asset_add_animations: a new asset = a deep copy of another one plus
 * copies of animations made at run time (additive, retargeted, ...). Assets
 * and sets are immutable, so "adding" builds new objects and only reads its
 * inputs. */
#include <string.h>

#include "animix/asset.h"
#include "internal.h"

/* Everything built so far, freed together on failure. */
typedef struct extension {
    amx_allocator alloc;
    amx_animation **anims;     /* [anim_count]: copies of the base's, then of the extra ones */
    amx_weight_template **templates;
    amx_skeleton **skeletons;
    const char **skeleton_names;
    uint32_t anim_count, template_count, skeleton_count;
    size_t anims_size, templates_size, skeletons_size, names_size;
} extension;

static amx_result copy_template(const amx_weight_template *src, const amx_allocator *alloc, amx_weight_template **out,
                                amx_error *err)
{
    uint32_t n = amx_weight_template_count(src);
    size_t names_size = (size_t)(n ? n : 1) * sizeof(char *), weights_size = (size_t)(n ? n : 1) * sizeof(float);
    const char **names = amx__alloc(alloc, names_size, _Alignof(char *));
    float *weights = amx__alloc(alloc, weights_size, _Alignof(float));
    amx_result r = names && weights ? AMX_OK : amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "asset: out of memory");
    for (uint32_t i = 0; i < n && r == AMX_OK; i++) {
        names[i] = amx_weight_template_channel(src, i);
        weights[i] = amx_weight_template_weight(src, i);
    }
    amx_weight_template_desc d = {amx_weight_template_name(src), names, weights, n};
    if (r == AMX_OK)
        r = amx_weight_template_create(&d, alloc, out, err);
    amx__free(alloc, (void *)names, names_size);
    amx__free(alloc, weights, weights_size);
    return r;
}

static amx_result copy_skeleton(const amx_skeleton *src, const amx_allocator *alloc, amx_skeleton **out, amx_error *err)
{
    uint32_t n = amx_skeleton_bone_count(src);
    size_t size = (size_t)n * sizeof(amx_bone_desc);
    amx_bone_desc *bones = amx__alloc(alloc, size, _Alignof(amx_bone_desc));
    if (!bones)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "asset: out of memory");
    for (uint32_t i = 0; i < n; i++)
        amx_skeleton_bone(src, i, &bones[i]);
    amx_result r = amx_skeleton_create(bones, n, alloc, out, err);
    amx__free(alloc, bones, size);
    return r;
}

static bool allocate_arrays(extension *x)
{
    x->anims_size = (size_t)(x->anim_count ? x->anim_count : 1) * sizeof(amx_animation *);
    x->templates_size = (size_t)(x->template_count ? x->template_count : 1) * sizeof(amx_weight_template *);
    x->skeletons_size = (size_t)(x->skeleton_count ? x->skeleton_count : 1) * sizeof(amx_skeleton *);
    x->names_size = (size_t)(x->skeleton_count ? x->skeleton_count : 1) * sizeof(char *);
    x->anims = amx__alloc(&x->alloc, x->anims_size, _Alignof(void *));
    x->templates = amx__alloc(&x->alloc, x->templates_size, _Alignof(void *));
    x->skeletons = amx__alloc(&x->alloc, x->skeletons_size, _Alignof(void *));
    x->skeleton_names = amx__alloc(&x->alloc, x->names_size, _Alignof(void *));
    if (x->anims)
        memset(x->anims, 0, x->anims_size);
    if (x->templates)
        memset(x->templates, 0, x->templates_size);
    if (x->skeletons)
        memset(x->skeletons, 0, x->skeletons_size);
    return x->anims && x->templates && x->skeletons && x->skeleton_names;
}

static void free_arrays(extension *x)
{
    amx__free(&x->alloc, x->anims, x->anims_size);
    amx__free(&x->alloc, x->templates, x->templates_size);
    amx__free(&x->alloc, x->skeletons, x->skeletons_size);
    amx__free(&x->alloc, (void *)x->skeleton_names, x->names_size);
}

/* Every object not yet owned by a set or an asset. */
static void free_objects(extension *x, bool set_owns_animations)
{
    for (uint32_t i = 0; i < x->anim_count && !set_owns_animations; i++)
        amx_animation_free(x->anims[i]);
    for (uint32_t i = 0; i < x->template_count && !set_owns_animations; i++)
        amx_weight_template_free(x->templates[i]);
    for (uint32_t i = 0; i < x->skeleton_count; i++)
        amx_skeleton_free(x->skeletons[i]);
}

static amx_result copy_objects(extension *x, const amx_asset *base, const amx_animation *const *extra, amx_error *err)
{
    const amx_animation_set *set = amx_asset_animation_set(base);
    uint32_t base_count = amx_animation_set_animation_count(set);
    amx_result r = AMX_OK;
    for (uint32_t i = 0; i < x->anim_count && r == AMX_OK; i++) {
        const amx_animation *src = i < base_count ? amx_animation_set_animation(set, i) : extra[i - base_count];
        r = amx_animation_copy(src, NULL, &x->alloc, &x->anims[i], err);
    }
    for (uint32_t i = 0; i < x->template_count && r == AMX_OK; i++)
        r = copy_template(amx_animation_set_template(set, i), &x->alloc, &x->templates[i], err);
    for (uint32_t i = 0; i < x->skeleton_count && r == AMX_OK; i++) {
        x->skeleton_names[i] = amx_asset_skeleton_name(base, i);
        r = copy_skeleton(amx_asset_skeleton(base, i), &x->alloc, &x->skeletons[i], err);
    }
    return r;
}

/* Set, then asset: on success they own every object; on failure nothing is left. */
static amx_result assemble(extension *x, amx_asset **out, amx_error *err)
{
    amx_animation_set *set = NULL;
    amx_animation_set_desc sd = {x->anims, x->anim_count, x->templates, x->template_count};
    amx_result r = amx_animation_set_create(&sd, &x->alloc, &set, err);
    if (r != AMX_OK) {
        free_objects(x, false);
        return r;
    }
    amx_asset_desc ad = {set, x->skeletons, x->skeleton_names, x->skeleton_count};
    r = amx_asset_create(&ad, &x->alloc, out, err);
    if (r != AMX_OK) {
        amx_animation_set_free(set);
        free_objects(x, true);
    }
    return r;
}

amx_result amx_asset_add_animations(const amx_asset *base, const amx_animation *const *extra, uint32_t extra_count,
                                    const amx_allocator *allocator, amx_asset **out, amx_error *err)
{
    extension x;
    memset(&x, 0, sizeof x);
    if (!base || !out || (extra_count && !extra))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_asset_add_animations: NULL base, out or extra");
    if (!amx__allocator_resolve(allocator, &x.alloc))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "asset: allocator needs both alloc and free");
    for (uint32_t i = 0; i < extra_count; i++)
        if (!extra[i])
            return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "amx_asset_add_animations: extra animation %u is NULL", i);
    const amx_animation_set *set = amx_asset_animation_set(base);
    uint32_t base_count = amx_animation_set_animation_count(set);
    if (extra_count > UINT32_MAX - base_count)
        return amx__fail(err, AMX_ERR_LIMIT, "asset: too many animations");
    x.anim_count = base_count + extra_count;
    x.template_count = amx_animation_set_template_count(set);
    x.skeleton_count = amx_asset_skeleton_count(base);
    amx_result r = allocate_arrays(&x) ? AMX_OK : amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "asset: out of memory");
    if (r == AMX_OK) {
        r = copy_objects(&x, base, extra, err);
        if (r == AMX_OK)
            r = assemble(&x, out, err);
        else
            free_objects(&x, false);
    }
    free_arrays(&x);
    return r;
}
