#include "host/plant/disturbances.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "host/text/number_format.hpp"

namespace lazo {
namespace plant {

const char* partName(LadderPart part) {
  switch (part) {
    case LadderPart::kR1:
      return "R1";
    case LadderPart::kC1:
      return "C1";
    case LadderPart::kR2:
      return "R2";
    default:
      return "C2";
  }
}

namespace {

// 100000 -> "100 kOhm", 9.47e-05 -> "94.7 uF": three significant digits with an SI prefix.
std::string withPrefix(double v, const char* unit) {
  static const struct {
    double scale;
    const char* prefix;
  } kPrefixes[] = {{1e6, "M"}, {1e3, "k"}, {1, ""}, {1e-3, "m"}, {1e-6, "u"}, {1e-9, "n"}};
  for (const auto& p : kPrefixes) {
    if (std::fabs(v) >= p.scale * 0.9995 || p.scale == 1e-9) {
      char buf[48];
      std::snprintf(buf, sizeof buf, "%.3g %s%s", v / p.scale, p.prefix, unit);
      return buf;
    }
  }
  return text::formatNumber(v);
}

}  // namespace

std::string Disturbance::describe() const {
  char buf[32];
  switch (kind) {
    case Kind::kLoad:
      return withPrefix(value, "Ohm") + " load across C2";
    case Kind::kInputOffset:
      std::snprintf(buf, sizeof buf, "%+.3g V", value);
      return std::string("input offset ") + buf;
    default:
      return std::string(partName(part)) + " = " +
             withPrefix(value, part == LadderPart::kR1 || part == LadderPart::kR2 ? "Ohm" : "F");
  }
}

std::string Disturbance::kindName() const {
  return kind == Kind::kLoad ? "load" : kind == Kind::kInputOffset ? "input-offset" : "part";
}

lti::StateSpace loadedModel(const RcLadder& ladder, double loadOhm) {
  lti::StateSpace s = ladder.model();
  if (loadOhm > 0) s.a(1, 1) -= 1 / (loadOhm * ladder.c2);
  return s;
}

LadderCondition Disturbances::at(double t, const RcLadder& nominal) const {
  LadderCondition c{nominal, 0, 0};
  for (const auto& e : events) {
    if (e.t > t) break;
    if (e.kind == Disturbance::Kind::kLoad) {
      c.loadOhm = e.value;
    } else if (e.kind == Disturbance::Kind::kInputOffset) {
      c.inputOffset = e.value;
    } else {
      double* parts[] = {&c.ladder.r1, &c.ladder.c1, &c.ladder.r2, &c.ladder.c2};
      *parts[static_cast<int>(e.part)] = e.value;
    }
  }
  return c;
}

PlantSchedule Disturbances::schedule(const RcLadder& nominal) const {
  return schedule(nominal,
                  [](const LadderCondition& c) { return loadedModel(c.ladder, c.loadOhm); });
}

PlantSchedule Disturbances::schedule(const lti::StateSpace& model) const {
  PlantSchedule s(model);
  for (const auto& e : events) {
    if (e.kind != Disturbance::Kind::kInputOffset) {
      throw std::invalid_argument(e.describe() +
                                  ": the plant is a model, not an RC ladder; only an input "
                                  "offset applies to it");
    }
    if (e.t <= 0) {
      s.segments.front().inputOffset = e.value;
    } else {
      s.segments.push_back({e.t, model, e.value});
    }
  }
  return s;
}

}  // namespace plant
}  // namespace lazo
