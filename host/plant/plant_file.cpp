#include "host/plant/plant_file.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "host/io/json_file.hpp"

namespace lazo {
namespace plant {

PlantModel readPlantModel(const std::string& path) {
  const nlohmann::json j = io::readJsonFile(path);
  if (!j.is_object()) throw std::invalid_argument(path + " is not a JSON object");
  PlantModel m;
  try {
    if (j.contains("model")) {
      m.num = j.at("model").at("num").get<std::vector<double>>();
      m.den = j.at("model").at("den").get<std::vector<double>>();
    } else if (j.contains("chen")) {
      const auto& c = j.at("chen");
      const double k = c.at("K"), t1 = c.at("T1"), t2 = c.at("T2"), t3 = c.at("T3");
      m.num = {k * t3, k};
      m.den = {t1 * t2, t1 + t2, 1.0};
    } else {
      m.num = j.at("num").get<std::vector<double>>();
      m.den = j.at("den").get<std::vector<double>>();
    }
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(path +
                                " holds no model (model.num/den, chen K T1 T2 T3, or num/den)");
  }
  for (const auto* v : {&m.num, &m.den}) {
    const char* name = v == &m.num ? "num" : "den";
    if (v->empty()) throw std::invalid_argument(path + ": the model's " + name + " is empty");
    if (v->size() > kMaxCoefficients) {
      throw std::invalid_argument(path + ": the model's " + name + " has " +
                                  std::to_string(v->size()) + " coefficients, more than the " +
                                  std::to_string(kMaxCoefficients) + " allowed");
    }
    for (double x : *v) {
      if (!std::isfinite(x)) throw std::invalid_argument(path + ": a non-finite " + name);
      if (!(std::fabs(x) <= kMaxCoefficientMagnitude)) {
        throw std::invalid_argument(path + ": a coefficient of the model's " + name +
                                    " outside -1e12..1e12");
      }
    }
  }
  while (m.num.size() > 1 && m.num.front() == 0) m.num.erase(m.num.begin());
  if (m.num.front() == 0) throw std::invalid_argument(path + ": the model's num is zero (no gain)");
  if (m.den.front() == 0) {
    throw std::invalid_argument(path +
                                ": the model's den has a zero leading coefficient (for "
                                "chen: T1 T2 = 0)");
  }
  if (m.num.size() > m.den.size()) {
    throw std::invalid_argument(path + ": the model is improper (more zeros than poles)");
  }
  return m;
}

EquivalentLadder equivalentLadder(const PlantModel& model) {
  std::vector<double> num = model.num;
  while (num.size() > 1 && num.front() == 0) num.erase(num.begin());
  const std::vector<double>& den = model.den;
  if (den.size() != 3 || den.back() == 0 || num.empty() || num.size() > 2 || num.back() == 0) {
    throw std::invalid_argument(
        "an RC ladder stands only for a second-order model with two real poles, no pole at 0 and "
        "at most one zero (this one: " +
        std::to_string(num.size() - 1) + " zeros, " + std::to_string(den.size() - 1) + " poles)");
  }
  EquivalentLadder e;
  e.ladder = ladderWithDenominator(den[0] / den[2], den[1] / den[2]);
  e.gain = num.back() / den[2];
  e.t3 = num.size() == 2 ? num[0] / num[1] : 0.0;
  return e;
}

std::string EquivalentLadder::describe() const {
  std::ostringstream o;
  o << std::setprecision(4) << "the RC ladder with the model's poles, R1 = " << ladder.r1
    << " Ohm, R2 = " << ladder.r2 << " Ohm, C1 = " << ladder.c1 * 1e6
    << " uF, C2 = " << ladder.c2 * 1e6 << " uF (R1 C1 = R2 C2; its inner node is a model state)";
  const bool otherGain = std::fabs(gain - 1) > 1e-9;
  if (otherGain || t3 != 0) {
    o << "; a ladder's DC gain is 1 and it has no zero: left out the model's";
    if (otherGain) o << " gain " << gain;
    if (otherGain && t3 != 0) o << " and";
    if (t3 != 0) o << " zero at " << -1 / t3 << " 1/s (T3 = " << t3 << " s)";
  }
  return o.str();
}

}  // namespace plant
}  // namespace lazo
