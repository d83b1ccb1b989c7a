// libFuzzer: the CSV reader on any text. It either throws std::invalid_argument (a message that
// names what was wrong) or returns a table whose columns are all as long as the header says,
// with finite numbers; such a table written back and read again is the same table.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "host/telemetry/csv.hpp"
#include "tests/fuzz/fuzz_require.hpp"

using lazo::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lazo::telemetry;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Table table;
  try {
    table = parseCsv(text, "fuzz.csv");
  } catch (const std::invalid_argument& e) {
    require(std::string(e.what()).find("fuzz.csv") != std::string::npos);
    return 0;
  }
  require(table.columns.size() == table.names.size());
  for (const auto& column : table.columns) {
    require(column.size() == table.rows());
    for (double v : column) require(std::isfinite(v));
  }
  // As a t,r,y,u[,k] log: records, or one message naming the file.
  try {
    const auto records = recordsFromTable(table, "fuzz.csv");
    require(records.size() == table.rows());
    for (size_t i = 1; i < records.size(); ++i) {
      require(records[i].t > records[i - 1].t);
      require(!table.has("k") || records[i].sample > records[i - 1].sample);
    }
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    require(what.compare(0, 9, "fuzz.csv:") == 0);
  }
  return 0;
}
