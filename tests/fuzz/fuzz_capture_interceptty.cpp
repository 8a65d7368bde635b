// libFuzzer target: the interceptty capture format (line parser and streaming decoder).
#include "capture_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz_capture(arm::capture::Format::interceptty, data, size);
    return 0;
}
