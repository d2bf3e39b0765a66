/* Internals of the JSON format shared by its writer and reader (the schema is
 * docs/format-json.md). Not installed. */
#ifndef AMX_JSON_INTERNAL_H
#define AMX_JSON_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "animix/json_format.h"
#include "internal.h"

/* ---- numbers (json_number.c) ---- */

/* Room for any number the writer prints, with its NUL. */
#define AMX__JSON_NUMBER_SIZE 32

/* The float a parsed JSON number d stands for (rounded to nearest); false when
 * d is NaN or beyond the float range. */
bool amx__json_float_of(double d, float *out);
/* The shortest "%.<p>g" (p = 1..9) of the finite f that reads back as f both
 * through strtof and through strtod + amx__json_float_of (cJSON's path), into
 * buf; returns its length. */
size_t amx__json_format_float(float f, char buf[AMX__JSON_NUMBER_SIZE]);

/* ---- reading (json_read*.c) ---- */

/* State of one load: the allocator of every object, the error, and the JSON
 * path of the value being read ("animations[2].tracks['Hips.pos']"). */
typedef struct amx__json_reader {
    amx_allocator alloc;
    amx_error *err;
    char path[200];
    size_t path_len;
} amx__json_reader;

/* Appends to the path (printf-like); returns the previous length for path_pop. */
size_t amx__json_path_push(amx__json_reader *jr, const char *fmt, ...) AMX_PRINTF_LIKE(2, 3);
void amx__json_path_pop(amx__json_reader *jr, size_t len);
/* Fails with code and a message prefixed with the path. */
amx_result amx__json_fail(amx__json_reader *jr, amx_result code, const char *fmt, ...) AMX_PRINTF_LIKE(3, 4);
/* Prefixes the message a create function left in inner with the path. */
/* Passes a builder's error on with the path (INVALID_ARGUMENT becomes INVALID_DATA). */
amx_result amx__json_rethrow(amx__json_reader *jr, amx_result code, const amx_error *inner);

/* Fields of an object: AMX_ERR_INVALID_DATA for a non-object, a field not in
 * names[count] or one given twice. */
amx_result amx__json_check_object(amx__json_reader *jr, const cJSON *obj, const char *const *names, size_t count);
/* The field of an object, or NULL. */
const cJSON *amx__json_field(const cJSON *obj, const char *name);

/* Typed values of item (path already naming it); AMX_ERR_INVALID_DATA otherwise. */
amx_result amx__json_float(amx__json_reader *jr, const cJSON *item, float *out);
/* An array of exactly count numbers (count 1 also accepts a bare number). */
amx_result amx__json_floats(amx__json_reader *jr, const cJSON *item, float *out, size_t count);
amx_result amx__json_int(amx__json_reader *jr, const cJSON *item, double lo, double hi, int32_t *out);
amx_result amx__json_bool(amx__json_reader *jr, const cJSON *item, bool *out);
amx_result amx__json_string(amx__json_reader *jr, const cJSON *item, const char **out);
/* The field `name` of obj read with one of the above, path extended with
 * ".name" while reading; required fields missing give AMX_ERR_INVALID_DATA. */
amx_result amx__json_field_float(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                 float *out);
amx_result amx__json_field_floats(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                  float *out, size_t count);
amx_result amx__json_field_bool(amx__json_reader *jr, const cJSON *obj, const char *name, bool *out);
amx_result amx__json_field_string(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                  const char **out);
/* An array (object false) or object field and its item count (absent: NULL
 * and 0); AMX_ERR_INVALID_DATA for another type. */
amx_result amx__json_field_list(amx__json_reader *jr, const cJSON *obj, const char *name, bool required,
                                bool object, const cJSON **out, uint32_t *count);

/* Reads a track object (json_read_track.c); the path names the track. */
amx_result amx__json_read_track(amx__json_reader *jr, const cJSON *obj, amx_track **out);

#endif /* AMX_JSON_INTERNAL_H */
