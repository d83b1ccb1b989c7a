#include "host/cases/dc_motor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lazo {
namespace cases {

void DcMotor::validate() const {
  const struct {
    const char* name;
    double value;
    bool zeroAllowed;
  } parts[] = {{"Ra", ra, false}, {"La", la, false}, {"J", j, false},
               {"B", b, true},    {"Ki", ki, false}, {"Km", km, false}};
  for (const auto& p : parts) {
    const bool ok = std::isfinite(p.value) && (p.zeroAllowed ? p.value >= 0 : p.value > 0);
    if (!ok) {
      throw std::invalid_argument(std::string("DC motor: ") + p.name + " must be " +
                                  (p.zeroAllowed ? "non-negative" : "positive") +
                                  " and finite, got " + std::to_string(p.value));
    }
  }
}

lti::StateSpace DcMotor::model() const {
  validate();
  lti::StateSpace s;
  s.a.resize(3, 3);
  s.a << -ra / la, -ki / la, 0,  //
      km / j, -b / j, 0,         //
      0, 1, 0;
  s.b.resize(3, 2);
  s.b << 1 / la, 0,  //
      0, -1 / j,     //
      0, 0;
  s.c = Eigen::MatrixXd::Identity(3, 3);
  s.d = Eigen::MatrixXd::Zero(3, 2);
  return s;
}

Eigen::Vector3d DcMotor::denominator() const {
  validate();
  return {la * j, la * b + ra * j, ra * b + km * ki};
}

}  // namespace cases
}  // namespace lazo
