/* URI classification and decoding for buffer URIs. A URI is a data: URI, a
 * relative path (resolved by the caller), an absolute path, or another scheme
 * (RFC 3986: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":"). */
#include <string.h>

#include "gltf_internal.h"

static bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

static bool is_scheme_char(char c)
{
    return is_alpha(c) || (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.';
}

/* Length of the scheme before ':' or 0 when the URI has none. */
static size_t scheme_length(const char *uri)
{
    if (!is_alpha(uri[0]))
        return 0;
    size_t n = 1;
    while (is_scheme_char(uri[n]))
        n++;
    return uri[n] == ':' ? n : 0;
}

static bool ascii_iequal(const char *a, const char *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z')
            x = (char)(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z')
            y = (char)(y - 'A' + 'a');
        if (x != y)
            return false;
    }
    return true;
}

amx_gltf_uri_kind amx__gltf_uri_kind(const char *uri)
{
    size_t scheme = scheme_length(uri);
    if (scheme == 4 && ascii_iequal(uri, "data", 4))
        return AMX_GLTF_URI_DATA;
    if (scheme > 0)
        return AMX_GLTF_URI_SCHEME;
    if (uri[0] == '/' || uri[0] == '\\')
        return AMX_GLTF_URI_ABSOLUTE;
    return AMX_GLTF_URI_RELATIVE;
}

bool amx__gltf_data_uri_payload(const char *uri, const char **payload, size_t *len)
{
    const char *comma = strchr(uri, ',');
    if (!comma || (size_t)(comma - uri) < 7 + 5)
        return false;
    /* The media type parameters end with ";base64" right before the comma. */
    if (!ascii_iequal(comma - 7, ";base64", 7))
        return false;
    *payload = comma + 1;
    *len = strlen(comma + 1);
    return true;
}

bool amx__gltf_percent_decode(const char *uri, char *out)
{
    size_t o = 0;
    for (size_t i = 0; uri[i]; i++) {
        if (uri[i] != '%') {
            out[o++] = uri[i];
            continue;
        }
        int hi = amx__hex_digit((unsigned char)uri[i + 1]);
        int lo = hi < 0 ? -1 : amx__hex_digit((unsigned char)uri[i + 2]);
        if (hi < 0 || lo < 0 || (hi == 0 && lo == 0))
            return false;
        out[o++] = (char)(hi * 16 + lo);
        i += 2;
    }
    out[o] = 0;
    return true;
}

bool amx__gltf_normalize_relative(const char *path, char *out)
{
    size_t o = 0;
    const char *p = path;
    while (*p) {
        const char *end = strchr(p, '/');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (len == 2 && p[0] == '.' && p[1] == '.') {
            if (o == 0)
                return false; /* climbs above the folder */
            while (o > 0 && out[o - 1] != '/')
                o--;
            if (o > 0)
                o--; /* the separator before the removed segment */
        } else if (len > 0 && !(len == 1 && p[0] == '.')) {
            if (o > 0)
                out[o++] = '/';
            memmove(out + o, p, len); /* out may be path itself */
            o += len;
        }
        p += len + (end ? 1 : 0);
    }
    out[o] = 0;
    return true;
}
