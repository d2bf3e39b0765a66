/* Fuzz target: glTF JSON documents (.gltf with data: URIs or external
 * buffers) through amx_gltf_load and the consumer path. */
#include "fuzz_gltf_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fz_gltf_run(data, size); }
