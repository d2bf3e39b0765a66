/* sampling.h - what sample and mix share: evaluate a mix at the selected
 * times and write the table of the selected channels. */
#ifndef ANIMIX_SAMPLING_H
#define ANIMIX_SAMPLING_H

#include <stddef.h>
#include <stdint.h>

#include "animix/animix.h"
#include "args.h"
#include "rig.h"

/* Keeps the channels of ids[count] whose name matches one of the globs
 * (all when there is none), in place; returns how many remain. */
size_t cli_filter_channels(const amx_animation_set *set, uint32_t *ids, size_t count, const char *const *globs,
                           uint32_t glob_count);

/* Runs the mix over opts' time selection (defaults default_from..default_to)
 * and writes the channels the mix animates that match --channel, in
 * --format csv|json, to -o or stdout. Returns an exit status. */
int cli_write_samples(const char *command, const char *path, const amx_asset *asset, const cli_opts *opts,
                      const cli_mix *mix, double default_from, double default_to);

#endif /* ANIMIX_SAMPLING_H */
