#pragma once
/// Disturbances of a run, the one model of them for every simulation (host-native, simavr, the
/// design's prediction): timed events on the RC ladder, each from its time to the end of the run.
///   load R@T          a resistor R from the output node (across C2) to ground
///   input offset V@T  V added to the plant's input after the PWM (u + V drives R1)
///   part NAME=X@T     R1, C1, R2 or C2 becomes X; the capacitor voltages carry over
/// A later event of the same kind (and part) replaces an earlier one.
#include <string>
#include <vector>

#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace plant {

enum class LadderPart { kR1, kC1, kR2, kC2 };
/// "R1", "C1", "R2", "C2".
const char* partName(LadderPart part);

struct Disturbance {
  enum class Kind { kLoad, kInputOffset, kPart };
  Kind kind = Kind::kLoad;
  double t = 0;      ///< s from the first sample
  double value = 0;  ///< Ohm (load), V (offset), Ohm or F (part)
  LadderPart part = LadderPart::kR1;
  /// "100 kOhm load across C2", "input offset +0.2 V", "R1 = 22 kOhm".
  std::string describe() const;
  /// "load", "input-offset", "part" (the JSON's kind).
  std::string kindName() const;
};

/// The circuit in force at some time: the ladder's parts, a load across C2 (0: none), and the
/// input offset.
struct LadderCondition {
  RcLadder ladder;
  double loadOhm = 0;
  double inputOffset = 0;
};

/// The ladder's model with a load across C2 (loadOhm 0: none): C2 dv2/dt gains -v2/R_load.
lti::StateSpace loadedModel(const RcLadder& ladder, double loadOhm);

struct Disturbances {
  std::vector<Disturbance> events;  ///< in time order
  bool empty() const { return events.empty(); }
  /// The circuit at t (events at or before t applied over `nominal`).
  LadderCondition at(double t, const RcLadder& nominal) const;
  /// The schedule of a run: one segment from 0, and one from each event's time, each model made
  /// by `model` from the condition then (the scenario's wiring goes there).
  template <class Model>
  PlantSchedule schedule(const RcLadder& nominal, Model&& model) const {
    PlantSchedule s;
    s.segments.push_back({0.0, model(at(0, nominal)), at(0, nominal).inputOffset});
    for (const auto& e : events) {
      if (e.t <= 0) continue;
      const LadderCondition c = at(e.t, nominal);
      s.segments.push_back({e.t, model(c), c.inputOffset});
    }
    return s;
  }
  /// The schedule of the ladder as drawn (no wiring mistake).
  PlantSchedule schedule(const RcLadder& nominal) const;
  /// The schedule of any SISO model: input offsets only (a load or a part needs the ladder's
  /// circuit); throws std::invalid_argument naming the first event it cannot apply.
  PlantSchedule schedule(const lti::StateSpace& model) const;
};

}  // namespace plant
}  // namespace lazo
