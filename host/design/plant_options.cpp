#include "host/design/plant_options.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "host/cli/options.hpp"
#include "host/design/monte_carlo.hpp"
#include "host/plant/plant_file.hpp"

namespace lazo {
namespace design {

void addPlantOptions(CLI::App& app, PlantOptions& o) {
  cli::addLadderParts(app, o.rc.r1, o.rc.r2, o.rc.c1, o.rc.c2, o.components);
  // Split here, not by CLI11, which drops empty items: "1,,2" must not become 1, 2.
  const auto coefficients = [](const std::string& name, std::vector<double>& out) {
    return [name, &out](const std::vector<std::string>& words) {
      out.clear();
      for (const std::string& word : words) {
        size_t start = 0;
        for (;;) {
          const size_t comma = word.find(',', start);
          const std::string item = word.substr(start, comma - start);
          const auto v = cli::parseNumber(item);
          if (item.empty()) {
            throw CLI::ValidationError(name, "an empty item in '" + word +
                                                 "': coefficients are separated by single commas");
          }
          if (!v || !(std::fabs(*v) <= plant::kMaxCoefficientMagnitude)) {
            throw CLI::ValidationError(name, "'" + item + "' is not a number in -1e12..1e12");
          }
          out.push_back(*v);
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
      }
      if (out.size() > plant::kMaxCoefficients) {
        throw CLI::ValidationError(
            name, "at most " + std::to_string(plant::kMaxCoefficients) + " coefficients");
      }
    };
  };
  app.add_option_function<std::vector<std::string>>(
         "--num", coefficients("--num", o.num),
         "plant numerator instead of the ladder: comma-separated, descending powers of s")
      ->expected(1, int(plant::kMaxCoefficients));
  app.add_option_function<std::vector<std::string>>(
         "--den", coefficients("--den", o.den),
         "plant denominator, comma-separated, descending powers of s")
      ->expected(1, int(plant::kMaxCoefficients));
  app.add_option("--plant", o.file,
                 "plant model JSON instead of the ladder: the output of `lazo step-test` (its "
                 "model's num/den) or of `lazo identify --json` (its chen K, T1, T2, T3)")
      ->check(cli::inputFile());
}

PlantChoice resolvePlant(const PlantOptions& o) {
  bool anyComponent = false;
  for (auto* c : o.components) anyComponent = anyComponent || (c && c->count() > 0);
  PlantChoice p;
  if (!o.file.empty()) {
    if (anyComponent || !o.num.empty() || !o.den.empty()) {
      throw std::invalid_argument(
          "give one plant: --plant, the components (--r1 ...) or --num/--den");
    }
    PlantOptions fromFile;
    try {
      const plant::PlantModel m = plant::readPlantModel(o.file);
      fromFile.num = m.num;
      fromFile.den = m.den;
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--plant: ") + e.what());
    }
    p = resolvePlant(fromFile);
    p.description = "model from " + o.file;
    return p;
  }
  if (!o.num.empty() || !o.den.empty()) {
    if (anyComponent) {
      throw std::invalid_argument("give either the components (--r1 ...) or a TF (--num/--den)");
    }
    if (o.num.empty() || o.den.empty()) {
      throw std::invalid_argument("a TF needs both --num and --den");
    }
    if (o.den.front() == 0) {
      throw std::invalid_argument(
          "--den: the leading coefficient is zero; drop it (the first coefficient multiplies the "
          "highest power of s)");
    }
    if (o.num.front() == 0 && o.num.size() > 1) {
      throw std::invalid_argument("--num: the leading coefficient is zero; drop it");
    }
    if (o.num.size() > o.den.size()) {
      throw std::invalid_argument("the TF is improper (numerator degree " +
                                  std::to_string(o.num.size() - 1) + " > denominator degree " +
                                  std::to_string(o.den.size() - 1) +
                                  "): a physical plant needs deg num <= deg den");
    }
    p.tf = lti::TransferFunction::fromCoefficients(o.num, o.den);
    p.description = "TF by coefficients (--num/--den)";
    return p;
  }
  o.rc.validate();
  p.ladder = o.rc;
  p.tf = ladderTransferFunction(o.rc);
  std::ostringstream d;
  d << "RC ladder R1 = " << o.rc.r1 << " Ohm, R2 = " << o.rc.r2 << " Ohm, C1 = " << o.rc.c1 * 1e6
    << " uF, C2 = " << o.rc.c2 * 1e6 << " uF";
  p.description = d.str();
  p.seedNominal = o.rc == plant::RcLadder();
  return p;
}

plant::RcLadder ladderOf(const PlantChoice& p, const std::string& what, std::string* note) {
  if (note) note->clear();
  if (p.ladder) return *p.ladder;
  plant::PlantModel model;
  model.num.assign(p.tf.num.data(), p.tf.num.data() + p.tf.num.size());
  model.den.assign(p.tf.den.data(), p.tf.den.data() + p.tf.den.size());
  try {
    const plant::EquivalentLadder e = plant::equivalentLadder(model);
    if (note) *note = e.describe();
    return e.ladder;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + " works on an RC ladder: " + e.what());
  }
}

}  // namespace design
}  // namespace lazo
