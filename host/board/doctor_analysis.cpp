#include "host/board/doctor_analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "host/text/decimal.hpp"

namespace lazo {
namespace board {
namespace doctor {

namespace {

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

// The unit-gain cascade 1/((T1 s + 1)(T2 s + 1)) (T2 = 0: 1/(T1 s + 1)) driven from rest by u,
// exact for inputs held over each sample: y (the output) and dy (its derivative) at the samples.
void forced(const std::vector<double>& u, double ts, double t1, double t2, std::vector<double>& y,
            std::vector<double>& dy) {
  const size_t n = u.size();
  y.assign(n, 0);
  dy.assign(n, 0);
  double v = 0, x = 0;
  const double a1 = std::exp(-ts / t1), a2 = t2 > 0 ? std::exp(-ts / t2) : 0;
  for (size_t k = 0; k < n; ++k) {
    y[k] = t2 > 0 ? x : v;
    dy[k] = t2 > 0 ? (v - x) / t2 : 0;
    if (k + 1 == n) break;
    const double in = u[k];
    if (t2 > 0) {
      const double c = (v - in) * t1 / (t1 - t2);
      x = in + c * a1 + (x - in - c) * a2;
    }
    v = in + (v - in) * a1;
  }
}

// Least squares of y on the columns for the given time constants; rms of the residuals, or
// -1 when too few samples.
double solve(const Pulse& p, double t1, double t2, bool withZero, ModelFit& fit) {
  std::vector<double> f, df;
  forced(p.u, p.ts, t1, t2, f, df);
  const int cols = 2 + (t2 > 0) + withZero;
  std::vector<size_t> rows;
  for (size_t k = 0; k < p.y.size(); ++k) {
    if (std::isfinite(p.y[k])) rows.push_back(k);
  }
  if (int(rows.size()) < cols + 3) return -1;
  Eigen::MatrixXd a(rows.size(), cols);
  Eigen::VectorXd b(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const size_t k = rows[i];
    int c = 0;
    a(i, c++) = f[k];
    if (withZero) a(i, c++) = df[k];
    a(i, c++) = std::pow(std::exp(-p.ts / t1), double(k));  // the free response
    if (t2 > 0) a(i, c++) = std::pow(std::exp(-p.ts / t2), double(k));
    b(i) = p.y[k];
  }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  const double rms = std::sqrt((a * x - b).squaredNorm() / double(rows.size()));
  fit.k = x(0);
  fit.t3 = withZero && std::fabs(x(0)) > 1e-9 ? x(1) / x(0) : 0;
  fit.t1 = t1;
  fit.t2 = t2;
  fit.rms = rms;
  fit.valid = std::isfinite(rms);
  return rms;
}

// The best fit over t1 (and t2 < t1) from lo to hi in log steps of ratio.
ModelFit search(const Pulse& p, int poles, bool withZero, double lo, double hi, double ratio,
                double lo2, double hi2) {
  ModelFit best;
  double bestRms = -1;
  for (double t1 = lo; t1 <= hi * 1.0001; t1 *= ratio) {
    if (poles == 1) {
      ModelFit fit;
      const double rms = solve(p, t1, 0, withZero, fit);
      if (rms >= 0 && (bestRms < 0 || rms < bestRms)) bestRms = rms, best = fit;
      continue;
    }
    for (double t2 = lo2; t2 <= std::min(hi2, t1 / 1.02); t2 *= ratio) {
      ModelFit fit;
      const double rms = solve(p, t1, t2, withZero, fit);
      if (rms >= 0 && (bestRms < 0 || rms < bestRms)) bestRms = rms, best = fit;
    }
  }
  return best;
}

}  // namespace

const char* levelName(Level level) {
  switch (level) {
    case Level::kOk:
      return "ok";
    case Level::kNote:
      return "note";
    default:
      return "problem";
  }
}

Finding vccFinding(const std::string& field) {
  if (field.empty()) {
    return {"vcc", Level::kNote,
            "Vcc not measured: the firmware is too old to report it (every volt lazo prints "
            "assumes 5.00 V)"};
  }
  const auto parsed = text::parseDecimal(field, false);  // the grammar of every number lazo reads
  if (!parsed) {
    return {"vcc", Level::kProblem, "the board reports vcc=" + field + ", which is not a number"};
  }
  const double v = *parsed;
  // The firmware reads the 1.1 V bandgap against Vcc: one code of it is Vcc^2 / (1.1 V 1024).
  const double resolution = v * v / (kBandgapMillivolts / 1000.0 * kAdcSteps);
  if (v < kVccLow - resolution || v > kVccHigh + resolution) {
    return {"vcc", Level::kProblem,
            format("Vcc %.2f V is outside USB's 4.75..5.25 V (measured to %.2f V): try another "
                   "USB port or cable, or a powered hub (every volt is read against Vcc, scaled "
                   "by Vcc / 5)",
                   v, resolution)};
  }
  return {"vcc", Level::kOk, format("Vcc %.2f V (USB's 4.75..5.25 V)", v)};
}

double detrendedRmsLsb(const std::vector<double>& v) {
  const size_t n = v.size();
  if (n < 3) return 0;
  double st = 0, sv = 0, stt = 0, stv = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t = double(i);
    st += t, sv += v[i], stt += t * t, stv += t * v[i];
  }
  const double slope = (double(n) * stv - st * sv) / (double(n) * stt - st * st);
  const double mean = sv / double(n), tmean = st / double(n);
  double ss = 0;
  for (size_t i = 0; i < n; ++i) {
    const double e = v[i] - mean - slope * (double(i) - tmean);
    ss += e * e;
  }
  return std::sqrt(ss / double(n - 2)) / kLsb;
}

double potNoiseLsb(const std::vector<double>& r) {
  return detrendedRmsLsb(r) * kLsb / (2.5 / kAdcMaxCounts);
}

Finding noiseFinding(const std::string& pin, double rmsLsb) {
  const std::string step = pin == "A1" ? "noise-a1" : "noise-a2";
  const std::string what = pin == "A1" ? "A1 (the potentiometer)" : "A2 (the circuit's output)";
  // y is the average of 4 conversions (board::kOutputConversions): half their noise.
  const std::string text =
      pin == "A1"
          ? format("rms %.1f ADC steps (5 V / 1024; r reads them in 10 mV, 4 steps)", rmsLsb)
          : format(
                "rms %.1f ADC steps (5 V / 1024) in y, the loop's average of 4 "
                "conversions (about %.1f in each)",
                rmsLsb, 2 * rmsLsb);
  if (rmsLsb > kNoiseLimitLsb) {
    const std::string check =
        pin == "A1" ? "check the potentiometer's three wires (5 V, GND, wiper to A1)"
                    : "check the ground wire from the circuit to the UNO's GND and the A2 wire";
    return {step, Level::kProblem,
            "noise on " + what + ": " + text + ", more than 3: " + check +
                "; keep the wires short and away from the USB cable"};
  }
  return {step, Level::kOk, "noise on " + what + ": " + text};
}

Finding switchFinding(const std::vector<std::string>& reads) {
  if (reads.empty()) return {"switch", Level::kNote, "the switch on pin 7 was not read"};
  size_t changes = 0;
  for (size_t i = 1; i < reads.size(); ++i) changes += reads[i] != reads[i - 1];
  const std::string span = std::to_string(reads.size()) + " reads about a second apart";
  if (changes > 0) {
    return {"switch", Level::kProblem,
            "the switch on pin 7 changed " + std::to_string(changes) +
                (changes == 1 ? " time in " : " times in ") + span +
                " with nothing touched: it is floating: it needs a pull-down (or pull-up) "
                "resistor, 10 k from pin 7 to GND"};
  }
  return {"switch", Level::kOk,
          std::string("the switch on pin 7 reads ") +
              (reads.front() == "pot" ? "high (the potentiometer)" : "low (the square wave)") +
              ", steady over " + span};
}

ModelFit fitPulse(const Pulse& p, int poles, bool withZero) {
  const double lo = 0.01, hi = 300, coarse = 1.15;
  ModelFit best = search(p, poles, withZero, lo, hi, coarse, lo, hi);
  if (!best.valid) return best;
  // Refined around the coarse optimum.
  const double span = coarse * coarse, fine = 1.01;
  const double t2lo = poles == 1 ? 0 : std::max(lo, best.t2 / span);
  const double t2hi = poles == 1 ? 0 : std::min(hi, best.t2 * span);
  ModelFit refined = search(p, poles, withZero, std::max(lo, best.t1 / span),
                            std::min(hi, best.t1 * span), fine, t2lo, t2hi);
  return refined.valid && refined.rms <= best.rms ? refined : best;
}

double stepAfterOneSample(const ModelFit& fit, double ts) {
  std::vector<double> y, dy;
  forced({1.0, 1.0}, ts, fit.t1, fit.t2, y, dy);
  return y[1] + fit.t3 * dy[1];
}

namespace {

// The mean of the finite values of v[from, to), NaN when none.
double meanOf(const std::vector<double>& v, size_t from, size_t to) {
  double sum = 0;
  size_t n = 0;
  for (size_t k = from; k < to && k < v.size(); ++k) {
    if (std::isfinite(v[k])) sum += v[k], ++n;
  }
  return n > 0 ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

// Which capacitor a single time constant t points at, with the expected parts, or "".
std::string missingCapacitor(double t, const plant::RcLadder& parts) {
  const double r1c1 = parts.r1 * parts.c1, series = (parts.r1 + parts.r2) * parts.c2;
  const auto near = [t](double expected) { return t > expected / 1.3 && t < expected * 1.3; };
  const bool c2 = near(r1c1), c1 = near(series);
  if (c2 == c1) return "";
  return c2 ? format(": C2 is missing or open (A2 then reads C1: R1 C1 = %.3g s)", r1c1)
            : format(": C1 is missing or open (R1 + R2 then charge C2: (R1 + R2) C2 = %.3g s)",
                     series);
}

Finding ladderFinding(const PlantAnalysis& a) {
  const ModelFit& m = a.two;
  if (m.k < kGainLow || m.k > kGainHigh) {
    return {"plant", Level::kProblem,
            format("the DC gain is %.2f (the final change over the %+.2f V step, extrapolated), "
                   "not about 1 (0.8..1.2): a load on the C2 node (a resistor or LED to GND, a "
                   "leaky or reversed capacitor) or A2 on another node",
                   m.k, a.step)};
  }
  if (m.t1 >= 299 || m.t1 > kTauMax) {
    return {"plant", Level::kProblem,
            format("the slow time constant is beyond what the pulse shows (over %.0f s): check "
                   "R1, R2 (1 k..1 M) and C1, C2 (1..1000 uF) against the schematic",
                   m.t1)};
  }
  if (m.t2 < kTauMin || m.t2 <= 0.0101) {
    return {"plant", Level::kProblem,
            "the fast time constant is below what the 0.1 s samples show: check that C1 and C2 "
            "are in the circuit (1..1000 uF) and R1, R2 (1 k..1 M)"};
  }
  return {"plant", Level::kOk,
          format("the circuit answers as an RC ladder: DC gain %.2f, time constants %.3g s and "
                 "%.3g s, %.1f %% of the step after one sample",
                 m.k, m.t1, m.t2, 100 * a.jump)};
}

// The findings that end the judgement before the ladder's: no step, no answer, scatter.
bool notACircuit(const Pulse& p, size_t at, PlantAnalysis& a) {
  if (at == 0) {
    a.findings.push_back({"plant", Level::kProblem,
                          format("the board did not take the step of u (u stayed %.2f V)",
                                 p.u.empty() ? 0.0 : p.u.back())});
    return true;
  }
  const double best = std::min(a.two.rms, a.zero.rms);
  if (best > kScatterLimit) {
    // No response of a circuit leaves this much: the readings of an input left open.
    a.findings.push_back(
        {"plant", Level::kProblem,
         format("A2 does not follow the output: its readings scatter %.2f V rms around the best "
                "fit: A2 is floating: check the wire from the C2 node to A2",
                best)});
    return true;
  }
  // A ladder's gain is 1; one near 0 (the best fit puts what A2 did into the free response of
  // the state the pulse found, and none into u's step) is no answer to u.
  if (a.two.k < kFollowGain) {
    a.findings.push_back(
        {"plant", Level::kProblem,
         format("A2 does not follow the output: a %+.2f V step of u moves it by %.2f of the step "
                "(it moved %+.2f V): A2 is not on the circuit, or the PWM does not reach it: "
                "check the wire from pin 6 to R1 and the one from the C2 node to A2",
                a.step, a.two.k, a.moved)});
    return true;
  }
  return false;
}

}  // namespace

PlantAnalysis analysePulse(const Pulse& p, const plant::RcLadder& parts) {
  if (p.u.size() != p.y.size()) throw std::invalid_argument("doctor: u and y differ in length");
  PlantAnalysis a;
  size_t at = 0;
  for (size_t k = 1; k < p.u.size() && at == 0; ++k) {
    if (std::fabs(p.u[k] - p.u[k - 1]) >= 0.3) at = k;
  }
  if (at > 0) {
    a.step = p.u.back() - p.u[at - 1];
    // y's change over the pulse in the step's direction: the last second against the half
    // second before the step (y[at] is read before the step's output is written).
    a.moved = (meanOf(p.y, p.y.size() > 10 ? p.y.size() - 10 : 0, p.y.size()) -
               meanOf(p.y, at > 4 ? at - 4 : 0, at + 1)) *
              (a.step < 0 ? -1 : 1);
    a.one = fitPulse(p, 1, false);
    a.two = fitPulse(p, 2, false);
    a.zero = fitPulse(p, 2, true);
    a.noiseLsb = std::min(a.two.rms, a.zero.rms) / kLsb;
  }
  if (notACircuit(p, at, a)) return a;
  const double best = std::min(a.two.rms, a.zero.rms);
  // One time constant explains the pulse as well as two (and a zero) do: within what three
  // more parameters win on noise and on the telemetry's 10-mV steps alone (a first-order
  // circuit: 20 % at most; the ladders of 1..25 k and 47..220 uF leave 2 to 8 times more).
  a.singleTimeConstant = a.one.rms <= 1.25 * best + 0.25 * kLsb;
  a.jump = stepAfterOneSample(a.singleTimeConstant ? a.one : a.zero, p.ts);
  if (a.singleTimeConstant) {
    a.findings.push_back(
        {"plant", Level::kProblem,
         format("the response has one time constant (T = %.3g s) and no S-shape (%.0f %% of the "
                "step after one sample): a capacitor is missing",
                a.one.t1, 100 * a.jump) +
             missingCapacitor(a.one.t1, parts)});
  } else if (a.jump > kJumpShare) {
    a.findings.push_back(
        {"plant", Level::kProblem,
         format("A2 jumps %.0f %% of the step within the first sample (a ladder's output on C2 "
                "starts flat): A2 is on the R1/C1 node (move it to the C2 node, after R2), or C2 "
                "is missing",
                100 * a.jump)});
  } else {
    a.findings.push_back(ladderFinding(a));
  }
  return a;
}

}  // namespace doctor
}  // namespace board
}  // namespace lazo
