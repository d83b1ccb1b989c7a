#pragma once
/// Step logs for identification: any lazo CSV (header row, numeric rows) from which a time, an
/// input and an output column are taken by name, e.g. t,u,y, the t,r,y,u logs of `lazo sim`, or
/// the t,ve,vc,i,vr logs of `lazo rlc --step-log`.
#include <string>
#include <vector>

#include "host/telemetry/csv.hpp"

namespace lazo {
namespace identify {

struct StepLog {
  std::string path;
  std::vector<double> t;  ///< s, strictly increasing
  std::vector<double> u;  ///< input
  std::vector<double> y;  ///< output
};

/// Takes the named columns of table. Throws std::invalid_argument naming the missing column
/// (and listing those there are), the row where time does not increase, or too few samples.
StepLog stepLogFromTable(const telemetry::Table& table, const std::string& time,
                         const std::string& input, const std::string& output,
                         const std::string& path = "step log");

/// readCsv + stepLogFromTable.
StepLog readStepLog(const std::string& path, const std::string& time, const std::string& input,
                    const std::string& output);

}  // namespace identify
}  // namespace lazo
