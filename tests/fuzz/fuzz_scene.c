/* fuzz_scene.c: libFuzzer harness for fz_scene (fuzz_targets.h); `make fuzz`. */
#include "fuzz_targets.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    return fz_scene(data, n);
}
