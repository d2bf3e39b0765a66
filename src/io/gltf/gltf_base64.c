/* Base64 (RFC 4648, standard alphabet) for data: URIs. '=' padding is optional;
 * no whitespace is accepted inside the payload. */
#include "gltf_internal.h"

/* 0..63 for an alphabet character, -1 otherwise. */
static int sextet(unsigned char c)
{
    if (c >= 'A' && c <= 'Z')
        return c - 'A';
    if (c >= 'a' && c <= 'z')
        return c - 'a' + 26;
    if (c >= '0' && c <= '9')
        return c - '0' + 52;
    if (c == '+')
        return 62;
    if (c == '/')
        return 63;
    return -1;
}

/* Characters before the '=' padding (at most two, and only at the end of a
 * multiple of 4). */
static size_t unpadded_length(const char *text, size_t len)
{
    size_t n = len;
    if (len % 4 == 0) {
        for (int k = 0; k < 2 && n > 0 && text[n - 1] == '='; k++)
            n--;
    }
    return n;
}

bool amx__gltf_base64_size(const char *text, size_t len, size_t *out)
{
    size_t n = unpadded_length(text, len);
    if (n % 4 == 1)
        return false;
    *out = n / 4 * 3 + (n % 4 == 0 ? 0 : n % 4 - 1);
    return true;
}

bool amx__gltf_base64_decode(const char *text, size_t len, unsigned char *out)
{
    size_t n = unpadded_length(text, len), o = 0;
    uint32_t acc = 0;
    unsigned bits = 0;
    for (size_t i = 0; i < n; i++) {
        int v = sextet((unsigned char)text[i]);
        if (v < 0)
            return false;
        acc = (acc << 6) | (uint32_t)v;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out[o++] = (unsigned char)(acc >> bits);
            acc &= (1u << bits) - 1u;
        }
    }
    return true;
}
