#include "host/identify/step_log.hpp"

#include <sstream>
#include <stdexcept>

#include "host/identify/chen.hpp"

namespace lazo {
namespace identify {

StepLog stepLogFromTable(const telemetry::Table& table, const std::string& time,
                         const std::string& input, const std::string& output,
                         const std::string& path) {
  StepLog log;
  log.path = path;
  try {
    log.t = table.column(time);
    log.u = table.column(input);
    log.y = table.column(output);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  if (log.t.size() < kMinSamples) {
    throw std::invalid_argument(path + ": too few samples (" + std::to_string(log.t.size()) +
                                "; at least " + std::to_string(kMinSamples) + " are needed)");
  }
  for (std::size_t k = 1; k < log.t.size(); ++k) {
    if (!(log.t[k] > log.t[k - 1])) {
      std::ostringstream m;
      m << table.where(path, k) << ": time column '" << time
        << "' does not increase (t = " << log.t[k] << " after " << log.t[k - 1] << ")";
      throw std::invalid_argument(m.str());
    }
  }
  return log;
}

StepLog readStepLog(const std::string& path, const std::string& time, const std::string& input,
                    const std::string& output) {
  return stepLogFromTable(telemetry::readCsv(path), time, input, output, path);
}

}  // namespace identify
}  // namespace lazo
