/* Input files: read, detect the format, call the matching reader. */
#include "load.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "animix/compress.h"
#include "animix/load.h"
#include "bake.h"
#include "cli.h"
#include "rig.h"

static bool allow_outside_paths; /* cli_load_allow_outside_paths */

void cli_load_allow_outside_paths(bool allow) { allow_outside_paths = allow; }

/* The file name without its directory and last extension, e.g. "01_01". */
static void stem_of(const char *path, char *out, size_t size)
{
    const char *base = cli_basename(path);
    const char *dot = strrchr(base, '.');
    size_t len = dot && dot != base ? (size_t)(dot - base) : strlen(base);
    if (len >= size)
        len = size - 1;
    memcpy(out, base, len);
    out[len] = '\0';
    if (out[0] == '\0')
        snprintf(out, size, "animation");
}

/* The library's message without a leading "<path>: " or "<file name>: ",
 * since the tool names the file itself. */
const char *cli_without_path(const char *message, const char *path)
{
    const char *names[] = {path, cli_basename(path)};
    for (int i = 0; i < 2; i++) {
        size_t n = strlen(names[i]);
        if (n && strncmp(message, names[i], n) == 0 && message[n] == ':' && message[n + 1] == ' ')
            return message + n + 2;
    }
    return message;
}

int cli_load_asset(const char *path, amx_asset **out, amx_format *format)
{
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return cli_data_error(path, "cannot read: is a directory");
    amx_buffer file = {0};
    amx_error err = {0};
    amx_result r = amx_read_file(path, CLI_MAX_INPUT_SIZE, NULL, &file, &err);
    if (r == AMX_ERR_LIMIT)
        return cli_data_error(path, "file larger than %zu bytes", CLI_MAX_INPUT_SIZE);
    if (r != AMX_OK)
        return cli_data_error(path, "cannot read: %s", cli_without_path(cli_error_text(r, &err), path));
    if (file.size == 0) {
        amx_buffer_free(&file);
        return cli_data_error(path, "empty file");
    }
    amx_format detected = amx_format_detect(file.data, file.size, path);
    amx_load_options options = {0};
    options.path = path;
    options.allow_outside_paths = allow_outside_paths;
    r = amx_asset_load_memory(file.data, file.size, &options, out, &err);
    amx_buffer_free(&file);
    if (r != AMX_OK)
        return cli_data_error(path, "%s", cli_without_path(cli_error_text(r, &err), path));
    if (format)
        *format = detected;
    return CLI_EXIT_OK;
}

amx_result cli_make_asset(amx_animation **anims, uint32_t count, amx_skeleton **skels, const char *const *skel_names,
                             uint32_t skel_count, amx_asset **out, amx_error *err)
{
    amx_animation_set_desc sd = {0};
    sd.animations = anims;
    sd.animation_count = count;
    amx_animation_set *set = NULL;
    amx_result r = amx_animation_set_create(&sd, NULL, &set, err);
    if (r != AMX_OK) {
        for (uint32_t i = 0; i < count; i++)
            amx_animation_free(anims[i]);
        for (uint32_t s = 0; s < skel_count; s++)
            amx_skeleton_free(skels[s]);
        return r;
    }
    amx_asset_desc ad = {set, skels, skel_names, skel_count};
    r = amx_asset_create(&ad, NULL, out, err);
    if (r != AMX_OK) {
        amx_animation_set_free(set);
        for (uint32_t s = 0; s < skel_count; s++)
            amx_skeleton_free(skels[s]);
    }
    return r;
}

bool cli_is_clip_file(const char *path)
{
    char magic[4] = {0};
    FILE *f = fopen(path, "rb");
    size_t n = f ? fread(magic, 1, sizeof magic, f) : 0;
    if (f)
        fclose(f);
    return (n == 4 && memcmp(magic, "AMXC", 4) == 0) || cli_has_suffix(path, ".amxc");
}

/* The clip's frames: every bone's pose at every frame time. */
static int clip_frames(const char *path, const amx_compressed_clip *clip, const amx_skeleton *skel, cli_frames *f)
{
    amx_compressed_stats st;
    amx_compressed_clip_stats(clip, &st);
    uint32_t bones = amx_skeleton_bone_count(skel);
    amx_pose *pose = NULL;
    if (!cli_frames_alloc(f, st.frame_count, bones) || amx_pose_create(bones, skel, NULL, &pose) != AMX_OK)
        return cli_data_error(path, "out of memory");
    for (uint32_t k = 0; k < st.frame_count; k++) {
        f->times[k] = amx_compressed_clip_frame_time(clip, k);
        amx_compressed_clip_sample(clip, f->times[k], NULL, pose);
        for (uint32_t b = 0; b < bones; b++)
            cli_frames_set(f, k, b, pose->translations[b], pose->rotations[b], pose->scales[b]);
    }
    f->count = st.frame_count;
    amx_pose_free(pose);
    return CLI_EXIT_OK;
}

/* The skeleton of rig (named `name`, else the first that fits) the clip loads on: *clip and *index. */
static int clip_on_rig(const char *path, const amx_buffer *bytes, const char *rig_path, const amx_asset *rig,
                       const char *name, amx_compressed_clip **clip, uint32_t *index)
{
    amx_error err = {0};
    amx_result r = AMX_ERR_NOT_FOUND;
    if (amx_asset_skeleton_count(rig) == 0)
        return cli_data_error(rig_path, "the file has no skeleton to decode the clip on");
    for (uint32_t s = 0; s < amx_asset_skeleton_count(rig) && r != AMX_OK; s++) {
        if (name && strcmp(amx_asset_skeleton_name(rig, s), name) != 0)
            continue;
        r = amx_compressed_clip_load(bytes->data, bytes->size, amx_asset_skeleton(rig, s), NULL, clip, &err);
        *index = s;
    }
    if (r == AMX_OK)
        return CLI_EXIT_OK;
    if (name && r == AMX_ERR_NOT_FOUND)
        return cli_data_error(rig_path, "skeleton '%s' not found", name);
    if (name || r != AMX_ERR_INVALID_DATA)
        return cli_data_error(path, "%s", cli_without_path(cli_error_text(r, &err), path));
    return cli_data_error(path, "no skeleton of %s is the one the clip was compressed for (bone names and parents)",
                          rig_path);
}

int cli_load_clip(const char *path, const char *rig_path, const char *skeleton, amx_asset **out)
{
    amx_buffer bytes = {0};
    amx_error err = {0};
    amx_asset *rig = NULL;
    amx_compressed_clip *clip = NULL;
    uint32_t index = 0;
    char stem[256];
    cli_frames f = {0};
    amx_result r = amx_read_file(path, CLI_MAX_INPUT_SIZE, NULL, &bytes, &err);
    int status = r == AMX_OK ? CLI_EXIT_OK
                             : cli_data_error(path, "cannot read: %s", cli_without_path(cli_error_text(r, &err), path));
    if (status == CLI_EXIT_OK)
        status = cli_load_asset(rig_path, &rig, NULL);
    if (status == CLI_EXIT_OK)
        status = clip_on_rig(path, &bytes, rig_path, rig, skeleton, &clip, &index);
    if (status == CLI_EXIT_OK)
        status = clip_frames(path, clip, amx_asset_skeleton(rig, index), &f);
    stem_of(path, stem, sizeof stem);
    if (status == CLI_EXIT_OK)
        status = cli_frames_asset(path, &f, amx_asset_skeleton(rig, index), amx_asset_skeleton_name(rig, index), stem,
                                  out);
    cli_frames_free(&f);
    amx_compressed_clip_free(clip);
    amx_asset_free(rig);
    amx_buffer_free(&bytes);
    return status;
}
