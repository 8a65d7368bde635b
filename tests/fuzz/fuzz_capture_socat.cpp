// libFuzzer target: the socat capture format (line parser and streaming decoder).
#include "capture_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz_capture(arm::capture::Format::socat, data, size);
    return 0;
}
