#include "host/board/doctor.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "firmware/core/board.hpp"

namespace lazo {
namespace board {

namespace {

using doctor::Finding;
using doctor::Level;

std::string volts(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string flashHint(const std::string& port) {
  return "flash it: lazo flash --port " + port;
}

// The first step: the firmware and its version; false when nothing else can be asked.
bool checkFirmware(BenchLink& link, const DoctorRequest& q, DoctorResult& r, BoardState& state) {
  try {
    link.waitForBoard();
  } catch (const std::runtime_error& e) {
    r.findings.push_back(
        {"firmware", Level::kProblem,
         std::string(e.what()) + ": if it runs another program, " + flashHint(q.port)});
    return false;
  }
  try {
    state = link.state();
  } catch (const std::runtime_error& e) {
    const std::string why = e.what();
    std::string heard;
    for (const auto& line : link.log()) {
      const std::string text = line.substr(line.find('\t') + 1);
      if (text.rfind("> ", 0) == 0 || heard.size() > 60) continue;
      heard += (heard.empty() ? "'" : ", '") + text.substr(0, 40) + "'";
    }
    const bool older = why.find("runs lazo firmware v") != std::string::npos;
    r.findings.push_back({"firmware", Level::kProblem,
                          older ? why.substr(0, why.find(": flash")) + ": " + flashHint(q.port)
                                : "the board talks, but not as the lazo firmware (it sent " +
                                      (heard.empty() ? std::string("nothing whole") : heard) +
                                      " and no state for '?'): " + flashHint(q.port)});
    return false;
  }
  r.version = state.at("fw", "v");
  r.reset = state.at("fw", "reset");
  r.start = state.at("fw", "start");
  r.findings.push_back(
      {"firmware", Level::kOk,
       "the lazo firmware v" + r.version + " runs (reset=" + r.reset + ", start=" + r.start + ")"});
  return true;
}

// `ref switch`'s acknowledgement: the switch's level as the active source.
std::string readSwitch(BenchLink& link) {
  const auto fields = telemetry::replyFields(link.command("ref switch"));
  const auto now = fields.find("now");
  if (now == fields.end()) throw std::runtime_error("the board's '#ok ref' line has no now=");
  return now->second;
}

// A1's noise over 2 s (r follows the potentiometer under `ref pot`).
void checkPot(BenchLink& link, DoctorResult& r) {
  link.command("ref pot");
  link.collect(1);  // the period the source changed in
  const size_t from = link.samples().size();
  link.collect(20);
  std::vector<double> pot;
  for (size_t i = from; i < link.samples().size(); ++i) pot.push_back(link.samples()[i].r);
  r.noiseA1 = doctor::potNoiseLsb(pot);
  r.findings.push_back(doctor::noiseFinding("A1", r.noiseA1));
}

// Records `samples` more samples, reading the switch every second meanwhile (with the loop open
// the reference source does not matter; it is put back after).
void recordReadingSwitch(BenchLink& link, size_t samples, std::vector<std::string>& reads) {
  const size_t target = link.samples().size() + samples;
  const size_t second = size_t(std::lround(1 / kSamplePeriodS));
  while (link.samples().size() < target) {
    // None in the last second: a late answer would keep the loop open past its end.
    if (target - link.samples().size() > second) reads.push_back(readSwitch(link));
    const size_t now = link.samples().size();
    if (now < target) link.collect(std::min(second, target - now));
  }
}

// The samples from index `from` on the board's grid: u carried over a lost line, y NaN there.
doctor::Pulse pulseFrom(const std::vector<telemetry::Record>& s, size_t from) {
  doctor::Pulse p;
  p.ts = kSamplePeriodS;
  if (from >= s.size()) return p;
  const int64_t first = s[from].sample;
  for (size_t i = from; i < s.size(); ++i) {
    while (int64_t(p.y.size()) < s[i].sample - first) {
      p.u.push_back(p.u.empty() ? s[i].u : p.u.back());
      p.y.push_back(std::numeric_limits<double>::quiet_NaN());
    }
    p.u.push_back(s[i].u);
    p.y.push_back(s[i].y);
  }
  return p;
}

// The open loop: the present output held, a step of q.step, the switch read meanwhile, then
// the mode put back (`auto`, or the manual output it had) and the reference source. Returns the
// samples recorded from the hold on.
doctor::Pulse pulse(BenchLink& link, const DoctorRequest& q, const std::string& reference,
                    const std::string& back, DoctorResult& r) {
  if (link.samples().empty()) link.collect(1);
  const double u0 = std::round(link.samples().back().u * 100) / 100;
  const double u1 = u0 + q.step <= 4.0 ? u0 + q.step : u0 - q.step;
  const size_t from = link.samples().size();
  try {
    link.command("u " + volts(u0));
    recordReadingSwitch(link, size_t(std::lround(q.hold / kSamplePeriodS)), r.switchReads);
    link.command("u " + volts(u1));
    recordReadingSwitch(link, size_t(std::lround(q.record / kSamplePeriodS)), r.switchReads);
  } catch (...) {
    for (const std::string& command : {back, reference}) {
      try {
        link.command(command);
      } catch (...) {
        // The first failure is the one to report.
      }
    }
    throw;
  }
  // The loop closed first (bumpless), then the reference source it had: the open loop ends
  // with one answer.
  link.command(back);
  r.pulseSeconds = double(link.samples().size() - from) * kSamplePeriodS;
  link.command(reference);
  r.restored = {back, reference};
  r.pulsed = true;
  return pulseFrom(link.samples(), from);
}

// The reference source as found, as a command: `ref switch|square|pot`, or the fixed volts.
std::string referenceCommand(const BoardState& s) {
  const std::string& src = s.at("ref", "src");
  return "ref " + (src == "fixed" ? s.at("ref", "r") : src);
}

// The first latched fault the board reported in the log from line `from` on ("rail", "still",
// "stuck"), or "".
std::string latchedFault(const std::vector<std::string>& log, size_t from) {
  for (size_t i = from; i < log.size(); ++i) {
    const std::string text = log[i].substr(log[i].find('\t') + 1);
    if (text.rfind("#fault ", 0) != 0) continue;
    const std::string f = telemetry::replyFields(text)["f"];
    if (!f.empty() && f != "none") return f;
  }
  return "";
}

void checkPlant(BenchLink& link, const DoctorRequest& q, const BoardState& before,
                DoctorResult& r) {
  const bool manual = before.at("out", "mode") == "manual";
  const std::string back = manual ? "u " + before.at("out", "u") : "auto";
  const doctor::Pulse p = pulse(link, q, referenceCommand(before), back, r);
  // Since the port opened: a board with this wiring may latch before the pulse, in auto.
  const std::string fault = latchedFault(link.log(), 0);
  if (!fault.empty()) {
    // The supervisor drove u to 0: the pulse shows nothing of the circuit. Put back as found.
    r.fault = fault;
    r.findings.push_back(
        {"plant", Level::kProblem,
         "A2 does not follow the output: the board latched a sensor fault (#fault f=" + fault +
             ": y did not answer u as a ladder must) and drove u to 0: A2 is not on the "
             "circuit, or the PWM does not reach it: check the wire from pin 6 to R1 and the "
             "one from the C2 node to A2"});
    link.command("clear");
    r.restored.push_back("clear");
    return;
  }
  r.plant = doctor::analysePulse(p, q.parts);
  r.noiseA2 = r.plant.noiseLsb > 0 ? r.plant.noiseLsb : doctor::detrendedRmsLsb(p.y);
  r.findings.push_back(doctor::noiseFinding("A2", r.noiseA2));
  for (const auto& f : r.plant.findings) r.findings.push_back(f);
}

// The switch's reads during the pulse, with the states' before and after it when the switch is
// the reference source (their now= is its level), judged before the circuit's findings.
void addSwitchFinding(const BoardState& before, const BoardState& after, DoctorResult& r) {
  if (before.at("ref", "src") == "switch") {
    r.switchReads.insert(r.switchReads.begin(), before.at("ref", "now"));
  }
  if (after.at("ref", "src") == "switch") r.switchReads.push_back(after.at("ref", "now"));
  auto at = r.findings.begin();
  while (at != r.findings.end() && at->step != "noise-a2" && at->step != "plant") ++at;
  r.findings.insert(at, doctor::switchFinding(r.switchReads));
}

void progress(const DoctorRequest& q, const std::string& line) {
  if (q.progress) q.progress(line);
}

}  // namespace

bool DoctorResult::ok() const {
  for (const auto& f : findings) {
    if (f.level == Level::kProblem) return false;
  }
  return true;
}

DoctorResult runDoctor(BenchLink& link, const DoctorRequest& q) {
  DoctorResult r;
  BoardState before;
  progress(q, "1/5 firmware: waiting for the board, then its state ('?')");
  if (!checkFirmware(link, q, r, before)) return r;
  progress(q, "2/5 Vcc: from the state");
  const auto& out = before.lines.at("out");
  r.vcc = out.count("vcc") ? out.at("vcc") : "";
  r.findings.push_back(doctor::vccFinding(r.vcc));
  CheckedTelemetry checked(link, before);
  try {
    progress(q, "3/5 the noise on A1: 2 s of the potentiometer (ref pot)");
    checkPot(link, r);
    progress(q, "4/5 the circuit and the switch: u held, a step, " + volts(q.hold + q.record) +
                    " s with the loop open, the switch read every second");
    checkPlant(link, q, before, r);
  } catch (...) {
    try {
      link.command(referenceCommand(before));
    } catch (...) {
      // The first failure is the one to report.
    }
    throw;
  }
  progress(q, "5/5 the board as it was found: telemetry format, then its state again");
  checked.restore();
  const BoardState after = link.state();
  for (const auto& field : {std::make_pair("out", "mode"), std::make_pair("ref", "src"),
                            std::make_pair("link", "tm")}) {
    if (after.at(field.first, field.second) != before.at(field.first, field.second)) {
      r.findings.push_back({"restore", Level::kProblem,
                            std::string("the board was not left as found: ") + field.second + "=" +
                                after.at(field.first, field.second) + " (was " +
                                before.at(field.first, field.second) + ")"});
    }
  }
  addSwitchFinding(before, after, r);
  r.samples = link.samples().size();
  return r;
}

}  // namespace board
}  // namespace lazo
