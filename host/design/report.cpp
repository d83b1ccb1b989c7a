#include "host/design/report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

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

}  // namespace design
}  // namespace lazo
