#pragma once
/// The seed's figure layout (001, Figs. 11 and 12): reference and output above, control below.
#include <string>
#include <vector>

#include "host/telemetry/telemetry_parser.hpp"

namespace lazo {
namespace sim {

struct TelemetryTrace {
  std::vector<telemetry::Record> records;
  std::string name;  ///< legend prefix, e.g. "simavr" or "bench"
};

/// Writes a PNG of one or more traces; the first trace's reference is drawn. Throws on failure.
void plotTelemetry(const std::vector<TelemetryTrace>& traces, const std::string& path,
                   const std::string& title);

}  // namespace sim
}  // namespace lazo
