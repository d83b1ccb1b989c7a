#pragma once
/// `lazo doctor`: the first contact with a board. Whether it runs the lazo firmware (which
/// version), its Vcc, the noise on A2 and A1, the switch on pin 7, and the circuit's answer to a
/// short open-loop pulse of u, judged against an RC ladder (host/board/doctor_analysis.hpp); the
/// board is left as it was found (reference source, mode and output, telemetry format).
#include <functional>
#include <string>
#include <vector>

#include "host/board/bench_link.hpp"
#include "host/board/doctor_analysis.hpp"
#include "host/plant/rc_ladder.hpp"

namespace lazo {
namespace board {

struct DoctorRequest {
  std::string port;       ///< for the messages (`lazo flash --port P`)
  plant::RcLadder parts;  ///< the expected ladder (names a missing capacitor)
  double step = 1.0;      ///< V, the pulse's step of u (up, or down near the top)
  double hold = 2.0;      ///< s, the present output held before the step
  double record = 7.0;    ///< s recorded after the step (hold + record <= 10 s)
  std::function<void(const std::string&)> progress;  ///< one line per step
};

struct DoctorResult {
  std::vector<doctor::Finding> findings;
  std::string version, reset, start;  ///< the `#fw` line's fields ("" when not lazo's)
  std::string vcc;                    ///< the `vcc=` field, "" when not reported
  double noiseA2 = -1, noiseA1 = -1;  ///< ADC steps rms; -1: not measured
  std::vector<std::string> switchReads;
  bool pulsed = false;
  std::string fault;  ///< a fault the board latched during the pulse ("rail", ...), "" none
  doctor::PlantAnalysis plant;
  double pulseSeconds = 0;            ///< board s with the loop open
  std::vector<std::string> restored;  ///< the commands that put the board back
  size_t samples = 0;                 ///< telemetry lines received (board time / 0.1 s)
  bool ok() const;
};

/// Runs every step it can: a board that does not run this lazo's firmware ends it after the
/// first finding (with the `lazo flash` command to run). Throws std::runtime_error only when
/// the board stops answering part way (having tried to put it back as it was).
DoctorResult runDoctor(BenchLink& link, const DoctorRequest& request);

}  // namespace board
}  // namespace lazo
