/* Bounded file reading shared by the loaders (amx_read_file is its public
 * whole-file form). Not installed. */
#ifndef AMX_FILE_INTERNAL_H
#define AMX_FILE_INTERNAL_H

#include <stddef.h>

#include "animix/asset.h"

/* Reads the first min(length, file size) bytes of the regular file at path
 * (length AMX__FILE_WHOLE: all of it) into *out, followed by one NUL byte not
 * counted in out->size. The file is opened without blocking and must be a
 * regular file: a directory, FIFO, socket or device is refused (AMX_ERR_IO)
 * before a byte is read, so a FIFO cannot hang the reader and /dev/zero
 * cannot be read without bound. AMX_ERR_LIMIT when the bytes to read exceed
 * max_size (0: no limit); AMX_ERR_IO with the path and the system's reason;
 * AMX_ERR_OUT_OF_MEMORY. *out is untouched on failure. */
#define AMX__FILE_WHOLE ((size_t)-1)
amx_result amx__read_file_part(const char *path, size_t length, size_t max_size, const amx_allocator *allocator,
                               amx_buffer *out, amx_error *err);

/* The directory part of path ("." when there is none, "/" for a file in
 * the root), allocated with a (*size bytes); NULL when out of memory. */
char *amx__path_directory(const amx_allocator *a, const char *path, size_t *size);
/* The file name without directories ('/' or '\\') and without its last
 * extension ("a/b/01_01.bvh" -> "01_01"); a leading dot is not an extension. */
void amx__path_stem(const char *path, const char **stem, size_t *len);

#endif /* AMX_FILE_INTERNAL_H */
