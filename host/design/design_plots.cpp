#include "host/design/design_plots.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "host/lti/frequency_response.hpp"
#include "host/lti/root_locus.hpp"
#include "host/lti/simulation.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace design {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v, int digits = 4) {
  return text::formatNumber(v, digits);
}

plot::Series line(std::vector<double> x, std::vector<double> y, const std::string& label,
                  const std::string& style, bool step = false, const std::string& color = "") {
  plot::Series s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.label = label;
  s.style = style;
  s.step = step;
  s.color = color;
  return s;
}

nlohmann::json vline(double x, const std::string& label, const std::string& style = "--") {
  return {{"x", x}, {"label", label}, {"style", style}};
}

nlohmann::json point(double x, double y, const std::string& label, const std::string& marker) {
  return {{"x", x}, {"y", y}, {"label", label}, {"marker", marker}};
}

}  // namespace

void renderAtomically(const plot::Figure& figure, const std::string& path) {
  plot::render(figure, path);  // atomic itself
}

std::string PlotLabels::title(const std::string& title, int seedFigure) const {
  return title + (seed ? " (seed Fig. " + std::to_string(seedFigure) + ")" : "") +
         (subtitle.empty() ? "" : "\n" + subtitle);
}

void plotOpenLoopStep(const lti::TransferFunction& plant, double tEnd, const std::string& path,
                      const PlotLabels& labels) {
  const lti::TimeResponse r = lti::stepResponse(plant, tEnd, tEnd / 4000);
  analysis::StepMetricsOptions o;
  o.basis = analysis::SettlingBand::kFinalValue;
  o.interpolate = true;
  const double dc = plant.dcGain();
  const auto m = analysis::stepMetrics(r.t, r.output(), 0, 0, std::isfinite(dc) ? dc : 1, o);
  plot::Figure f;
  f.title = labels.title("Open-loop step response", 4);
  plot::Panel p = plot::makePanel("amplitude", "t (s)", "");
  p.series.push_back(line(r.t, std::vector<double>(r.t.size(), 1.0), "reference r(t)", "r--"));
  p.series.push_back(line(r.t, r.output(), "output y(t)", "b-"));
  // The band the settling time is measured in: 2 % of the final value.
  const double half = o.band * std::fabs(m.finalValue);
  p.bands.push_back({{"y0", m.finalValue - half},
                     {"y1", m.finalValue + half},
                     {"label", fmt(100 * o.band) + " % band of the final value"}});
  if (m.settlingTime) {
    p.vlines.push_back(vline(*m.settlingTime, "2 % settling " + fmt(*m.settlingTime) + " s"));
  }
  if (m.riseTime) p.title = "rise time (10-90 %) " + fmt(*m.riseTime) + " s";
  f.panels.push_back(p);
  renderAtomically(f, path);
}

void plotBode(const lti::TransferFunction& loop, const std::string& title, const std::string& path,
              const lti::TransferFunction* second, const std::string& symbol) {
  const auto nameOf = [&](const lti::TransferFunction& g) {
    return symbol + (g.isDiscrete() ? "(e^jwT)" : "(jw)");
  };
  const std::vector<double> w = lti::frequencyGrid(loop, 800);
  const lti::BodeData b = lti::bode(loop, w);
  const lti::Margins m = lti::margins(loop);
  plot::Figure f;
  f.title = title;
  f.height = 6.4;
  plot::Panel mag = plot::makePanel("magnitude (dB)", "", ""),
              ph = plot::makePanel("phase (deg)", "w (rad/s)", "");
  mag.xscale = ph.xscale = "log";
  const std::string name = nameOf(loop);
  mag.series.push_back(line(b.w, b.magnitudeDb, name, "b-"));
  ph.series.push_back(line(b.w, b.phaseDeg, name, "b-"));
  if (second) {
    std::vector<double> w2;
    for (double x : w) {
      if (!second->isDiscrete() || x <= kPi / second->ts) w2.push_back(x);
    }
    const lti::BodeData b2 = lti::bode(*second, w2);
    const std::string n2 = nameOf(*second);
    mag.series.push_back(line(b2.w, b2.magnitudeDb, n2, "g--"));
    ph.series.push_back(line(b2.w, b2.phaseDeg, n2, "g--"));
  }
  mag.hlines.push_back({{"y", 0}, {"label", ""}, {"style", ":"}});
  ph.hlines.push_back({{"y", -180}, {"label", ""}, {"style", ":"}});
  // Margins of each loop drawn: the primary in full, the overlay as points.
  const auto mark = [&](const lti::Margins& mm, const std::string& who, bool primary) {
    if (mm.gainCrossover && mm.phaseMargin) {
      const double wc = *mm.gainCrossover;
      if (primary) {
        mag.vlines.push_back(vline(wc, "gain crossover " + fmt(wc) + " rad/s"));
        ph.vlines.push_back(vline(wc, ""));
      }
      ph.points.push_back(
          point(wc, -180 + *mm.phaseMargin,
                who + "PM " + fmt(*mm.phaseMargin) + " deg at " + fmt(wc) + " rad/s",
                primary ? "o" : "^"));
    }
    if (mm.gainMargin) {
      const double wp = *mm.phaseCrossover;
      mag.points.push_back(
          point(wp, -*mm.gainMarginDb,
                who + "GM " + fmt(*mm.gainMarginDb) + " dB at " + fmt(wp) + " rad/s",
                primary ? "s" : "v"));
      if (primary) ph.vlines.push_back(vline(wp, "phase crossover " + fmt(wp) + " rad/s", "-."));
    }
  };
  const bool two = second != nullptr;
  mark(m, two ? name + ": " : "", true);
  std::string noCrossing;
  if (!m.gainMargin) noCrossing = name + ": GM infinite (the phase never crosses -180 deg)";
  if (second) {
    const lti::Margins m2 = lti::margins(*second);
    const std::string n2 = nameOf(*second);
    mark(m2, n2 + ": ", false);
    if (!m2.gainMargin) {
      noCrossing += (noCrossing.empty() ? "" : "; ") + n2 + ": GM infinite";
    }
  }
  mag.title = noCrossing;
  if (loop.isDiscrete()) mag.vlines.push_back(vline(kPi / loop.ts, "Nyquist", ":"));
  f.panels.push_back(mag);
  f.panels.push_back(ph);
  renderAtomically(f, path);
}

void plotRootLocus(const Design& design, const std::string& path, const PlotLabels& labels) {
  const lti::TransferFunction unit =
      lti::series(PiController{1.0, design.controller.zero}.continuous(), design.plant);
  const lti::RootLocus locus = lti::rootLocus(unit);
  const std::vector<std::complex<double>> chosen =
      lti::closedLoopPoles(unit, design.controller.gain);
  double scale = 1;
  for (Eigen::Index i = 0; i < locus.openLoopPoles.size(); ++i) {
    scale = std::max(scale, std::abs(locus.openLoopPoles(i)));
  }
  for (const auto& p : chosen) scale = std::max(scale, std::abs(p));
  const double sigma = sigmaForSettling(design.specs.settlingTime);
  scale = std::max(scale, 1.2 * sigma);
  const double zeta = dampingForOvershoot(design.specs.overshoot);
  const double theta = std::acos(zeta);

  plot::Figure f;
  f.title = labels.title("Root locus of K (s + " + fmt(design.controller.zero) + ")/s P(s)", 6);
  f.height = 6;
  f.width = 8;
  plot::Panel p = plot::makePanel("Im s (rad/s)", "Re s (1/s)", "");
  bool labelled = false;
  for (const auto& branch : locus.branches) {
    plot::Series s;
    for (const auto& z : branch) {
      s.x.push_back(z.real());
      s.y.push_back(z.imag());
    }
    s.style = "b-";
    s.label = labelled ? "" : "locus (K from 0)";
    labelled = true;
    p.series.push_back(s);
  }
  // Spec region: Re s < -sigma (settling), inside the zeta rays (overshoot).
  p.vlines.push_back(vline(-sigma, "Re s = -" + fmt(sigma) + " (2 % settling " +
                                       fmt(design.specs.settlingTime) + " s)"));
  const double r = 1.5 * scale;
  const plot::Series up = line({0, -r * std::cos(theta)}, {0, r * std::sin(theta)},
                               "zeta = " + fmt(zeta) + " (" + fmt(100 * design.specs.overshoot) +
                                   " % overshoot, " + fmt(theta * 180 / kPi) + " deg)",
                               "k--");
  const plot::Series down = line({0, -r * std::cos(theta)}, {0, -r * std::sin(theta)}, "", "k--");
  p.series.push_back(up);
  p.series.push_back(down);
  for (Eigen::Index i = 0; i < locus.openLoopPoles.size(); ++i) {
    p.points.push_back(point(locus.openLoopPoles(i).real(), locus.openLoopPoles(i).imag(),
                             i == 0 ? "open-loop poles" : "", "kx"));
  }
  for (size_t i = 0; i < chosen.size(); ++i) {
    p.points.push_back(point(chosen[i].real(), chosen[i].imag(),
                             i == 0 ? "closed loop, K = " + fmt(design.controller.gain) : "",
                             "rs"));
  }
  // Drawn after the closed-loop poles: the cancelled pole's closed-loop pole sits on the zero.
  for (Eigen::Index i = 0; i < locus.openLoopZeros.size(); ++i) {
    p.points.push_back(point(locus.openLoopZeros(i).real(), locus.openLoopZeros(i).imag(),
                             i == 0 ? "open-loop zeros" : "", "ko"));
  }
  p.extra = {{"xlim", {-1.3 * scale, 0.3 * scale}}, {"ylim", {-0.8 * scale, 0.8 * scale}}};
  f.panels.push_back(p);
  renderAtomically(f, path);
}

void plotClosedLoopStep(const Design& design, Domain domain, const std::string& path,
                        const PlotLabels& labels) {
  const EvaluationOptions& ev = design.options.evaluation;
  LoopResponse cont, disc;
  const LoopMetrics mc =
      evaluate(design.plant, design.controller, design.specs, Domain::kContinuous, ev, &cont);
  LoopMetrics m = mc;
  if (domain == Domain::kDiscrete)
    m = evaluateDiscrete(design.plant, design.cz, design.specs, ev, &disc);
  const LoopResponse& r = domain == Domain::kDiscrete ? disc : cont;
  const double a = design.specs.stepAmplitude;

  plot::Figure f;
  f.title =
      domain == Domain::kDiscrete
          ? labels.title(
                "Closed loop, discrete controller at " + fmt(ev.ts) + " s, continuous plant", 9)
          : labels.title("Closed loop, continuous controller and plant", 7);
  f.height = 6.4;
  plot::Panel py = plot::makePanel("y (V)", "", ""), pu = plot::makePanel("u (V)", "t (s)", "");
  py.series.push_back(line(r.t, std::vector<double>(r.t.size(), a), "reference r(t)", "r--"));
  if (domain == Domain::kDiscrete) {
    py.series.push_back(line(cont.t, cont.y, "y(t), continuous controller", "--", false, "gray"));
    py.series.push_back(line(r.t, r.y, "y(t), discrete controller", "b-"));
    py.series.push_back(line(r.tk, r.yk, "y(k) samples", "b."));
    pu.series.push_back(line(r.tk, r.uk, "u(k)", "g-", true));
  } else {
    py.series.push_back(line(r.t, r.y, "y(t)", "b-"));
    pu.series.push_back(line(r.t, r.u, "u(t)", "g-"));
  }
  const double yf = m.step.finalValue;
  // The step starts from 0, so the final-value band and the |yf - yi| band coincide.
  const double half = design.specs.band * std::fabs(yf);
  py.bands.push_back(
      {{"y0", yf - half}, {"y1", yf + half}, {"label", fmt(100 * design.specs.band) + " % band"}});
  if (m.step.settlingTime) {
    const double ts = *m.step.settlingTime;
    py.vlines.push_back(vline(ts, "t_s = " + fmt(ts, 3) + " s"));
  }
  if (m.overshootPercentStepinfo > 1e-6) {
    py.points.push_back(point(m.step.peakTime, m.step.peak,
                              "peak: overshoot " + fmt(m.overshootPercentStepinfo, 3) + " %",
                              "ro"));
  } else {
    py.title = "no overshoot";
  }
  // The window runs until the slow cancelled mode has died out; show the part that matters.
  const double settled = m.step.settlingTime ? *m.step.settlingTime : design.specs.settlingTime;
  const double view = std::min(r.t.back(), std::max(2 * design.specs.settlingTime, 1.5 * settled));
  py.extra = {{"xlim", {0.0, view}}};
  pu.points.push_back(
      point(m.peakControlTime, m.peakControl, "peak u = " + fmt(m.peakControl) + " V", "ko"));
  if (domain == Domain::kDiscrete) {
    pu.hlines.push_back({{"y", ev.uMax}, {"label", "actuator limits"}, {"style", ":"}});
    pu.hlines.push_back({{"y", ev.uMin}, {"label", ""}, {"style", ":"}});
  }
  f.panels.push_back(py);
  f.panels.push_back(pu);
  renderAtomically(f, path);
}

}  // namespace design
}  // namespace lazo
