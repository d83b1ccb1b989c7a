#include "host/design/report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "firmware/core/board.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace design {

std::string fmt(double v, int digits) {
  if (std::isnan(v)) return "nan";  // not "-nan"
  return text::formatNumber(v, digits);
}

std::string fmtComplex(std::complex<double> z, int digits) {
  if (std::fabs(z.imag()) <= 1e-12 * std::max(1.0, std::abs(z))) return fmt(z.real(), digits);
  return fmt(z.real(), digits) + (z.imag() < 0 ? " - j" : " + j") +
         fmt(std::fabs(z.imag()), digits);
}

std::string fmtOr(const std::optional<double>& v, const std::string& none, int digits) {
  return v ? fmt(*v, digits) : none;
}

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json toJson(const lti::TransferFunction& g) {
  std::vector<double> num(g.num.data(), g.num.data() + g.num.size());
  std::vector<double> den(g.den.data(), g.den.data() + g.den.size());
  nlohmann::json j = {{"num", num}, {"den", den}, {"text", g.toString(6)}};
  j["ts"] = g.isDiscrete() ? nlohmann::json(g.ts) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json polesJson(const lti::TransferFunction& g) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : lti::damp(g)) {
    out.push_back({{"re", p.pole.real()},
                   {"im", p.pole.imag()},
                   {"natural_frequency", finiteOrNull(p.naturalFrequency)},
                   {"damping", p.damping},
                   {"time_constant", finiteOrNull(p.timeConstant)}});
  }
  return out;
}

nlohmann::json toJson(const lti::Margins& m) {
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"gain_margin", opt(m.gainMargin)},
          {"gain_margin_db", opt(m.gainMarginDb)},
          {"gain_margin_infinite", !m.gainMargin.has_value()},
          {"phase_crossover", opt(m.phaseCrossover)},
          {"phase_margin_deg", opt(m.phaseMargin)},
          {"phase_margin_infinite", !m.phaseMargin.has_value()},
          {"gain_crossover", opt(m.gainCrossover)},
          {"delay_margin", opt(m.delayMargin)},
          {"phase_crossovers", m.phaseCrossovers},
          {"gain_crossovers", m.gainCrossovers},
          {"closed_loop_stable", m.closedLoopStable}};
}

nlohmann::json toJson(const analysis::StepMetrics& m) {
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"initial", m.initial},
          {"target", m.target},
          {"final_value", m.finalValue},
          {"settling_time", opt(m.settlingTime)},
          {"rise_time", opt(m.riseTime)},
          {"peak", m.peak},
          {"peak_time", m.peakTime},
          {"step", m.step},
          {"overshoot", m.overshoot},
          {"overshoot_percent_stepinfo", m.overshootPercentStepinfo},
          {"overshoot_percent_stepinfo", m.overshootPercentStepinfo},
          {"undershoot", m.undershoot}};
}

nlohmann::json toJson(const LoopMetrics& m, const Specs& specs) {
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json poles = nlohmann::json::array();
  for (const auto& p : m.closedLoopPoles) poles.push_back({{"re", p.real()}, {"im", p.imag()}});
  nlohmann::json meets = nlohmann::json::object();
  for (Spec s : kAllSpecs) {
    if (specs.active(s)) meets[specKey(s)] = m.meets[static_cast<size_t>(s)];
  }
  return {{"domain", toString(m.domain)},
          {"gain", m.gain},
          {"stable", m.stable},
          {"settling_time", opt(m.step.settlingTime)},
          {"settling_time_final_value_band", opt(m.settlingFinalValueBand)},
          {"settling_time_span_band", opt(m.settlingSpanBand)},
          {"overshoot_percent_stepinfo", m.overshootPercentStepinfo},
          {"steady_state_error", m.steadyStateError},
          {"peak_control", m.peakControl},
          {"peak_control_time", m.peakControlTime},
          {"peak_control_applied", m.peakControlApplied},
          {"step", toJson(m.step)},
          {"margins", toJson(m.margins)},
          {"closed_loop_poles", poles},
          {"overdamped", m.overdamped},
          {"meets", meets},
          {"meets_all", m.meetsAll()}};
}

nlohmann::json toJson(const std::vector<Interval>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& i : v) {
    out.push_back({{"lo", i.lo},
                   {"hi", i.hi},
                   {"lo_at_scan_limit", i.loAtScanLimit},
                   {"hi_at_scan_limit", i.hiAtScanLimit}});
  }
  return out;
}

nlohmann::json toJson(const Specs& s) {
  return {
      {"settling_time", s.settlingTime},
      {"overshoot_percent_stepinfo", 100 * s.overshoot},
      {"zero_steady_state_error", s.zeroSteadyStateError},
      {"phase_margin_deg", s.phaseMargin},
      {"gain_margin_db", s.gainMarginDb},
      {"peak_control", s.peakControl ? nlohmann::json(*s.peakControl) : nlohmann::json(nullptr)},
      {"step_amplitude", s.stepAmplitude},
      {"band_percent", 100 * s.band},
      {"band_basis", s.basis == analysis::SettlingBand::kSpan ? "span" : "final_value"},
      {"sigma", sigmaForSettling(s.settlingTime)},
      {"zeta", dampingForOvershoot(s.overshoot)},
      {"zeta_angle_deg", dampingAngleDeg(dampingForOvershoot(s.overshoot))}};
}

nlohmann::json toJson(const MonteCarloResult& r) {
  const auto q = [](const Quantiles& x) {
    return nlohmann::json{{"min", finiteOrNull(x.min)},
                          {"p05", finiteOrNull(x.p05)},
                          {"median", finiteOrNull(x.median)},
                          {"p95", finiteOrNull(x.p95)},
                          {"max", finiteOrNull(x.max)}};
  };
  nlohmann::json cont = nlohmann::json::object(), disc = nlohmann::json::object();
  const double n = static_cast<double>(r.samples);
  for (Spec s : kAllSpecs) {
    cont[specKey(s)] = static_cast<double>(r.meetsContinuous[static_cast<size_t>(s)]) / n;
    disc[specKey(s)] = static_cast<double>(r.meetsDiscrete[static_cast<size_t>(s)]) / n;
  }
  cont["all"] = static_cast<double>(r.allContinuous) / n;
  disc["all"] = static_cast<double>(r.allDiscrete) / n;
  return {{"samples", r.samples},
          {"share_meeting_continuous", cont},
          {"share_meeting_discrete", disc},
          {"share_meeting_all_both", static_cast<double>(r.allBoth) / n},
          {"unstable_continuous", r.unstableContinuous},
          {"unstable_discrete", r.unstableDiscrete},
          {"settling_time_continuous", q(r.settlingContinuous)},
          {"settling_time_discrete", q(r.settlingDiscrete)},
          {"overshoot_percent_stepinfo_continuous", q(r.overshootContinuous)},
          {"overshoot_percent_stepinfo_discrete", q(r.overshootDiscrete)},
          {"peak_control_continuous", q(r.peakControlContinuous)},
          {"peak_control_discrete", q(r.peakControlDiscrete)},
          {"phase_margin_continuous", q(r.phaseMarginContinuous)},
          {"phase_margin_discrete", q(r.phaseMarginDiscrete)},
          {"slowest_plant",
           {{"r1", r.slowest.r1},
            {"r2", r.slowest.r2},
            {"c1", r.slowest.c1},
            {"c2", r.slowest.c2},
            {"settling_time_discrete", finiteOrNull(r.slowestSettling)}}}};
}

namespace {

std::string marginCell(const std::optional<double>& v, double scale, const char* unit, int digits) {
  return v ? fmt(*v * scale, digits) + " " + unit : std::string("inf");
}

nlohmann::json marginsJson(const control::LoopMargins& m) {
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  return {{"phase_margin_deg", opt(m.phaseMarginDeg)}, {"gain_margin_db", opt(m.gainMarginDb)},
          {"delay_margin_s", opt(m.delayMarginS)},     {"gain_crossover_rad_s", m.gainCrossover},
          {"phase_crossover_rad_s", m.phaseCrossover}, {"peak_sensitivity", m.peakSensitivity},
          {"noise_gain_y_to_u", m.noiseGain},          {"stable", m.stable}};
}

}  // namespace

std::string loopMarginsText(const control::RobustMargins& m, double ts, bool corners) {
  const std::string worstName =
      corners ? "worst of the 16 +-20 % corners" : "(no corners: a model)";
  std::string out = "Margins of the sampled loop (ZOH, Ts = " + fmt(ts) + " s, the " +
                    fmt(board::kActuationDelayUs * 1e-3, 4) +
                    "-ms actuation delay; broken at the plant input):\n";
  auto row = [&](const std::string& name, const std::string& a, const std::string& b) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %-34s %-18s %s\n", name.c_str(), a.c_str(), b.c_str());
    out += buf;
  };
  row("", "nominal", corners ? worstName : "");
  row("phase margin", marginCell(m.nominal.phaseMarginDeg, 1, "deg", 3),
      corners ? marginCell(m.worst.phaseMarginDeg, 1, "deg", 3) : "");
  row("gain margin", marginCell(m.nominal.gainMarginDb, 1, "dB", 3),
      corners ? marginCell(m.worst.gainMarginDb, 1, "dB", 3) : "");
  row("delay margin", marginCell(m.nominal.delayMarginS, 1e3, "ms", 4),
      corners ? marginCell(m.worst.delayMarginS, 1e3, "ms", 4) : "");
  row("peak sensitivity |1/(1+L)|", fmt(m.nominal.peakSensitivity, 3),
      corners ? fmt(m.worst.peakSensitivity, 3) : "");
  row("noise gain y -> u at Nyquist", fmt(m.nominal.noiseGain, 3) + " V/V", "");
  const auto shortfalls = control::marginShortfalls(corners ? m.worst : m.nominal, ts);
  if (shortfalls.empty()) {
    out += "  above the floor (45 deg, 6 dB, 2 samples of delay)" +
           std::string(corners ? " at every corner\n" : "\n");
  } else {
    out += "  BELOW the floor of 45 deg, 6 dB, 2 samples of delay" +
           std::string(corners ? " (at a corner)" : "") + ":";
    for (size_t i = 0; i < shortfalls.size(); ++i) out += (i ? "; " : " ") + shortfalls[i];
    out += "\n";
  }
  return out;
}

nlohmann::json toJson(const control::RobustMargins& m, double ts, bool corners) {
  nlohmann::json j = {{"actuation_delay_s", board::kActuationDelayUs * 1e-6},
                      {"nominal", marginsJson(m.nominal)},
                      {"shortfalls", control::marginShortfalls(corners ? m.worst : m.nominal, ts)}};
  if (corners) {
    j["worst_corner"] = marginsJson(m.worst);
    j["worst_corner"]["tolerance_percent"] = 20;
    j["worst_corner"]["corner_of"] = {{"phase_margin", m.worstPhaseCorner},
                                      {"gain_margin", m.worstGainCorner},
                                      {"delay_margin", m.worstDelayCorner}};
  }
  return j;
}

}  // namespace design
}  // namespace lazo
