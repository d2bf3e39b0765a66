/* Touch-flag bits of animatables, inline for the per-frame writers (the
 * mixer's bone path, skeleton instances). Not installed.
 *
 * Flag bits: 0 = owner, 1 + i = value i, 1 + value_count + c = child bit c. */
#ifndef AMX_ANIMATABLE_INTERNAL_H
#define AMX_ANIMATABLE_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "animix/animatable.h"

#define AMX__OWNER_BIT 0u

static inline void amx__bit_set(uint32_t *flags, uint32_t bit) { flags[bit / 32u] |= 1u << (bit % 32u); }

static inline bool amx__bit_test(const uint32_t *flags, uint32_t bit) { return (flags[bit / 32u] >> (bit % 32u)) & 1u; }

static inline uint32_t amx__value_bit(uint32_t value_index) { return 1u + value_index; }

static inline uint32_t amx__child_bit(const amx_animatable *a, uint32_t child) { return 1u + a->value_count + child; }

/* amx_animatable_touch for a valid value index: the value and owner bits,
 * then the walk up only when the parent does not know yet. */
static inline void amx__animatable_touch(amx_animatable *a, uint32_t value_index)
{
    amx__bit_set(a->flags, amx__value_bit(value_index));
    amx__bit_set(a->flags, AMX__OWNER_BIT);
    const amx_animatable *p = a->parent;
    if (p && !amx__bit_test(p->flags, amx__child_bit(p, a->parent_child_bit)))
        amx_animatable_touch(a, value_index);
}

/* amx_animatable_is_child_touched for a valid child bit. */
static inline bool amx__animatable_child_touched(const amx_animatable *a, uint32_t child)
{
    return amx__bit_test(a->flags, amx__child_bit(a, child));
}

#endif /* AMX_ANIMATABLE_INTERNAL_H */
