/* Fuzz target: GLB containers (header, JSON and BIN chunks) through
 * amx_gltf_load and the consumer path. Same code path as fuzz_gltf, with a
 * corpus of binary containers, so mutations hit the chunk headers. */
#include "fuzz_gltf_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fz_gltf_run(data, size); }
