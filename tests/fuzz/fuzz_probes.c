/* fuzz_probes.c: libFuzzer harness for fz_probes (fuzz_targets.h); `make fuzz`. */
#include "fuzz_targets.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    return fz_probes(data, n);
}
