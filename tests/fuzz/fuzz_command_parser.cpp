// libFuzzer: the firmware's command language (firmware/core/command.cpp) as the board runs it on
// every received byte: lines split by LineReader, each parsed. A parsed command's values lie in
// the ranges command.hpp states; the decimal parser never accepts what its contract refuses.
#include <cstdint>
#include <cstring>

#include "firmware/core/command.hpp"
#include "tests/fuzz/fuzz_require.hpp"

using lazo::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lazo::core;
  LineReader reader;
  for (size_t i = 0; i < size; ++i) {
    if (!reader.feed(char(data[i]))) continue;
    require(reader.length() <= kMaxCommandLine);
    Command command;
    const CommandError error = parseCommand(reader.line(), reader.length(), command);
    if (error != CommandError::kNone) continue;
    require(!reader.tooLong());
    require(uint8_t(command.id) < uint8_t(CommandId::kCount));
    if (command.id == CommandId::kGain) {
      require(command.a >= 1 && command.a <= 40117);   // K x 1e4: 0 < K < 4.0118
      require(command.b >= 0 && command.b <= 100000);  // z0 x 1e5: 0..1
    }
    if (command.id == CommandId::kManual) require(command.a >= 0 && command.a <= 500);
  }
  // The number parser alone, on the whole input.
  int32_t value = 0;
  const uint8_t length = uint8_t(size < 255 ? size : 255);
  if (parseDecimal(reinterpret_cast<const char*>(data), length, 2, value)) {
    for (uint8_t i = 0; i < length; ++i) {
      const char c = char(data[i]);
      require((c >= '0' && c <= '9') || c == '.' || (c == '-' && i == 0));
    }
  }
  return 0;
}
