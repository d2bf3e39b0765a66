/* animix/result.h - result codes and error details.
 *
 * Every fallible function returns an amx_result: AMX_OK (0) on success, a
 * negative code on failure. Codes are pinned: new ones are appended, none is
 * ever renumbered. amx_result_str() names each one.
 *
 * Functions that validate data from a file or a user also take an optional
 * amx_error (may be NULL) that receives the code and a message naming the
 * problem, e.g. "track 'Hips.pos': key times not strictly increasing at key 17".
 * There is no global "last error". Thread-safe; no allocation. */
#ifndef AMX_RESULT_H
#define AMX_RESULT_H

#include "api.h"

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, value, description) */
#define AMX_RESULT_LIST(X)                                                              \
    X(AMX_OK, 0, "success")                                                             \
    X(AMX_ERR_INVALID_ARGUMENT, -1, "invalid argument")                                 \
    X(AMX_ERR_OUT_OF_MEMORY, -2, "out of memory")                                       \
    X(AMX_ERR_TYPE_MISMATCH, -3, "value types differ")                                  \
    X(AMX_ERR_NOT_FOUND, -4, "name or id not found")                                    \
    X(AMX_ERR_DUPLICATE_NAME, -5, "duplicate name")                                     \
    X(AMX_ERR_NON_FINITE, -6, "NaN or infinite number")                                 \
    X(AMX_ERR_KEYS_NOT_INCREASING, -7, "key times not strictly increasing")             \
    X(AMX_ERR_NO_KEYS, -8, "track has no keys")                                         \
    X(AMX_ERR_INVALID_RANGE, -9, "range end before range begin")                        \
    X(AMX_ERR_VALUE_RANGE, -10, "value outside its allowed range")                      \
    X(AMX_ERR_UNSUPPORTED, -11, "unsupported combination")                              \
    X(AMX_ERR_INDEX_RANGE, -12, "index out of range")                                   \
    X(AMX_ERR_LIMIT, -13, "count exceeds a limit")                                      \
    X(AMX_ERR_NO_ANIMATION_SET, -14, "mixer has no animation set")                      \
    X(AMX_ERR_INVALID_WEIGHT, -15, "invalid weight")                                    \
    X(AMX_ERR_EMPTY_SLOT, -16, "slot has no animation")                                 \
    X(AMX_ERR_CYCLE, -17, "hierarchy has a cycle")                                      \
    X(AMX_ERR_PARENT_ORDER, -18, "parent does not precede its child")                   \
    X(AMX_ERR_IO, -19, "input/output error")                                            \
    X(AMX_ERR_TRUNCATED, -20, "data truncated")                                         \
    X(AMX_ERR_BAD_MAGIC, -21, "not a file of this format")                              \
    X(AMX_ERR_BAD_VERSION, -22, "unsupported format version")                           \
    X(AMX_ERR_CHECKSUM, -23, "checksum mismatch")                                       \
    X(AMX_ERR_PARSE, -24, "syntax error")                                               \
    X(AMX_ERR_INVALID_DATA, -25, "data violates the format")

typedef enum amx_result {
#define AMX_RESULT_ENUM_(name, value, text) name = value,
    AMX_RESULT_LIST(AMX_RESULT_ENUM_)
#undef AMX_RESULT_ENUM_
    AMX_RESULT_MIN_ = -25 /* lowest code in use; not a result */
} amx_result;

/* Static, non-empty text for a code ("unknown result" for values not in the list). */
AMX_API const char *amx_result_str(amx_result r);

/* The identifier of a code, e.g. "AMX_ERR_NOT_FOUND" (static storage). */
AMX_API const char *amx_result_name(amx_result r);

#define AMX_ERROR_MESSAGE_SIZE 256

/* Details of a failure. Filled only when a function fails; left as it was on success. */
typedef struct amx_error {
    amx_result code;
    char message[AMX_ERROR_MESSAGE_SIZE]; /* NUL-terminated, names the object and the problem */
} amx_error;

#ifdef __cplusplus
}
#endif

#endif /* AMX_RESULT_H */
