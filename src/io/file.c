/* Files: bounded reading of regular files, atomic writing, owned buffers. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#define AMX_HAVE_POSIX_FILES 1
#endif
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "animix/asset.h"
#include "internal.h"
#include "io/file_internal.h"

void amx_buffer_free(amx_buffer *buffer)
{
    if (!buffer || !buffer->data)
        return;
    amx_allocator a = buffer->allocator;
    amx__free(&a, buffer->data, buffer->capacity);
    buffer->data = NULL;
    buffer->size = 0;
    buffer->capacity = 0;
}

char *amx__path_directory(const amx_allocator *a, const char *path, size_t *size)
{
    const char *slash = strrchr(path, '/');
    size_t len = !slash ? 0 : slash == path ? 1 : (size_t)(slash - path);
    *size = len ? len + 1 : 2;
    char *dir = (char *)amx__alloc(a, *size, 1);
    if (!dir)
        return NULL;
    if (len)
        memcpy(dir, path, len);
    else
        dir[len++] = '.';
    dir[len] = 0;
    return dir;
}

void amx__path_stem(const char *path, const char **stem, size_t *len)
{
    const char *base = path;
    for (const char *p = path; *p; p++)
        if (*p == '/' || *p == '\\')
            base = p + 1;
    const char *dot = strrchr(base, '.');
    *stem = base;
    *len = dot && dot != base ? (size_t)(dot - base) : strlen(base);
}

/* The bytes to read of a file of file_size bytes, checked against max_size. */
static amx_result read_size(const char *path, unsigned long long file_size, size_t length, size_t max_size,
                            size_t *out, amx_error *err)
{
    unsigned long long want = length < file_size ? length : file_size;
    if ((max_size && want > max_size) || want >= (unsigned long long)AMX__FILE_WHOLE)
        return amx__fail(err, AMX_ERR_LIMIT, "%s: %llu bytes, more than the limit of %zu", path, want,
                         max_size ? max_size : AMX__FILE_WHOLE - 1);
    *out = (size_t)want;
    return AMX_OK;
}

/* Hands data (size bytes of content, one NUL after them) over to out. */
static void buffer_take(amx_buffer *out, void *data, size_t size, const amx_allocator *a)
{
    ((unsigned char *)data)[size] = 0;
    out->data = data;
    out->size = size;
    out->capacity = size + 1;
    out->allocator = *a;
}

/* An open file: the platform's handle behind three calls. */
#ifdef AMX_HAVE_POSIX_FILES
typedef int file_handle;
#define FILE_NONE (-1)

/* Opens without blocking (a FIFO must not hang the open); the file must be
 * regular: its size in *size. */
static amx_result file_open(const char *path, file_handle *h, unsigned long long *size, amx_error *err)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return amx__fail(err, AMX_ERR_IO, "%s: %s", path, strerror(errno));
    struct stat st;
    amx_result r = AMX_OK;
    if (fstat(fd, &st) != 0)
        r = amx__fail(err, AMX_ERR_IO, "%s: %s", path, strerror(errno));
    else if (S_ISDIR(st.st_mode))
        r = amx__fail(err, AMX_ERR_IO, "%s: is a directory", path);
    else if (!S_ISREG(st.st_mode))
        r = amx__fail(err, AMX_ERR_IO, "%s: not a regular file (a device, FIFO or socket)", path);
    if (r != AMX_OK) {
        (void)close(fd);
        return r;
    }
    *h = fd;
    *size = (unsigned long long)st.st_size;
    return AMX_OK;
}

/* Reads exactly size bytes (retrying interrupted and short reads). */
static amx_result file_read(const char *path, file_handle h, unsigned char *dst, size_t size, amx_error *err)
{
    size_t done = 0;
    while (done < size) {
        ssize_t n = read(h, dst + done, size - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            return amx__fail(err, AMX_ERR_IO, "%s: read error: %s", path, strerror(errno));
        if (n == 0)
            return amx__fail(err, AMX_ERR_IO, "%s: the file shrank while it was read", path);
        done += (size_t)n;
    }
    return AMX_OK;
}

static void file_close(file_handle h) { (void)close(h); }
#else
/* The C library's files only: a FIFO or a device cannot be told apart. */
typedef FILE *file_handle;
#define FILE_NONE NULL

static amx_result file_open(const char *path, file_handle *h, unsigned long long *size, amx_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return amx__fail(err, AMX_ERR_IO, "%s: %s", path, strerror(errno));
    long end = -1;
    if (fseek(f, 0, SEEK_END) != 0 || (end = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return amx__fail(err, AMX_ERR_IO, "%s: cannot determine the size: %s", path, strerror(errno));
    }
    *h = f;
    *size = (unsigned long long)end;
    return AMX_OK;
}

static amx_result file_read(const char *path, file_handle h, unsigned char *dst, size_t size, amx_error *err)
{
    return size == 0 || fread(dst, 1, size, h) == size ? AMX_OK
                                                       : amx__fail(err, AMX_ERR_IO, "%s: read error", path);
}

static void file_close(file_handle h) { fclose(h); }
#endif

amx_result amx__read_file_part(const char *path, size_t length, size_t max_size, const amx_allocator *allocator,
                               amx_buffer *out, amx_error *err)
{
    amx_allocator a;
    if (!amx__allocator_resolve(allocator, &a))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "%s: allocator needs both alloc and free", path);
    file_handle h = FILE_NONE;
    unsigned long long file_size = 0;
    amx_result r = file_open(path, &h, &file_size, err);
    if (r != AMX_OK)
        return r;
    size_t size = 0;
    r = read_size(path, file_size, length, max_size, &size, err);
    void *data = r == AMX_OK ? amx__alloc(&a, size + 1, 16) : NULL;
    if (r == AMX_OK && !data)
        r = amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory (%zu bytes)", path, size);
    if (r == AMX_OK)
        r = file_read(path, h, (unsigned char *)data, size, err);
    file_close(h);
    if (r != AMX_OK) {
        amx__free(&a, data, size + 1);
        return r;
    }
    buffer_take(out, data, size, &a);
    return AMX_OK;
}

amx_result amx_read_file(const char *path, size_t max_size, const amx_allocator *allocator, amx_buffer *out,
                         amx_error *err)
{
    return amx__read_file_part(path, AMX__FILE_WHOLE, max_size, allocator, out, err);
}
/* Writes data to an open file and closes it: false with errno's reason on failure. */
static bool write_and_close(FILE *f, const void *data, size_t size, int *reason)
{
    bool ok = size == 0 || fwrite(data, 1, size, f) == size;
    *reason = ok ? 0 : errno;
    if (fclose(f) != 0 && ok) {
        ok = false;
        *reason = errno;
    }
    return ok;
}

amx_result amx_write_file(const char *path, const void *data, size_t size, amx_error *err)
{
    static const char suffix[] = ".partial";
    if (!path || (!data && size > 0))
        return amx__fail(err, AMX_ERR_INVALID_ARGUMENT, "write: NULL path or data");
    amx_allocator a;
    (void)amx__allocator_resolve(NULL, &a);
    size_t length = strlen(path), bytes = length + sizeof suffix;
    char *partial = (char *)amx__alloc(&a, bytes, 1);
    if (!partial)
        return amx__fail(err, AMX_ERR_OUT_OF_MEMORY, "%s: out of memory", path);
    memcpy(partial, path, length);
    memcpy(partial + length, suffix, sizeof suffix);
    amx_result r = AMX_OK;
    int reason = 0;
    FILE *f = fopen(partial, "wb");
    if (!f)
        r = amx__fail(err, AMX_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
    else if (!write_and_close(f, data, size, &reason))
        r = amx__fail(err, AMX_ERR_IO, "%s: cannot write: %s", path, strerror(reason ? reason : EIO));
    else if (rename(partial, path) != 0)
        r = amx__fail(err, AMX_ERR_IO, "%s: cannot replace: %s", path, strerror(errno));
    if (r != AMX_OK && f)
        (void)remove(partial);
    amx__free(&a, partial, bytes);
    return r;
}
