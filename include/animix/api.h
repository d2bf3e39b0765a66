/* animix/api.h - AMX_API marks every function of the public API.
 *
 * The shared library is built with hidden visibility, so that it exports
 * exactly the functions declared with AMX_API in these headers (a test
 * compares `nm -D libanimix.so` with them); the static libraries and their
 * internal amx__ functions are unaffected. */
#ifndef AMX_API_H
#define AMX_API_H

#if defined(_WIN32) && defined(AMX_SHARED_BUILD)
#define AMX_API __declspec(dllexport)
#elif defined(_WIN32) && defined(AMX_SHARED_USE)
#define AMX_API __declspec(dllimport)
#elif defined(__GNUC__) || defined(__clang__)
#define AMX_API __attribute__((visibility("default")))
#else
#define AMX_API
#endif

#endif /* AMX_API_H */
