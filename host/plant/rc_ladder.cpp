#include "host/plant/rc_ladder.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lazo {
namespace plant {

void RcLadder::validate() const {
  const struct {
    const char* name;
    double value;
  } parts[] = {{"R1", r1}, {"R2", r2}, {"C1", c1}, {"C2", c2}};
  for (const auto& p : parts) {
    if (!(p.value > 0) || !std::isfinite(p.value)) {
      throw std::invalid_argument(std::string("RC ladder: ") + p.name +
                                  " must be positive and finite, got " + std::to_string(p.value));
    }
  }
}

lti::StateSpace RcLadder::model() const {
  validate();
  lti::StateSpace s;
  s.a.resize(2, 2);
  s.a << -1 / (r1 * c1) - 1 / (r2 * c1), 1 / (r2 * c1),  //
      1 / (r2 * c2), -1 / (r2 * c2);
  s.b.resize(2, 1);
  s.b << 1 / (r1 * c1), 0;
  s.c.resize(1, 2);
  s.c << 0, 1;
  s.d = Eigen::MatrixXd::Zero(1, 1);
  return s;
}

Eigen::Vector3d RcLadder::denominator() const {
  validate();
  return {r1 * r2 * c1 * c2, r1 * c1 + r1 * c2 + r2 * c2, 1.0};
}

PlantSimulator::PlantSimulator(const lti::StateSpace& model)
    : propagator_(model),
      x_(Eigen::VectorXd::Zero(model.states())),
      u_(Eigen::VectorXd::Zero(model.inputs())) {}

void PlantSimulator::advance(double dt, double u) {
  u_(0) = u;
  propagator_.advance(x_, u_, dt);
}

double PlantSimulator::output() const {
  return (propagator_.system().c * x_ + propagator_.system().d * u_)(0);
}

void PlantSimulator::setState(const Eigen::VectorXd& x) {
  if (x.size() != x_.size()) throw std::invalid_argument("plant: wrong state size");
  x_ = x;
}

}  // namespace plant
}  // namespace lazo
