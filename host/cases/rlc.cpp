#include "host/cases/rlc.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "host/cases/euler.hpp"

namespace lazo {
namespace cases {

void SeriesRlc::validate() const {
  const struct {
    const char* name;
    double value;
  } parts[] = {{"R", r}, {"L", l}, {"C", c}};
  for (const auto& p : parts) {
    if (!(p.value > 0) || !std::isfinite(p.value)) {
      throw std::invalid_argument(std::string("RLC: ") + p.name +
                                  " must be positive and finite, got " + std::to_string(p.value));
    }
  }
}

lti::StateSpace SeriesRlc::model() const {
  validate();
  lti::StateSpace s;
  s.a.resize(2, 2);
  s.a << -r / l, -1 / l,  //
      1 / c, 0;
  s.b.resize(2, 1);
  s.b << 1 / l, 0;
  s.c.resize(3, 2);
  s.c << r, 0,  //
      0, 1,     //
      1, 0;
  s.d = Eigen::MatrixXd::Zero(3, 1);
  return s;
}

Eigen::Vector3d SeriesRlc::denominator() const {
  validate();
  return {l * c, r * c, 1.0};
}

telemetry::Table rlcStepLog(const SeriesRlc& rlc, const RlcStepLogOptions& o) {
  if (!(o.dt > 0) || !(o.duration > o.dt)) {
    throw std::invalid_argument("RLC step log: dt must be positive and below the duration");
  }
  if (o.noiseVoltage < 0 || o.noiseCurrent < 0) {
    throw std::invalid_argument("RLC step log: noise must not be negative");
  }
  const PiecewiseInput input = alternatingSteps(o.amplitude, o.tStart, o.period, o.duration);
  std::vector<double> times;
  const auto n = static_cast<long>(std::floor(o.duration / o.dt + 1e-9));
  for (long k = 0; k <= n; ++k) times.push_back(k * o.dt);
  const Trajectory tr = simulateExact(rlc.model(), input, times);
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  telemetry::Table table{{"t", "ve", "vc", "i", "vr"}, std::vector<std::vector<double>>(5)};
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    table.columns[0].push_back(tr.t[k]);
    table.columns[1].push_back(tr.u[k](0));
    table.columns[2].push_back(tr.y[k](1) + o.noiseVoltage * unit(rng));
    table.columns[3].push_back(tr.y[k](2) + o.noiseCurrent * unit(rng));
    table.columns[4].push_back(tr.y[k](0) + o.noiseVoltage * unit(rng));
  }
  return table;
}

}  // namespace cases
}  // namespace lazo
