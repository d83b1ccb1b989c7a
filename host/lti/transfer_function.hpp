#pragma once
/// SISO transfer functions N/D with real coefficients in descending powers of s (continuous,
/// ts == 0) or of z (discrete, sample period ts > 0 s), MATLAB's tf(num, den[, ts]).
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

namespace lazo {
namespace lti {

constexpr double kPi = 3.14159265358979323846;

struct TransferFunction {
  Eigen::VectorXd num;  ///< numerator, descending powers
  Eigen::VectorXd den;  ///< denominator, descending powers, leading coefficient non-zero
  double ts = 0;        ///< 0: continuous (s); > 0: discrete (z), sample period in s

  TransferFunction() = default;
  /// Leading exact zeros of num are dropped; the denominator is kept as given. Throws
  /// std::invalid_argument as validate() does.
  TransferFunction(Eigen::VectorXd numerator, Eigen::VectorXd denominator, double samplePeriod = 0);
  /// From std::vector coefficients, for call sites with literals.
  static TransferFunction fromCoefficients(const std::vector<double>& numerator,
                                           const std::vector<double>& denominator,
                                           double samplePeriod = 0);
  /// The constant gain k.
  static TransferFunction gain(double k, double samplePeriod = 0);

  bool isDiscrete() const { return ts > 0; }
  /// Number of poles (degree of den).
  int order() const { return static_cast<int>(den.size()) - 1; }
  /// Relative degree: deg den - deg num (>= 0 for a proper TF).
  int relativeDegree() const;
  /// Throws std::invalid_argument naming the problem: empty or non-finite coefficients, zero
  /// leading denominator coefficient, improper (deg num > deg den), negative or non-finite ts.
  void validate() const;

  Eigen::VectorXcd poles() const;
  Eigen::VectorXcd zeros() const;
  /// N(x)/D(x) at a complex s (continuous) or z (discrete).
  std::complex<double> evaluate(std::complex<double> x) const;
  /// G(jw) (continuous) or G(e^{jw ts}) (discrete); w in rad/s.
  std::complex<double> frequencyResponse(double w) const;
  /// G(0) (continuous) or G(1) (discrete); +-infinity with a pole there (or NaN for 0/0).
  double dcGain() const;
  /// "1.1379 / (s^2 + 3.2067 s + 1.1379)" style text, coefficients with `digits` significant
  /// figures.
  std::string toString(int digits = 5) const;
  /// The same TF with the denominator scaled to a leading coefficient of 1.
  TransferFunction monic() const;
};

/// One pole with its natural frequency and damping (MATLAB's damp). For a discrete pole z the
/// values are those of s = ln(z)/ts.
struct PoleInfo {
  std::complex<double> pole;  ///< in s or z
  double naturalFrequency;    ///< wn, rad/s
  double damping;             ///< zeta (1 for a real stable pole, -1 for a real unstable one)
  double timeConstant;        ///< 1/|Re(s)|, s (infinity on the imaginary axis)
};
/// Sorted by natural frequency, slowest first.
std::vector<PoleInfo> damp(const TransferFunction& g);

/// a * b (same sample period required).
TransferFunction series(const TransferFunction& a, const TransferFunction& b);
/// a + b.
TransferFunction parallel(const TransferFunction& a, const TransferFunction& b);
/// g / (1 - sign g h): sign = -1 is negative feedback (the default, MATLAB's feedback(g, h)).
TransferFunction feedback(const TransferFunction& g, const TransferFunction& h, int sign = -1);
/// Negative unity feedback g / (1 + g).
TransferFunction feedback(const TransferFunction& g);
/// Cancels pole-zero pairs closer than tol * max(1, |pole|) (MATLAB's minreal), keeping the
/// gain. Pairs are matched closest first.
TransferFunction minreal(const TransferFunction& g, double tol = 1e-6);

}  // namespace lti
}  // namespace lazo
