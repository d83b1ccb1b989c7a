// libFuzzer: the telemetry decoder on any byte stream, plain and checked mode. Beyond "no crash,
// no sanitizer report": every record it takes holds values in 0..5 V on the 0.01-V grid, and in
// checked mode each one carries a sequence number.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "host/telemetry/telemetry_parser.hpp"
#include "tests/fuzz/fuzz_require.hpp"

using lazo::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lazo::telemetry;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string why;
  if (auto rec = parseLine(text, &why)) {
    for (double v : {rec->r, rec->y, rec->u}) {
      require(v >= 0 && v <= 5 && std::fabs(v * 100 - std::round(v * 100)) < 1e-6);
    }
  }
  for (bool checked : {false, true}) {
    LineAssembler assembler;
    Telemetry telemetry;
    telemetry.checkedOnly = checked;
    for (size_t i = 0; i < size; ++i) {
      if (auto line = assembler.feed(char(data[i]), double(i))) telemetry.add(*line);
    }
    if (auto line = assembler.flush()) telemetry.addUnterminated(*line);
    for (const Record& rec : telemetry.records) {
      require(rec.r >= 0 && rec.r <= 5 && rec.y >= 0 && rec.y <= 5 && rec.u >= 0 && rec.u <= 5);
      if (checked) require(rec.sequence >= 0 && rec.sequence <= 65535);
    }
    for (const auto& reply : telemetry.replies) replyFields(reply.text);
  }
  return 0;
}
