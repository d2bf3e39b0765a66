/* Outside program built against an installed animix: checks that the headers,
 * the libraries and the version agree. */
#include <animix/animix.h>
#include <stdio.h>

int main(void)
{
    float times[2] = {0.0f, 1.0f}, values[2] = {0.0f, 10.0f};
    amx_track_desc desc = {0};
    desc.kind = AMX_TRACK_KIND_LINEAR;
    desc.type = AMX_TYPE_FLOAT;
    desc.key_count = 2;
    desc.times = times;
    desc.values.f = values;
    amx_track *track = NULL;
    amx_value v;
    if (amx_version() != AMX_VERSION_NUMBER || amx_track_create(&desc, NULL, &track, NULL) != AMX_OK ||
        amx_track_eval(track, 0.25f, NULL, &v) != AMX_OK || v.as.f != 2.5f) {
        fprintf(stderr, "installed animix does not work\n");
        return 1;
    }
    amx_track_free(track);
    printf("animix %s installed and working\n", amx_version_string());
    return 0;
}
