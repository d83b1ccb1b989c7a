// libFuzzer: the Intel .hex loader that runs before simavr sees an image. It throws
// std::runtime_error for a bad file, or returns 32 KB of flash with every byte it reports used
// inside it; the descriptor search on what it returns never reads outside the image.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "host/record/firmware_image.hpp"
#include "tests/fuzz/fuzz_require.hpp"

using lazo::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lazo::record;
  const std::string text(reinterpret_cast<const char*>(data), size);
  FirmwareImage image;
  try {
    image = parseHex(text, "fuzz.hex");
  } catch (const std::runtime_error&) {
    return 0;
  }
  require(image.flash.size() == kFlashBytes);
  require(image.used > 0 && image.used <= kFlashBytes);
  try {
    findDescriptor(image);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
