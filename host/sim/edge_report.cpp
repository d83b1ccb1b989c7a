#include "host/sim/edge_report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/text/number_format.hpp"

namespace lazo {
namespace sim {

namespace {

constexpr auto fmt = &text::formatted;  // a number through a printf format

}  // namespace

std::vector<SeedEdgeFigures> seedFiguresFor(const Edge& edge) {
  if (edge.isStart || !edge.measured() || edge.tLast - edge.t < 5.5) return {};
  std::vector<SeedEdgeFigures> figures;
  if (std::fabs(edge.to - 3.5) < 0.01 && std::fabs(edge.from - 1.0) < 0.01) {
    figures = {
        {"seed Fig. 11 (Simulink, K 1.5996)", 3.4992, 4.1, std::nullopt, std::nullopt, false},
        {"seed Fig. 12 (bench, K 1.88)", 3.52, 4.5, 0.5714, std::nullopt, false}};
  } else if (std::fabs(edge.to - 1.0) < 0.01 && std::fabs(edge.from - 3.5) < 0.01) {
    figures = {
        {"seed Fig. 11 (Simulink, K 1.5996)", 0.9619, std::nullopt, 6.18, std::nullopt, true},
        {"seed Fig. 12 (bench, K 1.88)", 0.93, std::nullopt, 7.0, std::nullopt, false}};
  }
  // The seed's percent of the reference r is |r| / |step| times lazo's percent of the step.
  for (auto& f : figures) {
    if (f.overshootPercentOfTarget) {
      f.overshootPercent =
          *f.overshootPercentOfTarget * std::fabs(edge.to) / std::fabs(edge.to - edge.from);
    }
  }
  return figures;
}

nlohmann::json edgeToJson(const Edge& e, bool withSeed) {
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json j = {
      {"t", e.t},
      {"from", e.from},
      {"to", e.to},
      {"step", e.to - e.from},
      {"direction", e.to < e.from ? "falling" : "rising"},
      {"start", e.isStart},
      {"cut_short", e.cutShort},
      {"interrupted", e.interrupted},
      {"samples", e.last - e.first + 1},
      {"from_rest", e.fromRest},
      {"measured", e.measured()},
      {"not_measured",
       e.measured() ? nlohmann::json(nullptr) : nlohmann::json(analysis::unmeasuredText(e))},
      {"final_value", e.metrics.finalValue},
      {"settling_time", optional(e.metrics.settlingTime)},
      {"settling_band", "2 % of the reference"},
      {"peak", e.metrics.peak},
      {"overshoot", e.metrics.overshoot},
      {"overshoot_percent", e.metrics.overshootPercent},
      {"overshoot_basis", "beyond the reference in the step's direction, % of |to - from|"}};
  // The figures as every report prints them, for the dashboard's page.
  const analysis::EdgeCells cells = analysis::edgeCells(e);
  j["text"] = {
      {"settling", cells.settling}, {"final", cells.finalValue}, {"overshoot", cells.overshoot}};
  nlohmann::json seed = nlohmann::json::array();
  for (const auto& s : withSeed ? seedFiguresFor(e) : std::vector<SeedEdgeFigures>()) {
    seed.push_back({{"source", s.source},
                    {"final_value", optional(s.finalValue)},
                    {"settling_time", optional(s.settlingTime)},
                    {"never_settles", s.neverSettles},
                    {"overshoot_percent", optional(s.overshootPercent)},
                    {"overshoot_percent_of_target", optional(s.overshootPercentOfTarget)}});
  }
  j["seed"] = seed;
  return j;
}

namespace {

void row(std::ostringstream& out, const std::string& who, const std::string& fin,
         const std::string& settle, const std::string& os) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "    %-36s final %-9s settling %-15s %s\n", who.c_str(),
                fin.c_str(), settle.c_str(), os.c_str());
  out << buf;
}

}  // namespace

std::string formatEdgeTable(const std::vector<Edge>& edges, Basis basis,
                            const std::vector<Edge>* other, const std::string& name,
                            const std::string& otherName, bool withSeed) {
  std::ostringstream out;
  out << "Edges (" << analysis::basisText(basis)
      << "; final value: last sample before the next edge;\n"
         "  settling: 2 % band around the new reference; overshoot, undershoot on a falling "
         "edge:\n"
         "  beyond the reference in the step's direction, % of the step;\n"
         "  the seed's figures converted to that basis, its own % of the reference in brackets):\n";
  for (size_t k = 0; k < edges.size(); ++k) {
    const Edge& e = edges[k];
    const std::string word = overshootWord(e);
    out << "  " << edgeHeading(e) << fmt(" (step %+.2f V)\n", e.to - e.from);
    const auto measured = [&out](const std::string& who, const Edge& m) {
      if (!m.measured()) {
        out << "    " << who << ": " << analysis::unmeasuredText(m) << "\n";
        return;
      }
      const analysis::EdgeCells c = analysis::edgeCells(m);
      row(out, who, c.finalValue, c.settling, c.overshoot);
    };
    measured(name, e);
    if (other && k < other->size()) measured(otherName, (*other)[k]);
    for (const auto& s : withSeed ? seedFiguresFor(e) : std::vector<SeedEdgeFigures>()) {
      std::string os = word + " -";
      if (s.overshootPercent) {
        os = word + fmt(" %.2f %%", *s.overshootPercent) +
             fmt(" (seed: %.4g %% of ", *s.overshootPercentOfTarget) + fmt("%.3g V)", e.to);
      }
      row(out, s.source, s.finalValue ? fmt("%.3f V", *s.finalValue) : "-",
          s.neverSettles ? "never (6 s)" : (s.settlingTime ? fmt("%.1f s", *s.settlingTime) : "-"),
          os);
    }
  }
  return out.str();
}

}  // namespace sim
}  // namespace lazo
