/* fuzz_effect.c: libFuzzer harness for fz_effect (fuzz_targets.h); `make fuzz`. */
#include "fuzz_targets.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    return fz_effect(data, n);
}
