#include "host/hil/controller_table.hpp"
#include "host/text/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "host/control/state_feedback_design.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/disturbance_options.hpp"
#include "host/text/join.hpp"

namespace lazo {
namespace hil {

// Each kind of the table (firmware/core/controller_kinds.hpp) once; the PI once per anti-windup
// policy ("pi" the seed's, "pi-clamp-state", "pi-conditional").
std::vector<std::string> contenderNames() {
  std::vector<std::string> names;
  for (const auto& kind : record::controllerKindNames()) {
    names.push_back(kind);
    if (record::controllerKindFromName(kind) != core::ControllerKind::kPi) continue;
    for (const auto& policy : record::antiWindupNames()) {
      if (record::antiWindupFromName(policy) != core::AntiWindup::kNone) {
        names.push_back(kind + "-" + policy);
      }
    }
  }
  return names;
}

std::string contenderName(const core::Settings& s) {
  const std::string kind = record::controllerKindName(s.controller.kind);
  if (s.controller.kind != core::ControllerKind::kPi ||
      s.controller.antiWindup == core::AntiWindup::kNone) {
    return kind;
  }
  return kind + "-" + record::antiWindupName(s.controller.antiWindup);
}

Contender contenderNamed(const std::string& name, const core::Settings& image) {
  for (const auto& n : contenderNames()) {
    if (n != name) continue;
    Contender c{name, image};
    const size_t dash = name.find('-');
    const bool piVariant =
        name.compare(0, dash, record::controllerKindName(core::ControllerKind::kPi)) == 0 &&
        dash != std::string::npos;
    c.settings.controller.kind =
        record::controllerKindFromName(piVariant ? name.substr(0, dash) : name);
    if (c.settings.controller.kind == core::ControllerKind::kPi) {
      c.settings.controller.antiWindup =
          piVariant ? record::antiWindupFromName(name.substr(dash + 1)) : core::AntiWindup::kNone;
    }
    return c;
  }
  throw std::invalid_argument("unknown controller '" + name + "' (one of " +
                              text::joined(contenderNames(), ", ") + ")");
}

ContenderRun runContender(const Contender& c, sim::Scenario scenario, const std::string& firmware,
                          control::BoundTable& bounds) {
  scenario.saved = c.settings;
  ContenderRun r{c, runHil(hilConfigFor(scenario, firmware)), {}};
  r.edges = boundedEdges(samplesOf(r.run), bounds);
  return r;
}

std::string formatVersus(const std::vector<ContenderRun>& runs, bool withSeed) {
  std::ostringstream out;
  for (const auto& r : runs) {
    out << r.contender.name << ": " << record::describe(r.contender.settings.controller) << "\n";
  }
  // The basis a clause a line: boundedEdgeBasis() is one string for the JSON.
  std::string basis = boundedEdgeBasis();
  if (withSeed)
    basis += "; the seed's rows: its published figures, its own % of the reference in brackets";
  out << "Edges in simavr, side by side, where\n";
  for (size_t at = 0; at < basis.size();) {
    const size_t end = std::min(basis.find("; ", at), basis.size());
    out << "  " << basis.substr(at, end - at) << "\n";
    at = end + 2;
  }
  if (runs.empty()) return out.str();
  const auto row = [&out](const std::string& who, const std::string& settling,
                          const std::string& ratio, const std::string& final,
                          const std::string& overshoot) {
    char line[240];
    std::snprintf(line, sizeof line, "    %-35s settling %-6s %5s the limit   final %-7s  %s\n",
                  who.c_str(), settling.c_str(), ratio.c_str(), final.c_str(), overshoot.c_str());
    out << line;
  };
  for (size_t k = 0; k < runs[0].edges.size(); ++k) {
    const BoundedEdge& e = runs[0].edges[k];
    const std::string word = sim::overshootWord(e.edge);
    out << "  " << sim::edgeHeading(e.edge) << text::formatted("  bound %.2f s\n", e.bound);
    for (const auto& r : runs) {
      if (k >= r.edges.size()) continue;
      const BoundedEdge& o = r.edges[k];
      if (!o.edge.measured()) {
        out << "    " << r.contender.name << ": " << analysis::unmeasuredText(o.edge) << "\n";
        continue;
      }
      const analysis::EdgeCells c = analysis::edgeCells(o.edge);
      row(r.contender.name, c.settling, ratioText(o), c.finalValue, c.overshoot);
    }
    for (const auto& s :
         withSeed ? sim::seedFiguresFor(e.edge) : std::vector<sim::SeedEdgeFigures>()) {
      std::string os = word + " -";
      if (s.overshootPercent) {
        os = word + text::formatted(" %.2f %%", *s.overshootPercent) +
             text::formatted(" (%.4g %% of ", *s.overshootPercentOfTarget) +
             text::formatted("%.4g V)", e.edge.to);
      }
      const std::string settling = s.settlingTime ? text::formatted("%.1f s", *s.settlingTime)
                                                  : (s.neverSettles ? "never" : "-");
      row(s.source, settling,
          s.settlingTime ? text::formatted("%.2fx", *s.settlingTime / e.bound) : "-",
          s.finalValue ? text::formatted("%.3f V", *s.finalValue) : "-", os);
    }
  }
  return out.str();
}

nlohmann::json versusJson(const std::vector<ContenderRun>& runs) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json edges = nlohmann::json::array();
    for (const auto& e : r.edges) edges.push_back(boundedEdgeJson(e));
    j.push_back({{"name", r.contender.name},
                 {"controller", record::describe(r.contender.settings.controller)},
                 {"settings", record::toJson(r.contender.settings)},
                 {"edges", edges}});
  }
  return {{"basis", boundedEdgeBasis()}, {"runs", j}};
}

namespace {

void worse(TableEdge& t, const std::optional<BoundedEdge>& e, int corner) {
  if (!e) return;
  if (!e->ratio) ++t.cornersNeverSettling;
  const bool first = !t.worst;
  const bool never = !e->ratio, worstNever = t.worst && !t.worst->ratio;
  if (first || (never && !worstNever) || (!never && !worstNever && *e->ratio > *t.worst->ratio)) {
    t.worst = e;
    t.worstCorner = corner;
  }
}

double maxOvershoot(const SteadyEdges& s) {
  double m = 0;
  for (const auto* e : {&s.high, &s.low}) {
    if (*e) m = std::max(m, (*e)->edge.metrics.overshootPercent);
  }
  return m;
}

}  // namespace

namespace {

// The table for one noise sequence.
std::vector<TableRow> tableForSeed(const std::vector<Contender>& contenders,
                                   const sim::Scenario& scenario, const std::string& firmware,
                                   PlantCorners& plants) {
  std::vector<TableRow> rows;
  for (const auto& contender : contenders) {
    TableRow row;
    row.contender = contender;
    const SteadyEdges nominal =
        steadyEdges(runContender(contender, scenario, firmware, plants.nominalBounds).edges);
    row.high.nominal = nominal.high;
    row.low.nominal = nominal.low;
    row.maxOvershootPercent = maxOvershoot(nominal);
    for (size_t i = 0; i < plants.corners.size(); ++i) {
      sim::Scenario s = scenario;
      s.plant = plants.corners[i];
      const SteadyEdges e =
          steadyEdges(runContender(contender, s, firmware, plants.cornerBounds[i]).edges);
      worse(row.high, e.high, int(i));
      worse(row.low, e.low, int(i));
      row.maxOvershootPercent = std::max(row.maxOvershootPercent, maxOvershoot(e));
    }
    rows.push_back(row);
  }
  return rows;
}

double ratioOf(const std::optional<BoundedEdge>& e) {
  return e && e->ratio ? *e->ratio : std::nan("");
}

// One seed's edge into the table's: the worst of each, and the seed's ratios.
void merge(TableEdge& into, const TableEdge& seed, bool first) {
  into.nominalRatios.push_back(ratioOf(seed.nominal));
  into.worstRatios.push_back(ratioOf(seed.worst));
  into.cornersNeverSettling = std::max(into.cornersNeverSettling, seed.cornersNeverSettling);
  const auto larger = [](const std::optional<BoundedEdge>& a, const std::optional<BoundedEdge>& b) {
    if (!a) return false;
    if (!b) return true;
    if (!a->ratio || !b->ratio) return !a->ratio && b->ratio;
    return *a->ratio > *b->ratio;
  };
  if (first || larger(seed.nominal, into.nominal)) into.nominal = seed.nominal;
  if (first || larger(seed.worst, into.worst)) {
    into.worst = seed.worst;
    into.worstCorner = seed.worstCorner;
  }
}

}  // namespace

PlantCorners::PlantCorners(const plant::RcLadder& nominal, double tolerance)
    : corners(control::toleranceCorners(nominal, tolerance)), nominalBounds(nominal.model()) {
  for (const auto& c : corners) cornerBounds.emplace_back(c.model());
}

double medianRatio(std::vector<double> ratios) {
  if (ratios.empty()) return std::nan("");
  for (double& r : ratios) {
    if (std::isnan(r)) r = std::numeric_limits<double>::infinity();
  }
  std::sort(ratios.begin(), ratios.end());
  const size_t n = ratios.size();
  const double m = n % 2 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
  return std::isinf(m) ? std::nan("") : m;
}

std::vector<TableRow> controllerTable(const std::vector<Contender>& contenders,
                                      const sim::Scenario& base, const std::string& firmware,
                                      const TableOptions& options) {
  if (options.seeds < 1 || (options.seeds > 1 && !(options.adcNoiseLsb > 0))) {
    throw std::invalid_argument(
        "--noise-seeds: more than one noise sequence needs noise (--adc-noise): without it every "
        "run "
        "is the same");
  }
  sim::Scenario scenario = base;
  scenario.duration = options.duration;
  scenario.adcNoiseLsb = options.adcNoiseLsb;
  PlantCorners plants(scenario.plant, options.tolerance);
  std::vector<TableRow> rows;
  for (int k = 0; k < options.seeds; ++k) {
    scenario.noiseSeed = base.noiseSeed + uint64_t(k);
    const auto seedRows = tableForSeed(contenders, scenario, firmware, plants);
    if (rows.empty()) rows = seedRows;
    for (size_t i = 0; i < rows.size(); ++i) {
      const bool first = k == 0;
      if (first) rows[i].high = rows[i].low = TableEdge();
      merge(rows[i].high, seedRows[i].high, first);
      merge(rows[i].low, seedRows[i].low, first);
      rows[i].maxOvershootPercent =
          std::max(rows[i].maxOvershootPercent, seedRows[i].maxOvershootPercent);
    }
  }
  return rows;
}

namespace {

std::string cell(const std::optional<BoundedEdge>& e) {
  if (!e) return "-";
  return settlingText(*e) + (e->ratio ? " (" + ratioText(*e) + ")" : "");
}

std::string medianText(const std::vector<double>& ratios) {
  if (ratios.size() < 2) return "";
  const double m = medianRatio(ratios);
  return std::isnan(m) ? " [median never]" : text::formatted(" [median %.2fx]", m);
}

std::string nominalCell(const TableEdge& t) {
  return cell(t.nominal) + medianText(t.nominalRatios);
}

std::string worstCell(const TableEdge& t) {
  if (!t.worst) return "-";
  std::string s = cell(t.worst);
  if (t.cornersNeverSettling > 0) {
    s = "never (" + std::to_string(t.cornersNeverSettling) + " corners)";
  }
  return s + medianText(t.worstRatios);
}

}  // namespace

std::string formatTable(const std::vector<TableRow>& rows, const sim::Scenario& base,
                        const TableOptions& options) {
  std::ostringstream out;
  out << "Controllers on the real .hex in simavr, steady square wave 1 V <-> 3.5 V ("
      << boundedEdgeBasis() << ";\n  nominal: R1 " << base.plant.r1 << " Ohm, R2 " << base.plant.r2
      << " Ohm, C1 " << base.plant.c1 << " F, C2 " << base.plant.c2
      << " F; worst corner: the largest ratio over "
      << "the 16 corners of +-" << options.tolerance * 100 << " % parts"
      << (options.adcNoiseLsb > 0 ? text::formatted("; ADC noise %.3g LSB rms", options.adcNoiseLsb)
                                  : "")
      << (options.seeds > 1 ? "; the worst of " + std::to_string(options.seeds) +
                                  " noise sequences, their median in brackets"
                            : std::string())
      << "):\n";
  if (!base.disturbances.empty()) {
    out << "  disturbances: " << sim::describe(base.disturbances) << "\n";
  }
  if (!rows.empty()) {
    const auto& n = rows[0];
    if (n.high.nominal && n.low.nominal) {
      out << text::formatted("  bounds, nominal: high %.2f s,", n.high.nominal->bound)
          << text::formatted(" low %.2f s\n", n.low.nominal->bound);
    }
  }
  char line[256];
  const char* format = options.seeds > 1 ? "  %-16s %-32s %-32s %-36s %-36s %s\n"
                                         : "  %-16s %-18s %-18s %-22s %-22s %s\n";
  std::snprintf(line, sizeof line, format, "controller", "high, nominal", "low, nominal",
                "high, worst corner", "low, worst corner", "max overshoot");
  out << line;
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, format, r.contender.name.c_str(), nominalCell(r.high).c_str(),
                  nominalCell(r.low).c_str(), worstCell(r.high).c_str(), worstCell(r.low).c_str(),
                  text::formatted("%.2f %%", r.maxOvershootPercent).c_str());
    out << line;
  }
  for (const auto& r : rows) {
    out << "  " << r.contender.name << ": " << record::describe(r.contender.settings.controller)
        << "\n";
  }
  return out.str();
}

namespace {
nlohmann::json ratioJson(double r) {
  return std::isnan(r) ? nlohmann::json() : nlohmann::json(r);
}
}  // namespace

nlohmann::json tableJson(const std::vector<TableRow>& rows, const sim::Scenario& base,
                         const TableOptions& options) {
  const auto corners = control::toleranceCorners(base.plant, options.tolerance);
  const auto edge = [&](const TableEdge& t) {
    nlohmann::json j = {
        {"nominal", t.nominal ? boundedEdgeJson(*t.nominal) : nlohmann::json(nullptr)},
        {"worst_corner", t.worst ? boundedEdgeJson(*t.worst) : nlohmann::json(nullptr)},
        {"corners_never_settling", t.cornersNeverSettling},
        {"median_nominal_ratio", ratioJson(medianRatio(t.nominalRatios))},
        {"median_worst_corner_ratio", ratioJson(medianRatio(t.worstRatios))}};
    if (t.worstCorner >= 0) {
      const auto& c = corners[size_t(t.worstCorner)];
      j["worst_corner_plant"] = {{"r1", c.r1}, {"r2", c.r2}, {"c1", c.c1}, {"c2", c.c2}};
    }
    return j;
  };
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : rows) {
    j.push_back({{"name", r.contender.name},
                 {"controller", record::describe(r.contender.settings.controller)},
                 {"high", edge(r.high)},
                 {"low", edge(r.low)},
                 {"max_overshoot_percent", r.maxOvershootPercent}});
  }
  return {{"basis", boundedEdgeBasis()},
          {"tolerance_relative", options.tolerance},
          {"duration", options.duration},
          {"adc_noise_lsb", options.adcNoiseLsb},
          {"noise_seeds", options.seeds},
          {"plant",
           {{"r1", base.plant.r1},
            {"r2", base.plant.r2},
            {"c1", base.plant.c1},
            {"c2", base.plant.c2}}},
          {"disturbances", sim::toJson(base.disturbances)},
          {"controllers", j}};
}

}  // namespace hil
}  // namespace lazo
