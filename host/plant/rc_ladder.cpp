#include "host/plant/rc_ladder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "host/text/number_format.hpp"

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

RcLadder ladderWithDenominator(double a, double b, double r1) {
  if (!(a > 0 && b > 0 && r1 > 0) || !std::isfinite(a) || !std::isfinite(b) || !std::isfinite(r1) ||
      !(b * b > 4 * a)) {
    throw std::invalid_argument(
        "no RC ladder has the denominator " + text::formatNumber(a) + " s^2 + " +
        text::formatNumber(b) +
        " s + 1: a ladder's two poles are real, distinct and stable (b^2 > 4 a, a, b > 0)");
  }
  const double stage = std::sqrt(a);  // R1 C1 = R2 C2
  RcLadder l;
  l.r1 = r1;
  l.c1 = stage / r1;
  l.c2 = (b - 2 * stage) / r1;  // R1 C2
  l.r2 = stage / l.c2;
  return l;
}

Eigen::Vector3d RcLadder::denominator() const {
  validate();
  return {r1 * r2 * c1 * c2, r1 * c1 + r1 * c2 + r2 * c2, 1.0};
}

PlantSimulator::PlantSimulator(const PlantSchedule& schedule) : segments_(schedule.segments) {
  if (segments_.empty() || segments_.front().from != 0) {
    throw std::invalid_argument("plant: a schedule starts with a segment at t = 0");
  }
  for (size_t i = 0; i < segments_.size(); ++i) {
    const auto& m = segments_[i].model;
    if (i > 0 && (!(segments_[i].from >= segments_[i - 1].from) ||
                  m.states() != segments_[0].model.states() || m.inputs() != 1)) {
      throw std::invalid_argument("plant: schedule segments out of order or of another size");
    }
    propagators_.emplace_back(m);
  }
  x_ = Eigen::VectorXd::Zero(segments_.front().model.states());
  u_ = Eigen::VectorXd::Zero(segments_.front().model.inputs());
}

void PlantSimulator::advance(double dt, double u) {
  // Up to each change within the step, then on in the next segment: exact, as the ZOH is.
  while (dt > 0) {
    while (segment_ + 1 < segments_.size() && segments_[segment_ + 1].from <= t_) ++segment_;
    const bool last = segment_ + 1 >= segments_.size();
    const double step = last ? dt : std::min(dt, segments_[segment_ + 1].from - t_);
    u_(0) = u + segments_[segment_].inputOffset;
    propagators_[segment_].advance(x_, u_, step);
    dt -= step;
    t_ += step;
    // On the change exactly (the sum of steps rounds): the next step is the new segment's.
    if (!last && t_ >= segments_[segment_ + 1].from - 1e-12) t_ = segments_[segment_ + 1].from;
  }
  while (segment_ + 1 < segments_.size() && segments_[segment_ + 1].from <= t_) ++segment_;
  u_(0) = u + segments_[segment_].inputOffset;
}

double PlantSimulator::output() const {
  const auto& m = segments_[segment_].model;
  return m.c.row(0).dot(x_) + m.d.row(0).dot(u_);  // no temporary: called every step
}

void PlantSimulator::setState(const Eigen::VectorXd& x) {
  if (x.size() != x_.size()) throw std::invalid_argument("plant: wrong state size");
  x_ = x;
}

}  // namespace plant
}  // namespace lazo
