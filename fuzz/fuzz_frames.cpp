// The frame-range parser of `keyray render --frames` ("1-96:2,100").
#include "fuzz_common.hpp"

#include <keyray/io/sequence.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size > 4096) return 0;  // a command-line argument
    const std::string text(reinterpret_cast<const char*>(data), size);
    keyray::fuzz::expectAnswer([&] { (void)keyray::io::parseFrameSelection(text); });
    return 0;
}
