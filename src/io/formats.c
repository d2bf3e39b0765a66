/* Identification of file formats by content and by file name (core: no
 * dependency), used by animix_io's readers and the tools. */
#include <string.h>

#include "animix/formats.h"

static bool has_suffix(const char *path, const char *suffix)
{
    size_t n = strlen(path), m = strlen(suffix);
    if (m > n)
        return false;
    for (size_t i = 0; i < m; i++) {
        char c = path[n - m + i];
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if (c != suffix[i])
            return false;
    }
    return true;
}

static amx_format format_from_name(const char *path)
{
    static const struct {
        const char *suffix;
        amx_format format;
    } table[] = {{".amx", AMX_FORMAT_BINARY}, {".json", AMX_FORMAT_JSON}, {".gltf", AMX_FORMAT_GLTF},
                 {".glb", AMX_FORMAT_GLB},    {".bvh", AMX_FORMAT_BVH}};
    for (size_t i = 0; path && i < sizeof table / sizeof table[0]; i++)
        if (has_suffix(path, table[i].suffix))
            return table[i].format;
    return AMX_FORMAT_UNKNOWN;
}

/* First non-blank byte of a text, or 0. */
static unsigned char first_text_byte(const unsigned char *p, size_t size)
{
    for (size_t i = 0; i < size; i++)
        if (p[i] != ' ' && p[i] != '\t' && p[i] != '\r' && p[i] != '\n')
            return p[i];
    return 0;
}

amx_format amx_format_detect(const void *data, size_t size, const char *path)
{
    const unsigned char *p = (const unsigned char *)data;
    if (p && size >= 4 && memcmp(p, "AMX\0", 4) == 0)
        return AMX_FORMAT_BINARY;
    if (p && size >= 4 && memcmp(p, "glTF", 4) == 0)
        return AMX_FORMAT_GLB;
    if (p && size >= 9 && memcmp(p, "HIERARCHY", 9) == 0)
        return AMX_FORMAT_BVH;
    amx_format by_name = format_from_name(path);
    if (by_name != AMX_FORMAT_UNKNOWN)
        return by_name;
    if (p && first_text_byte(p, size) == '{') /* a JSON document without a telling name */
        return AMX_FORMAT_JSON;
    return AMX_FORMAT_UNKNOWN;
}

const char *amx_format_name(amx_format format)
{
    switch (format) {
    case AMX_FORMAT_BINARY:
        return "amx";
    case AMX_FORMAT_JSON:
        return "json";
    case AMX_FORMAT_GLTF:
        return "gltf";
    case AMX_FORMAT_GLB:
        return "glb";
    case AMX_FORMAT_BVH:
        return "bvh";
    case AMX_FORMAT_ASSIMP:
        return "assimp";
    case AMX_FORMAT_UNKNOWN:
    case AMX_FORMAT_COUNT:
        break;
    }
    return "unknown";
}
