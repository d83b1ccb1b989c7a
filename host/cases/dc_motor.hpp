#pragma once
/// Seed 000, case study 2: the DC motor.
///   La dia/dt = Va - Ra ia - Ki w,   J dw/dt = Km ia - B w - TL,   dtheta/dt = w
///   x = [ia, w, theta] (A, rad/s, rad),  u = [Va, TL] (V, N m),  y = x
///   w/Va  = Km        / D(s),   ia/Va = (J s + B) / D(s),   w/TL = -(La s + Ra) / D(s)
///   D(s)  = La J s^2 + (La B + Ra J) s + (Ra B + Km Ki)
/// Ki is the back-EMF constant (V s/rad), Km the torque constant (N m/A); in SI units an ideal
/// motor has Ki = Km.
#include <Eigen/Dense>

#include "host/lti/state_space.hpp"

namespace lazo {
namespace cases {

struct DcMotor {
  double ra = 55.6;     ///< armature resistance, Ohm
  double la = 366e-6;   ///< armature inductance, H
  double j = 5e-9;      ///< rotor inertia, kg m^2
  double b = 0;         ///< viscous friction, N m s
  double ki = 6.49e-3;  ///< back-EMF constant, V s/rad
  double km = 6.53e-3;  ///< torque constant, N m/A

  /// The classic course motor (the defaults): the seed's item 4 does not list its motor.
  static DcMotor classicCourse() { return DcMotor(); }
  /// The seed's identified motor (items 5 and 6).
  static DcMotor seedIdentified() { return {2.415, 2.511e-3, 0.02056, 0.026, 3.765, 0.2485}; }

  /// Throws std::invalid_argument naming the parameter that is not positive (B: negative) or
  /// not finite.
  void validate() const;
  lti::StateSpace model() const;
  /// {La J, La B + Ra J, Ra B + Km Ki}: the common denominator D(s).
  Eigen::Vector3d denominator() const;
  /// Locked-rotor torque at armature voltage va (V): Km va / Ra, N m.
  double stallTorque(double va) const { return km * va / ra; }
  /// Largest steady load (N m) at speed w (rad/s) with va (V): Km (va - Ki w)/Ra - B w.
  double maxLoadAtSpeed(double va, double w) const { return km * (va - ki * w) / ra - b * w; }
};

}  // namespace cases
}  // namespace lazo
