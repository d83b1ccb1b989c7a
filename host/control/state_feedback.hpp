#pragma once
/// Observer-based state feedback with integral action through an input-disturbance estimate, in
/// the split form the firmware runs. Volts throughout: the plant's input u and output
/// y, the states, the reference and the disturbance d are in V; the firmware scales to converter
/// counts itself. Sample period ts (the firmware's 0.1 s).
///
/// Model: the plant discretised by ZOH, x(k+1) = A x + B (u + d), y = C x, x = [v1, v2] for the
/// RC ladder, and d constant: z = [x; d], Aa = [[A, B], [0, 1]], Ba = [B; 0], Ca = [C, 0].
/// Law, per sample k:
///   correction  z^(k)    = z^-(k) + M (y(k) - Ca z^-(k))
///   control     u_req(k) = Kr r(k) - Kaug z^(k),  Kaug = [K, 1],  Kr = Nu + K Nx
///               u(k)     = clamp(u_req(k), uMin, uMax)  (the firmware also quantises to the PWM)
///   prediction  z^-(k+1) = Aa z^(k) + Ba u(k)   (the observer sees the APPLIED input: no windup)
///   (through a rest of the integral action, as the firmware's: a reference step of 0.2 V or
///   more, the samples at uMin or uMax after it and core::kIntegralRestSamples more, the
///   prediction keeps d as it was; the output still uses the whole correction)
/// Split for a short ADC-to-PWM path:
///   output phase  u_req(k) = P(k) + Kr r(k) - gy y(k),  gy = Kaug M,  P(k) = pRow z^-(k),
///                 pRow = -Kaug (I - M Ca)
///   update phase  (after the PWM write) correction, prediction, P(k+1).
#include <Eigen/Dense>

#include "firmware/core/board.hpp"
#include "host/lti/state_space.hpp"

namespace lazo {
namespace control {

/// Weights of the LQR and noise model of the Kalman filter. Diagonal matrices; n = plant order.
struct StateFeedbackWeights {
  Eigen::VectorXd q;  ///< diag Q on the plant states (ladder: [v1, v2]), 1/V^2, >= 0, n entries
  double r = 1;       ///< R on u, 1/V^2, > 0
  /// diag of the process noise covariance on [x; d] (ladder: [v1, v2, d]), V^2 per sample, >= 0,
  /// n + 1 entries; the last (d) > 0, or the disturbance estimate never moves.
  Eigen::VectorXd w;
  double v = 1e-5;  ///< measurement noise variance, V^2, > 0 (1 ADC LSB rms = 2.38e-5 V^2)
};

struct StateFeedbackOptions {
  double ts = board::kSamplePeriodS;  ///< s, sample period
  double uMin = 0;                    ///< V, input limits the law clamps to
  double uMax = 5;
};

/// Everything the law needs and what it was made for.
struct StateFeedbackDesign {
  lti::StateSpace plant;  ///< the continuous model the design was made for (SISO, order n)
  double ts = board::kSamplePeriodS;  ///< s
  double uMin = 0, uMax = 5;          ///< V
  StateFeedbackWeights weights;

  Eigen::MatrixXd a;      ///< discrete plant, n x n (ZOH at ts), V/V
  Eigen::VectorXd b;      ///< n, V/V
  Eigen::RowVectorXd c;   ///< 1 x n
  Eigen::MatrixXd aa;     ///< augmented, (n+1) x (n+1)
  Eigen::VectorXd ba;     ///< n + 1
  Eigen::RowVectorXd ca;  ///< 1 x (n+1)

  Eigen::RowVectorXd k;     ///< LQR gain on x, V/V (n)
  Eigen::RowVectorXd kaug;  ///< [K, 1] (n+1)
  Eigen::VectorXd m;        ///< current-estimator gain on the innovation, V/V (n+1)
  Eigen::VectorXd nx;       ///< steady state per volt of output (ladder: [1, 1])
  double nu = 0;            ///< steady input per volt of output (ladder: 1)
  double kr = 0;            ///< reference gain Nu + K Nx, V/V
  double gy = 0;            ///< output gain Kaug M, V/V
  Eigen::RowVectorXd pRow;  ///< P(k) = pRow z^-(k), pRow = -Kaug (I - M Ca) (n+1)

  Eigen::VectorXcd controllerPoles;  ///< eig(A - B K), z-plane
  Eigen::VectorXcd observerPoles;    ///< eig(Aa (I - M Ca)), z-plane (error of z^-)
  Eigen::MatrixXd lqrCost;           ///< X of the LQR's DARE
  Eigen::MatrixXd covariance;        ///< a priori steady-state covariance of z^-, V^2
};

/// Designs K (dlqr on A, B, Q, R) and M (steady-state Kalman filter on Aa, Ca, W, V) for a
/// continuous SISO plant without integrator. Throws std::invalid_argument for a bad plant,
/// weights or options, std::runtime_error when a Riccati equation has no stabilising solution.
StateFeedbackDesign designStateFeedback(const lti::StateSpace& plant,
                                        const StateFeedbackWeights& weights,
                                        const StateFeedbackOptions& options = {});

/// How white measurement noise reaches the loop (linear loop, no clamp, the design's own plant).
struct NoiseGains {
  double output = 0;  ///< rms plant output / rms noise on the measured output (V/V)
  double input = 0;   ///< rms input u / rms noise (V/V): with u near a limit, this much clips
};
/// From the discrete Lyapunov equation of the loop [x; z^-] driven by the noise (doubling).
/// Throws std::runtime_error when the loop is not stable.
NoiseGains noiseGains(const StateFeedbackDesign& design);

/// One sampled controller with the firmware's two phases (the experiment runs any of these).
class SampledController {
 public:
  virtual ~SampledController() = default;
  /// Bumpless start with the plant assumed at rest at output y (V) under the input u (V).
  virtual void initialise(double y, double u) = 0;
  /// Output phase at the sampling instant: the requested input (V) from reference and output.
  virtual double output(double r, double y) = 0;
  /// Update phase, after the actuator took uApplied (V, after clamping and quantisation).
  virtual void update(double uApplied) = 0;
};

/// The law above in double, exactly as split for the firmware.
class StateFeedbackLaw : public SampledController {
 public:
  explicit StateFeedbackLaw(const StateFeedbackDesign& design);
  /// z^- = [Nx y; Nu y - u]: the plant at rest at y (ladder: v1 = v2 = y), d such that with
  /// r = y and the same y the next output is u. Also computes P.
  void initialise(double y, double u) override;
  /// u_req = P + Kr r - gy y; keeps y for the update. V.
  double output(double r, double y) override;
  /// Correction with the y of the last output(), prediction with uApplied, then P(k+1).
  void update(double uApplied) override;
  /// clamp(u, uMin, uMax).
  double clamp(double u) const;

  const Eigen::VectorXd& predicted() const { return zPred_; }  ///< z^-, V
  const Eigen::VectorXd& corrected() const { return zCorr_; }  ///< z^ of the last update, V
  double pTerm() const { return p_; }                          ///< P, V
  double innovation() const { return innovation_; }            ///< y - Ca z^- of the last update, V
  const StateFeedbackDesign& design() const { return d_; }

 private:
  StateFeedbackDesign d_;
  Eigen::VectorXd zPred_, zCorr_, scratch_;
  double p_ = 0, y_ = 0, innovation_ = 0;
  double r_ = 0, lastR_ = 0;  // the reference of the last output() and of the last update()
  int integralRest_ = 0;      // as the firmware's: samples left in which d takes no correction
};

}  // namespace control
}  // namespace lazo
