/* animix/json_format.h - the native JSON format: an asset as readable text.
 *
 * The same content as a .amx file (amx_format.h) - animations with tracks of
 * every kind (TCB keys with tension, continuity, bias, ease_to, ease_from;
 * Bezier keys with in/out tangents and steps), default values, loop and range
 * flags, minimum end times, weight templates, skeletons - as JSON for hand
 * authoring, review and diffs. The schema is docs/format-json.md; an example
 * is examples/walk.json.
 *
 * Exact: floats are written in the shortest decimal form (up to 9 digits)
 * that reads back to the same bits, so binary -> JSON -> binary gives the same
 * bytes and JSON written here -> binary -> JSON the same text. Numbers are
 * formatted and parsed in the C locale's notation (decimal point '.'); do not
 * call these functions while LC_NUMERIC is set to another locale.
 *
 * Part of the animix_io library (links cJSON). Thread-safe, with one caveat:
 * cJSON records the position of its last parse error in a global of its own
 * (animix never reads it; two loads failing at once race only on that). */
#ifndef AMX_JSON_FORMAT_H
#define AMX_JSON_FORMAT_H

#include "api.h"

#include <stddef.h>

#include "alloc.h"
#include "asset.h"
#include "result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The "version" this library writes and the highest it reads. */
#define AMX_JSON_FORMAT_VERSION 1

/* Writes asset as JSON text (UTF-8, 2-space indentation, "\n" line ends) into
 * *out, allocated from allocator (NULL: the C library) and owned by the
 * caller (amx_buffer_free). A NUL follows the text, not counted in size.
 * AMX_ERR_INVALID_ARGUMENT, AMX_ERR_OUT_OF_MEMORY; *out untouched on failure. */
AMX_API amx_result amx_asset_save_json(const amx_asset *asset, const amx_allocator *allocator, amx_buffer *out,
                                       amx_error *err);

/* Reads JSON text[size] (need not be NUL-terminated) into a new asset owned
 * by *out (free with amx_asset_free), built through the public create
 * functions with allocator. Errors name the JSON path, e.g.
 * "animations[2].tracks['Hips.pos'].keys[17].t: expected a number":
 *   AMX_ERR_PARSE         not JSON (with the line and column)
 *   AMX_ERR_BAD_MAGIC     no "format": "animix"
 *   AMX_ERR_BAD_VERSION   a "version" other than 1
 *   AMX_ERR_INVALID_DATA  wrong types, missing or unknown fields, unknown
 *                         kinds or types, numbers outside their type's range
 *   and every code of the create functions for content they reject (key
 *   times not increasing, duplicate names, ...), prefixed with the path.
 * *out untouched and nothing left allocated on failure. */
AMX_API amx_result amx_asset_load_json(const char *text, size_t size, const amx_allocator *allocator, amx_asset **out,
                                       amx_error *err);

#ifdef __cplusplus
}
#endif

#endif /* AMX_JSON_FORMAT_H */
