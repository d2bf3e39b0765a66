/* animix/weight_template.h - skeleton weight templates.
 *
 * A template is a list of (channel name, weight) pairs, e.g. "upper body":
 * ("Spine.rotquat", 1), ("Spine.pos", 1), ("LeftUpLeg.rotquat", 0), ...
 * Applied to a mixer slot it sets that slot's per-channel weights: w for each
 * listed channel (1 - w when inverted) and 1 for every other channel.
 * Weights lie in [0, 1]. Immutable; share it freely across threads.
 *
 * Ownership: the caller owns a created template until it is given to an
 * animation set (which then owns it) or freed. */
#ifndef AMX_WEIGHT_TEMPLATE_H
#define AMX_WEIGHT_TEMPLATE_H

#include "api.h"

#include <stdint.h>

#include "alloc.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct amx_weight_template amx_weight_template;

typedef struct amx_weight_template_desc {
    const char *name;                 /* copied; non-empty */
    const char *const *channel_names; /* [count], copied, unique, non-empty */
    const float *weights;             /* [count], finite, in [0, 1] */
    uint32_t count;
} amx_weight_template_desc;

/* AMX_ERR_INVALID_ARGUMENT (missing name or arrays), AMX_ERR_DUPLICATE_NAME,
 * AMX_ERR_INVALID_WEIGHT (NaN, infinite or outside [0, 1]); *out untouched on failure. */
AMX_API amx_result amx_weight_template_create(const amx_weight_template_desc *desc, const amx_allocator *allocator,
                                              amx_weight_template **out, amx_error *err);
AMX_API void amx_weight_template_free(amx_weight_template *tpl);

AMX_API const char *amx_weight_template_name(const amx_weight_template *tpl);
AMX_API uint32_t amx_weight_template_count(const amx_weight_template *tpl);
/* Entries sorted by channel name; index < count. */
AMX_API const char *amx_weight_template_channel(const amx_weight_template *tpl, uint32_t index);
AMX_API float amx_weight_template_weight(const amx_weight_template *tpl, uint32_t index);

#ifdef __cplusplus
}
#endif

#endif /* AMX_WEIGHT_TEMPLATE_H */
