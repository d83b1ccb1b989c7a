// Every command on bad input, table-driven: nan, inf, negative, zero, tiny, huge and garbage
// numbers, special files (devices, folders, links, oversize), damaged firmware images, outputs
// that must not be written, and usage errors. Each case runs `lazo` in a fresh folder with a few
// fixtures and asserts: exit 1 (2 for a usage error), exactly one line on stderr, no file created
// or changed. The checks run before any simulation, so every case ends after parsing; a 60-s
// alarm only guards against a hang.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef LAZO_EXE
#error "LAZO_EXE names the lazo executable"
#endif

namespace {

namespace fs = std::filesystem;

struct Case {
  std::vector<std::string> args;
  int exitCode = 1;
  std::string names = {};  // what the line must name (the option of a bad number), if anything
};

std::ostream& operator<<(std::ostream& out, const Case& c) {
  out << "lazo";
  for (const auto& a : c.args) out << " '" << a << "'";
  return out;
}

// What a number option may not take. Kinds name which of the signed/zero/extreme values are out.
enum Kind {
  kPositive,     // a component, a step, a duration: -1, 0, 1e-300 and 1e300 are all bad
  kNonNegative,  // a time or a noise level: -1 and 1e300 are bad, 0 is fine
  kSigned,       // a voltage, a level: only the extremes are bad
  kCount,        // an integer count: -1, 0 (where 0 means nothing), 1.5, 1e300
  kAnyInteger,   // a seed: only garbage
};

struct NumberOption {
  std::vector<std::string> command;  // e.g. {"motor", "speed"}
  std::string option;
  Kind kind;
  std::vector<std::string> extra = {};  // to reach the option's check (e.g. --tolerance)
};

const std::vector<std::string> kGarbage = {"nan", "inf", "-inf", "abc", "0x1p3", "1e999", " 5"};

std::vector<std::string> badValues(Kind kind) {
  std::vector<std::string> v;
  switch (kind) {
    case kPositive:
      v = {"-1", "0", "1e-300", "1e300"};
      break;
    case kNonNegative:
      v = {"-1", "1e300"};
      break;
    case kSigned:
      v = {"1e300", "-1e300"};
      break;
    case kCount:
      v = {"-1", "1.5", "1e300", "99999999999999999999"};
      break;
    case kAnyInteger:
      v = {"1.5", "-1"};
      break;
  }
  for (const auto& g : kGarbage) {
    if (kind == kCount || kind == kAnyInteger) {
      if (g == "0x1p3" || g == "1e999" || g == " 5") continue;  // covered by the number cases
    }
    v.push_back(g);
  }
  return v;
}

std::vector<NumberOption> numberOptions() {
  const std::vector<std::string> sim = {"sim", "--no-plot"};
  std::vector<NumberOption> o;
  // sim and hil share the scenario options; hil is checked on a subset (same code).
  for (const char* opt : {"--duration", "--r1", "--r2", "--c1", "--c2"}) {
    o.push_back({sim, opt, kPositive});
  }
  for (const char* opt : {"--v1", "--v2"}) o.push_back({sim, opt, kSigned});
  o.push_back({sim, "--adc-noise", kNonNegative});
  o.push_back({sim, "--reset-at", kNonNegative});
  o.push_back({sim, "--gain", kPositive});
  o.push_back({sim, "--zero", kNonNegative});
  o.push_back({sim, "--edge-threshold", kPositive});
  o.push_back({sim, "--noise-seed", kAnyInteger});
  const std::vector<std::string> hil = {"hil", "--no-plot"};
  for (const char* opt : {"--duration", "--r1", "--c2", "--silence-limit", "--pace"}) {
    o.push_back({hil, opt, kPositive});
  }
  o.push_back({hil, "--v2", kSigned});
  // model and design
  for (const char* opt : {"--r1", "--c1", "--tend", "--ts"})
    o.push_back({{"model"}, opt, kPositive});
  for (const char* opt : {"--umin", "--ulimit"}) o.push_back({{"model"}, opt, kSigned});
  for (const char* opt : {"--r2", "--c2", "--settling", "--peak-control", "--step", "--band",
                          "--ts", "--gain", "--continuous-zero", "--experiment-duration"}) {
    o.push_back({{"design"}, opt, kPositive});
  }
  for (const char* opt : {"--overshoot", "--pm", "--gm"}) {
    o.push_back({{"design"}, opt, kNonNegative});
  }
  o.push_back({{"design"}, "--tolerance", kPositive});
  o.push_back({{"design"}, "--samples", kCount, {"--tolerance", "5"}});
  o.push_back({{"design"}, "--threads", kCount, {"--tolerance", "5"}});
  for (const char* opt : {"--q2", "--r", "--wd", "--v"}) {
    o.push_back({{"design", "--controller", "state-feedback"}, opt, kPositive});
  }
  o.push_back({{"design", "--controller", "state-feedback"}, "--noise-lsb", kNonNegative});
  o.push_back({{"design", "--controller", "state-feedback"}, "--adc-average", kCount});
  o.push_back({{"design", "--controller", "state-feedback"}, "--evaluations", kCount});
  // seed 000
  for (const char* opt : {"--r", "--l", "--c", "--half-period", "--duration", "--h", "--log-dt",
                          "--log-duration", "--log-period"}) {
    o.push_back({{"rlc"}, opt, kPositive});
  }
  o.push_back({{"rlc"}, "--amplitude", kSigned});
  o.push_back({{"rlc"}, "--noise-v", kNonNegative});
  o.push_back({{"rlc"}, "--noise-seed", kAnyInteger});
  for (const char* opt : {"--ra", "--la", "--j", "--h", "--duration", "--vmax", "--band"}) {
    o.push_back({{"motor", "speed"}, opt, kPositive});
  }
  o.push_back({{"motor", "speed"}, "--kp", kNonNegative});
  o.push_back({{"motor", "speed"}, "--wref", kSigned});
  for (const char* opt : {"--duration", "--dt"}) {
    o.push_back({{"motor", "log", "--out", "m.csv"}, opt, kPositive});
  }
  o.push_back({{"motor", "log", "--out", "m.csv"}, "--noise", kNonNegative});
  o.push_back({{"motor", "log", "--out", "m.csv"}, "--va", kSigned});
  for (const char* opt : {"--ts", "--duration", "--vmax", "--euler-step"}) {
    o.push_back({{"motor", "angle"}, opt, kPositive});
  }
  o.push_back({{"motor", "angle"}, "--kp", kNonNegative});
  o.push_back({{"motor", "identify", "--log", "log.csv"}, "--km", kPositive});
  o.push_back({{"motor", "identify", "--log", "log.csv"}, "--smooth", kCount});
  for (const char* opt : {"--t1", "--r1", "--ladder-dt", "--ladder-duration"}) {
    o.push_back({{"identify", "--log", "log.csv"}, opt, kPositive});
  }
  o.push_back({{"identify", "--log", "log.csv"}, "--max-rms", kNonNegative});
  o.push_back({{"identify", "--log", "log.csv"}, "--input-tolerance", kNonNegative});
  o.push_back({{"identify", "--log", "log.csv"}, "--step", kCount});
  // board workflow
  o.push_back({{"compare", "log.csv", "--no-plot"}, "--r1", kPositive});
  o.push_back({{"compare", "log.csv", "--no-plot"}, "--edge-threshold", kPositive});
  o.push_back({{"compare", "log.csv", "--no-plot"}, "--v1", kSigned});
  o.push_back({{"monitor", "--port", "/nonexistent/tty"}, "--duration", kPositive});
  o.push_back({{"monitor", "--port", "/nonexistent/tty"}, "--baud", kCount});
  o.push_back({{"monitor", "--port", "/nonexistent/tty"}, "--lines", kCount});
  o.push_back({{"monitor", "--port", "/nonexistent/tty"}, "--edge-threshold", kPositive});
  o.push_back({{"flash", "--dry-run", "--port", "/dev/null"}, "--baud", kCount});
  o.push_back({{"dashboard", "--sim"}, "--pace", kPositive});
  o.push_back({{"dashboard", "--sim"}, "--window", kPositive});
  o.push_back({{"dashboard", "--port", "/nonexistent/tty"}, "--baud", kCount});
  // The bench link's commands: refused at parsing, before the port opens (a UNO resets then).
  const std::vector<std::string> tune = {"tune", "--port", "/nonexistent/tty"};
  o.push_back({tune, "--gain", kPositive});
  o.push_back({tune, "--zero", kSigned});
  o.push_back({tune, "--timeout", kPositive});
  o.push_back({tune, "--baud", kCount});
  const std::vector<std::string> step = {"step-test", "--port", "/nonexistent/tty"};
  o.push_back({step, "--from", kSigned, {"--to", "4"}});
  o.push_back({step, "--to", kSigned, {"--from", "1"}});
  for (const char* opt : {"--settle", "--max-hold", "--timeout"}) {
    o.push_back({step, opt, kPositive, {"--from", "1", "--to", "4"}});
  }
  o.push_back({step, "--record", kPositive, {"--from", "1", "--to", "4"}});
  o.push_back({step, "--baud", kCount, {"--from", "1", "--to", "4"}});
  const std::vector<std::string> doctor = {"doctor", "--port", "/nonexistent/tty"};
  o.push_back({doctor, "--timeout", kPositive});
  o.push_back({doctor, "--baud", kCount});
  for (const char* opt : {"--r1", "--r2", "--c1", "--c2"}) o.push_back({doctor, opt, kPositive});
  return o;
}

std::vector<Case> cases() {
  std::vector<Case> all;
  for (const NumberOption& n : numberOptions()) {
    for (const std::string& value : badValues(n.kind)) {
      Case c;
      c.args = n.command;
      c.args.insert(c.args.end(), n.extra.begin(), n.extra.end());
      c.args.push_back(n.option);
      c.args.push_back(value);
      c.names = n.option;
      all.push_back(c);
    }
  }
  const auto add = [&all](std::vector<std::string> args, int code = 1) {
    all.push_back({std::move(args), code});
  };
  // Input files: devices, folders, missing, oversize, damaged images.
  for (const char* file : {"/dev/zero", "/dev/null", "dir", "missing.csv", "../big.csv"}) {
    add({"compare", file, "--no-plot"});
    add({"identify", "--log", file});
    add({"motor", "identify", "--log", file});
    add({"sim", "--no-plot", "--settings", file});
  }
  for (const char* image : {"/dev/zero", "dir", "missing.hex", "bad_checksum.hex", "truncated.hex",
                            "no_eof.hex", "past_flash.hex", "not_hex.hex", "no_data.hex",
                            "after_eof.hex", "../big.hex", "no_descriptor.hex", "bad.elf"}) {
    add({"hil", "--no-plot", "--firmware", image});
    add({"compare", "log.csv", "--no-plot", "--firmware", image});
  }
  for (const char* image : {"/dev/zero", "dir", "bad_checksum.hex", "past_flash.hex"}) {
    add({"flash", "--dry-run", "--port", "/dev/null", "--hex", image});
    add({"dashboard", "--sim", "--firmware", image});
  }
  // Outputs that must not be written or replaced: a folder, a device, a planted link, a place
  // where nothing can be created, the same file twice.
  for (const char* out :
       {"dir", "/dev/null", "link.csv", "/proc/lazo/x.csv", "dir/", "keep.txt/x"}) {
    add({"sim", "--no-plot", "--csv", out});
    add({"sim", "--plot", out});
    add({"hil", "--no-plot", "--vcd", out});
    add({"rlc", "--csv", out});
    add({"motor", "log", "--out", out});
    add({"identify", "--write-ladder-log", out});
    add({"design", "--emit-header", out});
    add({"monitor", "--port", "/nonexistent/tty", "--csv", out});
  }
  add({"hil", "--no-plot", "--vcd", "/proc/x.vcd"});
  add({"model", "--plots", "keep.txt"});
  add({"design", "--plots", "/dev/null"});
  add({"sim", "--no-plot", "--csv", "same.csv", "--lines", "same.csv"});
  add({"monitor", "--port", "/nonexistent/tty", "--csv", "X.csv", "--rejected", "X.csv"});
  add({"monitor", "--port", "/nonexistent/tty", "--csv", "run.csv"});  // a port that is not there
  // journal.csv.part left by a killed run: named, with what to do.
  all.push_back({{"monitor", "--port", "/nonexistent/tty", "--csv", "journal.csv"},
                 1,
                 "journal.csv.part is left from an interrupted run (the lines it recorded, CSV "
                 "t,r,y,u,k): keep them with `mv journal.csv.part journal.recovered.csv` or "
                 "remove it, then run again"});
  // A port that is not there: no folder of the outputs is left behind, created or not.
  add({"monitor", "--port", "/nonexistent/tty", "--csv", "new/deeper/run.csv"});
  add({"monitor", "--port", "/nonexistent/tty", "--csv", "dir/new/run.csv", "--rejected",
       "other/r.txt"});
  add({"monitor", "--port", "/nonexistent/tty", "--csv", "new/journal.csv", "--rejected",
       "journal.csv"});
  add({"monitor", "--port", "dir", "--csv", "new/run.csv"});  // a folder, not a tty
  add({"rlc", "--csv", "a.csv", "--plot", "a.csv"});
  add({"hil", "--no-plot", "--pty", "--pty-link", "keep.txt"});
  add({"hil", "--no-plot", "--pty-link", "tty.link"});  // needs --pty
  // An output that would replace an input, or the same file under two names.
  add({"identify", "--log", "log.csv", "--csv", "log.csv"});
  add({"identify", "--log", "log.csv", "--plot", "./log.csv"});
  add({"motor", "identify", "--log", "log.csv", "--csv", "log.csv"});
  add({"sim", "--no-plot", "--csv", "dir/../same.csv", "--lines", "same.csv"});
  add({"sim", "--no-plot", "--csv", "link.csv", "--lines", "target.txt"});
  // An output that names one of the command's inputs (issue 27: each was overwritten, exit 0),
  // as typed, under another spelling, through a symlink or a hard link (../hard.json is one of
  // ../shared.json): one message, from one check, before any work.
  const std::string overwrite = "an output may not overwrite an input";
  const auto refuseOverwrite = [&all, &overwrite](std::vector<std::string> args,
                                                  const std::string& names) {
    all.push_back({std::move(args), 1, names + ": " + overwrite});
  };
  refuseOverwrite({"sim", "--no-plot", "--settings", "no_pi.json", "--csv", "no_pi.json"},
                  "--csv names the same file as --settings (no_pi.json)");
  refuseOverwrite({"sim", "--no-plot", "--settings", "no_pi.json", "--lines", "./no_pi.json"},
                  "--lines ./no_pi.json names the same file as --settings no_pi.json");
  refuseOverwrite({"sim", "--settings", "no_pi.json", "--plot", "dir/../no_pi.json"},
                  "--plot dir/../no_pi.json names the same file as --settings no_pi.json");
  refuseOverwrite({"sim", "--no-plot", "--plant", "plant.json", "--csv", "plant.json"},
                  "--csv names the same file as --plant (plant.json)");
  refuseOverwrite({"sim", "--no-plot", "--settings", "link.csv", "--csv", "target.txt"},
                  "--csv target.txt names the same file as --settings link.csv");
  refuseOverwrite({"sim", "--no-plot", "--settings", "../shared.json", "--csv", "../hard.json"},
                  "--csv ../hard.json names the same file as --settings ../shared.json");
  // A default output is an output too: sim writes out/sim.csv unless told otherwise.
  refuseOverwrite({"sim", "--no-plot", "--settings", "out/sim.csv"},
                  "--csv names the same file as --settings (out/sim.csv)");
  refuseOverwrite(
      {"hil", "--no-plot", "--firmware", "no_descriptor.hex", "--csv", "no_descriptor.hex"},
      "--csv names the same file as --firmware (no_descriptor.hex)");
  refuseOverwrite(
      {"hil", "--no-plot", "--firmware", "no_descriptor.hex", "--vcd", "no_descriptor.hex"},
      "--vcd names the same file as --firmware (no_descriptor.hex)");
  refuseOverwrite({"design", "--plant", "plant.json", "--emit-header", "plant.json"},
                  "--emit-header names the same file as --plant (plant.json)");
  refuseOverwrite(
      {"dashboard", "--sim", "--csv", "no_descriptor.hex", "--firmware", "no_descriptor.hex"},
      "--csv names the same file as --firmware (no_descriptor.hex)");
  refuseOverwrite({"compare", "log.csv", "--plot", "log.csv"},
                  "--plot names the same file as LOG (log.csv)");
  refuseOverwrite({"motor", "identify", "--log", "log.csv", "--plot", "./log.csv"},
                  "--plot ./log.csv names the same file as --log log.csv");
  // A plot named as no image format: refused before any work (no CSV written beside it).
  add({"sim", "--csv", "a.csv", "--plot", "noext"});
  add({"sim", "--csv", "a.csv", "--plot", "plot.csv"});
  add({"compare", "log.csv", "--plot", "out.csv"});
  add({"rlc", "--csv", "a.csv", "--plot", "a.txt"});
  add({"monitor", "--port", "/nonexistent/tty", "--plot", "m.jpeg"});
  // Settings without the law's constants, a plant no ladder stands for, two plants at once.
  // (The settings fixtures are version 2, core::kRecordFormat: each line must name its own
  // problem.)
  all.push_back({{"sim", "--no-plot", "--settings", "no_pi.json"}, 1, "\"pi\", are missing"});
  all.push_back(
      {{"sim", "--no-plot", "--settings", "no_sf.json"}, 1, "\"state_feedback\", are missing"});
  all.push_back(
      {{"sim", "--no-plot", "--settings", "no_controller.json"}, 1, "\"controller\" (pi or"});
  all.push_back({{"tune", "--port", "/nonexistent/tty", "--settings", "no_pi.json"},
                 1,
                 "\"pi\", are missing"});
  all.push_back(
      {{"sim", "--no-plot", "--plant", "complex_plant.json"}, 1, "--plant: no RC ladder has"});
  all.push_back(
      {{"sim", "--no-plot", "--plant", "plant.json", "--r1", "10k"}, 1, "give one plant"});
  all.push_back({{"compare", "log.csv", "--no-plot", "--plant", "plant.json", "--c2", "1u"},
                 1,
                 "give one plant"});
  all.push_back({{"compare", "log.csv", "--no-plot", "--plant", "complex_plant.json"},
                 1,
                 "no RC ladder has"});
  all.push_back({{"design", "--controller", "state-feedback", "--plant", "complex_plant.json"},
                 1,
                 "no RC ladder has"});
  // A path that exists and can never be a port: refused at once, not waited for.
  add({"dashboard", "--port", "keep.txt"});
  add({"dashboard", "--port", "/dev/null"});
  // A link to something other than a pty is somebody's: not replaced.
  add({"hil", "--no-plot", "--pty", "--pty-link", "link.csv"});
  // What the line must show as typed, and values that are not there.
  all.push_back({{"sim", "--no-plot", "--r1", "100u"}, 1, "'100u' is outside"});
  all.push_back({{"sim", "--no-plot", "--pot", ""}, 1, "--pot: an empty value"});
  all.push_back({{"sim", "--no-plot", "--switch", ""}, 1, "--switch: an empty value"});
  all.push_back({{"monitor", "--port", ""}, 1, "--port: an empty value"});
  all.push_back({{"model", "--num", "1,,2", "--den", "1,3,2"}, 1, "an empty item in '1,,2'"});
  all.push_back({{"model", "--num", "1,", "--den", "1,3,2"}, 1, "an empty item"});
  all.push_back({{"model", "--plant", "zero_gain.json"}, 1, "the model's num is zero"});
  all.push_back({{"model", "--plant", "empty_den.json"}, 1, "the model's den is empty"});
  all.push_back({{"model", "--plant", "cut.json"}, 1, "is not JSON (or is cut short)"});
  // The same words for a settings file, without the JSON library's tag.
  all.push_back({{"sim", "--no-plot", "--settings", "cut.json"},
                 1,
                 "cut.json is not JSON (or is cut short): parse error at line 1"});
  all.push_back(
      {{"step-test", "--port", "/nonexistent/tty", "--from", "1", "--to", "4", "--record", "1"},
       1,
       "--record: '1' is outside 2..3600 s"});
  all.push_back({{"design", "--plots", "keep.txt"}, 1, "keep.txt is a file, not a folder"});
  all.push_back({{"compare", "huge_y.csv", "--no-plot"}, 1, "line 1 has y = "});
  all.push_back(
      {{"motor", "identify", "--log", "log.csv", "--tl-column", "nope"}, 1, "no column 'nope'"});
  all.push_back({{"sim", "--no-plot", "--settings", "g0_text.json"}, 1, "pi.g0 is not a number"});
  // Work that would be unbounded or an option that would be ignored.
  add({"model", "--time-optimal", "--ts", "0.0001"});
  add({"rlc", "--h", "1e-11", "--duration", "1e5"});
  add({"rlc", "--h", "1e-15"});
  add({"rlc", "--step-log", "s.csv", "--log-dt", "1e-9", "--log-duration", "1e3"});
  add({"motor", "speed", "--h", "1e-12"});
  add({"motor", "speed", "--duration", "1e4"});
  add({"motor", "log", "--out", "m.csv", "--dt", "1e-12"});
  add({"motor", "angle", "--duration", "1e4", "--ts", "1e-6"});
  add({"sim", "--no-plot", "--duration", "1e9"});
  add({"sim", "--no-plot", "--r1", "1e-300"});
  add({"sim", "--no-plot", "--send", "100:x", "--duration", "10"});
  add({"sim", "--no-plot", "--send", "0x10:x"});
  add({"sim", "--no-plot", "--send", "nan:x"});
  add({"sim", "--no-plot", "--send", "1:\\q"});
  add({"sim", "--no-plot", "--reset-at", "100", "--duration", "10"});
  add({"sim", "--no-plot", "--pot", "0:1,0:2"});
  add({"sim", "--no-plot", "--pot", "0:9"});
  add({"sim", "--no-plot", "--pot", "0x1:1"});
  add({"sim", "--no-plot", "--pot", "1e9:1"});
  add({"sim", "--no-plot", "--switch", "0:2"});
  add({"sim", "--no-plot", "--switch", "middle"});
  add({"sim", "--no-plot", "--anti-windup", "sometimes"});
  add({"sim", "--no-plot", "--controller", "fuzzy"});
  // Disturbances (--load, --input-offset, --part): syntax, ranges, parts and times, in every
  // simulation that takes them.
  all.push_back({{"sim", "--no-plot", "--load", "100k"}, 1, "--load: '100k' is not R@T"});
  all.push_back({{"sim", "--no-plot", "--load", "100k@5@6"}, 1, "is not R@T"});
  all.push_back({{"sim", "--no-plot", "--load", "0@5"}, 1, "outside 1..1e+08 Ohm"});
  all.push_back({{"sim", "--no-plot", "--load", "100k@-1"}, 1, "outside 0..86400 s"});
  all.push_back({{"sim", "--no-plot", "--load", "100k@60", "--duration", "10"},
                 1,
                 "--load: '100k@60' lies after the run's end (10 s"});
  all.push_back({{"sim", "--no-plot", "--input-offset", "9@1"}, 1, "outside -5..5 V"});
  all.push_back({{"sim", "--no-plot", "--input-offset", "0.2@x"}, 1, "is not V@T"});
  all.push_back({{"sim", "--no-plot", "--part", "R3=10k@5"},
                 1,
                 "'R3' in 'R3=10k@5' is not a part of the ladder (R1, C1, R2, C2)"});
  all.push_back({{"sim", "--no-plot", "--part", "R1:10k@5"}, 1, "is not NAME=VALUE@T"});
  all.push_back({{"hil", "--no-plot", "--part", "C1=0@5"}, 1, "outside 1e-12..10 F"});
  all.push_back({{"hil", "--no-plot", "--load", "47k@100"}, 1, "lies after the run's end"});
  all.push_back({{"design", "--load", "100k@100"}, 1, "lies after the run's end (48 s"});
  all.push_back({{"design", "--controller", "state-feedback", "--input-offset", "0.2@5"},
                 1,
                 "apply to --controller pi's prediction"});
  all.push_back(
      {{"dashboard", "--port", "/nonexistent/tty", "--load", "100k@5"}, 1, "--load is for --sim"});
  all.push_back({{"sim", "--no-plot", "--load"}, 2, "--load"});
  add({"hil", "--no-plot", "--inject-garbage", "100:x", "--duration", "10"});
  add({"hil", "--no-plot", "--inject-garbage", "x"});
  add({"model", "--tend", "0"});
  add({"model", "--method", "euler"});
  add({"model", "--edge", "1:1", "--time-optimal"});
  add({"model", "--edge", "1:1e300", "--time-optimal"});
  add({"model", "--edge", "1:3.5"});  // needs --time-optimal
  add({"model", "--num", "1", "--den", "0,1"});
  add({"model", "--num", "nan", "--den", "1,1"});
  add({"design", "--distribution", "foo", "--tolerance", "5"});
  add({"design", "--distribution", "foo"});
  add({"design", "--method", "foo"});
  add({"design", "--choose", "foo"});
  add({"design", "--band-basis", "foo"});
  add({"design", "--controller", "foo"});
  add({"design", "--gain", "1e300"});
  add({"design", "--umin", "5", "--ulimit", "0"});
  add({"design", "--controller", "state-feedback", "--gain", "2"});
  add({"identify", "--write-ladder-log", "l.csv", "--ladder-dt", "0"});
  add({"identify", "--write-ladder-log", "l.csv", "--ladder-dt", "1", "--ladder-duration", "0.5"});
  add({"identify", "--write-ladder-log", "l.csv", "--ladder-dt", "1e-9"});
  add({"motor", "angle", "--gains", "nice"});
  add({"motor", "angle", "--engine", "rk4"});
  add({"dashboard"});
  add({"dashboard", "--sim", "--listen", "0.0.0.0:8080"});
  add({"dashboard", "--port", "/nonexistent/tty", "--duration", "5"});
  // The bench link's commands refuse what they can before the port opens.
  add({"tune", "--port", "/nonexistent/tty"});  // nothing to send
  add({"tune", "--port", "/nonexistent/tty", "--settings", "/dev/zero"});
  add({"tune", "--port", "/nonexistent/tty", "--settings", "log.csv"});  // not JSON
  add({"tune", "--port", "/nonexistent/tty", "--anti-windup", "sometimes"});
  add({"tune", "--port", "/nonexistent/tty", "--controller", "fuzzy"});
  add({"doctor", "--port", "/nonexistent/tty"});  // no such port: exit 1, one line
  add({"step-test", "--port", "/nonexistent/tty", "--from", "1", "--to", "1.05"});
  add({"step-test", "--port", "/nonexistent/tty", "--from", "1", "--to", "4", "--settle", "10",
       "--max-hold", "5"});
  for (const char* out : {"dir", "/dev/null", "link.csv", "/proc/lazo/x.csv"}) {
    add({"step-test", "--port", "/nonexistent/tty", "--from", "1", "--to", "4", "--output", out});
    add({"step-test", "--port", "/nonexistent/tty", "--from", "1", "--to", "4", "--csv", out});
    add({"step-test", "--port", "/nonexistent/tty", "--from", "1", "--to", "4", "--plot", out});
  }
  add({"step-test", "--port", "/nonexistent/tty", "--from", "1", "--to", "4", "--csv", "s.csv",
       "--plot", "s.csv"});
  // Usage errors: exit 2.
  // Each command (a motor subcommand with the arguments it requires): an unknown option, one
  // with a value, an extra positional, and an option whose value is missing.
  const std::vector<std::pair<std::vector<std::string>, std::string>> commands = {
      {{"sim"}, "--duration"},
      {{"hil"}, "--duration"},
      {{"model"}, "--tend"},
      {{"design"}, "--gain"},
      {{"rlc"}, "--h"},
      {{"identify"}, "--log"},
      {{"compare", "log.csv"}, "--r1"},
      {{"monitor"}, "--csv"},
      {{"flash"}, "--hex"},
      {{"dashboard"}, "--pace"},
      {{"tune"}, "--gain"},
      {{"step-test", "--from", "1", "--to", "4"}, "--settle"},
      {{"doctor"}, "--timeout"},
      {{"motor", "speed"}, "--h"},
      {{"motor", "log", "--out", "m.csv"}, "--dt"},
      {{"motor", "identify", "--log", "log.csv"}, "--km"},
      {{"motor", "angle"}, "--ts"}};
  for (const auto& [command, valueOption] : commands) {
    for (const std::vector<std::string>& tail : std::vector<std::vector<std::string>>{
             {"--bogus"}, {"--bogus=1"}, {"extra-positional"}, {valueOption}}) {
      std::vector<std::string> args = command;
      args.insert(args.end(), tail.begin(), tail.end());
      add(args, 2);
    }
  }
  add({"motor"}, 2);  // a subcommand is missing
  add({"motor", "frobnicate"}, 2);
  add({"step-test", "--from", "1"}, 2);  // --to is required
  add({}, 2);
  all.push_back({{"frobnicate"}, 2, "unknown command frobnicate"});
  all.push_back({{"--frobnicate"}, 2, "unknown option --frobnicate"});
  add({"compare"}, 2);                                    // LOG is required
  add({"motor", "log"}, 2);                               // --out is required
  add({"motor", "identify"}, 2);                          // --log is required
  add({"identify"}, 2);                                   // --log is required
  add({"identify", "--log", "log.csv", "--rlc"}, 2);      // --rlc needs --current-column
  add({"dashboard", "--sim", "--port", "/dev/null"}, 2);  // excluded together
  // Renamed options (issue 26): the old spelling is a usage error naming the new one, never a
  // silent change of meaning.
  all.push_back({{"design", "--umax", "1.2"}, 2, "--umax is now --peak-control"});
  all.push_back({{"design", "--zero", "20"}, 2, "--zero is now --continuous-zero"});
  all.push_back({{"design", "--seed", "1"}, 2, "--seed is now --random-seed"});
  all.push_back({{"model", "--umax", "5"}, 2, "--umax is now --ulimit"});
  all.push_back({{"rlc", "--seed", "1"}, 2, "--seed is now --noise-seed"});
  all.push_back(
      {{"motor", "log", "--out", "m.csv", "--seed", "1"}, 2, "--seed is now --noise-seed"});
  all.push_back({{"hil", "--seeds", "3"}, 2, "--seeds is now --noise-seeds"});
  all.push_back({{"hil", "--seed-rows"}, 2, "--seed-rows is now --published-rows"});
  return all;
}

// The fixtures of every case's folder, written into `dir`: what a case must leave as it was.
// Returns them as snapshot() names them (path -> text, "-> target" for a link, "(folder)"), so
// that the folder is read once, after the case.
std::map<std::string, std::string> makeFixtures(const fs::path& dir) {
  std::map<std::string, std::string> files;
  const auto write = [&dir, &files](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    files[name] = text;
  };
  const auto record = [](unsigned count, unsigned address, unsigned type,
                         const std::vector<unsigned>& data) {
    std::vector<unsigned> b = {count, address >> 8, address & 255, type};
    b.insert(b.end(), data.begin(), data.end());
    unsigned sum = 0;
    for (unsigned x : b) sum += x;
    b.push_back((256 - sum % 256) % 256);
    std::string line = ":";
    char hex[3];
    for (unsigned x : b) {
      std::snprintf(hex, sizeof hex, "%02X", x & 255);
      line += hex;
    }
    return line + "\n";
  };
  const std::string data = record(4, 0, 0, {0x0c, 0x94, 0x34, 0x00});
  const std::string eof = ":00000001FF\n";
  write("log.csv", "t,r,y,u\n0,1,0.98,1.23\n0.1,1,0.99,1.2\n");
  const std::string pi = R"("pi": {"gain": 1.5996, "zero": 0.9594})";
  write("no_pi.json", R"({"format": "lazo-settings", "version": 3, "controller": "pi"})");
  write("no_sf.json",
        R"({"format": "lazo-settings", "version": 3, "controller": "state-feedback", )" + pi + "}");
  write("no_controller.json", R"({"format": "lazo-settings", "version": 3, )" + pi + "}");
  write("plant.json", R"({"model": {"num": [1], "den": [0.879, 2.818, 1]}})");
  write("huge_y.csv", "t,r,y,u\n0,1,1e300,1\n0.1,1,1,1\n0.2,1,1,1\n");
  write("zero_gain.json", R"({"chen": {"K": 0, "T1": 1, "T2": 2, "T3": 0}})");
  write("empty_den.json", R"({"model": {"num": [1], "den": []}})");
  write("cut.json", R"({"model": {"num": [1], )");
  write("g0_text.json", R"({"format": "lazo-settings", "version": 3, "controller": "pi", )"
                        R"("pi": {"gain": 1.5996, "zero": 0.9594, "g0": "abc"}})");
  write("complex_plant.json", R"({"model": {"num": [1], "den": [1, 0.2, 1]}})");
  write("keep.txt", "a file that must survive\n");
  write("target.txt", "the target of a planted link\n");
  fs::create_symlink("target.txt", dir / "link.csv");
  files["link.csv"] = "-> target.txt";
  for (const char* folder : {"dir", "out"}) {
    fs::create_directory(dir / folder);
    files[folder] = "(folder)";
  }
  write("out/sim.csv", "t,r,y,u\n0,1,0.98,1.23\n");  // where `lazo sim` writes by default
  write("journal.csv.part", "t,r,y,u\n0,1,1,1\n");
  write("bad_checksum.hex", ":040000000C94340019\n" + eof);
  write("truncated.hex", ":100000000C9434000C94\n" + eof);
  write("no_eof.hex", data);
  write("past_flash.hex", data + record(4, 0x7ffe, 0, {1, 2, 3, 4}) + eof);
  write("not_hex.hex", "this is not an Intel hex file\n");
  write("no_data.hex", eof);
  write("after_eof.hex", data + eof + data);
  write("no_descriptor.hex", data + eof);
  write("bad.elf",
        "\x7f"
        "ELF garbage");
  return files;
}

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    // Lexically: fs::relative() resolves a link, so link.csv was named as its target.
    const std::string name = e.path().lexically_relative(dir).string();
    if (e.is_symlink()) {
      files[name] = "-> " + fs::read_symlink(e.path()).string();
    } else if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      files[name] = text.str();
    } else {
      files[name] = "(folder)";
    }
  }
  return files;
}

struct Outcome {
  int exitCode = -1;
  std::string stderrText;
  bool timedOut = false;
};

Outcome runLazo(const std::vector<std::string>& args, const fs::path& dir) {
  int err[2];
  if (::pipe(err) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(err[1], 2);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::close(err[0]);
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    ::alarm(60);  // a guard only: every case ends at parsing
    std::vector<char*> argv;
    std::string exe = LAZO_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(err[1]);
  Outcome o;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(err[0], buf, sizeof buf)) > 0) o.stderrText.append(buf, size_t(n));
  ::close(err[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) o.exitCode = WEXITSTATUS(status);
  o.timedOut = WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM;
  return o;
}

// The cases' suite: the files they share, made once per process.
class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("lazo-bad-input-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    // Oversize inputs, shared by every case (as ../big.*) rather than made in each folder.
    // Sparse: the size is what is checked, and nothing of it is written to the disk.
    std::ofstream(root_ / "big.csv") << "t,r,y,u\n";
    fs::resize_file(root_ / "big.csv", 65u << 20);
    std::ofstream(root_ / "big.hex") << ":";
    fs::resize_file(root_ / "big.hex", 2u << 20);
    // One file under two names (a hard link), shared like ../big.*: a copy would be two files.
    std::ofstream(root_ / "shared.json") << R"({"format": "lazo-settings", "version": 3})";
    fs::create_hard_link(root_ / "shared.json", root_ / "hard.json");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_;
};

fs::path BadInput::root_;

// One case: `lazo` in a fresh folder of fixtures.
class BadInputCase : public BadInput {
 public:
  explicit BadInputCase(Case c) : c_(std::move(c)) {}
  void TestBody() override;

 private:
  Case c_;
};

void BadInputCase::TestBody() {
  const Case& c = c_;
  const fs::path dir = root_ / "case";
  fs::remove_all(dir);
  fs::create_directory(dir);
  const std::map<std::string, std::string> fixtures = makeFixtures(dir);
  const Outcome o = runLazo(c.args, dir);
  ASSERT_FALSE(o.timedOut) << c << ": still running after 60 s";
  EXPECT_EQ(o.exitCode, c.exitCode) << c << "\n" << o.stderrText;
  // Exactly one line: text, then a single newline at the end.
  ASSERT_FALSE(o.stderrText.empty()) << c;
  EXPECT_EQ(o.stderrText.find('\n'), o.stderrText.size() - 1) << c << "\n" << o.stderrText;
  EXPECT_EQ(o.stderrText.rfind("lazo: ", 0), 0u) << c << "\n" << o.stderrText;
  if (!c.names.empty()) {
    EXPECT_NE(o.stderrText.find(c.names), std::string::npos)
        << c << ": the line does not name " << c.names << "\n"
        << o.stderrText;
  }
  EXPECT_EQ(snapshot(dir), fixtures) << c << ": a file was created, changed or removed";
}

// The names GoogleTest gave these cases as a value-parameterised suite (AllCommands/BadInput),
// which ctest's test names are.
const char kCaseSuite[] = "AllCommands/BadInput";
const char kCaseTest[] = "OneLineOnStderrTheRightExitCodeAndNothingWritten";

std::string caseName(const Case& c, size_t index) {
  std::string name = std::to_string(index);
  for (const auto& a : c.args) {
    name += "_";
    for (char ch : a) name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  }
  return std::string(kCaseTest) + "/" + name.substr(0, 120);
}

// Registers the cases, or only the one that `filter` names exactly: ctest runs each case in a
// process of its own (--gtest_filter=its name), and registering the other 1,500 there was most
// of that process's start-up (docs/build.md). Any other filter gets them all.
void registerCases(const std::string& filter) {
  const std::vector<Case> all = cases();
  const std::string prefix = std::string(kCaseSuite) + "." + kCaseTest + "/";
  size_t only = all.size();  // none singled out
  if (filter.rfind(prefix, 0) == 0 &&
      filter.find_first_of("*?:-", prefix.size()) == std::string::npos) {
    const size_t index = std::strtoul(filter.c_str() + prefix.size(), nullptr, 10);
    if (index < all.size() && filter == std::string(kCaseSuite) + "." + caseName(all[index], index))
      only = index;
  }
  for (size_t i = 0; i < all.size(); ++i) {
    if (only != all.size() && i != only) continue;
    const Case& c = all[i];
    ::testing::RegisterTest(kCaseSuite, caseName(c, i).c_str(), nullptr,
                            ::testing::PrintToString(c).c_str(), __FILE__, __LINE__,
                            [c]() -> BadInput* { return new BadInputCase(c); });
  }
}

// `lazo hil --pty ARGS... --pty-link tty.link` in a folder of its own, sent `signal` `settle`
// seconds after its pty link appeared (lazo installs its handlers before it makes the pty; a
// fixed wall-clock delay can end before a slow start does, e.g. under the sanitizers).
struct Terminated {
  fs::path dir;
  int status = 0;
  std::string stderrText;
};
Terminated signalHilOnPty(const std::string& name, std::vector<std::string> args, useconds_t settle,
                          int signal) {
  Terminated t;
  t.dir = fs::temp_directory_path() / ("lazo-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(t.dir);
  fs::create_directories(t.dir);
  args.insert(args.begin(), {LAZO_EXE, "hil", "--pty", "--pty-link", "tty.link"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int err[2];
  if (::pipe(err) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    return t;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(err[1], 2);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    if (::chdir(t.dir.c_str()) != 0) ::_exit(127);
    ::alarm(60);  // a child that ignores the signal ends here, and the test says so
    ::execv(LAZO_EXE, argv.data());
    ::_exit(127);
  }
  ::close(err[1]);
  for (int i = 0; i < 600 && !fs::exists(fs::symlink_status(t.dir / "tty.link")); ++i) {
    ::usleep(100000);  // up to the child's 60-s alarm
  }
  if (!fs::exists(fs::symlink_status(t.dir / "tty.link")))
    ADD_FAILURE() << "no pty link after 60 s";
  ::usleep(settle);
  ::kill(pid, signal);
  char buf[4096];
  ssize_t n;
  while ((n = ::read(err[0], buf, sizeof buf)) > 0) t.stderrText.append(buf, size_t(n));
  ::close(err[0]);
  ::waitpid(pid, &t.status, 0);
  return t;
}

// SIGTERM (or Ctrl-C, or SIGHUP: the terminal closed) while `lazo hil --pty` waits for its first
// client: it stops waiting, says so in one line, exits 1, and removes the pty link; no output
// file is written.
void expectWaitEndedBy(int signal, const std::string& name) {
  const Terminated t = signalHilOnPty(
      "sigwait" + name, {"--duration", "10", "--no-plot", "--csv", "run.csv", "--lines", "run.txt"},
      200000, signal);
  const std::string& text = t.stderrText;
  ASSERT_TRUE(WIFEXITED(t.status))
      << "ended by a signal (the 60-s alarm: it kept waiting): " << text;
  EXPECT_EQ(WEXITSTATUS(t.status), 1) << text;
  EXPECT_NE(text.find("interrupted by " + name + " while waiting for a client"), std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(fs::symlink_status(t.dir / "tty.link"))) << "the pty link was left";
  EXPECT_FALSE(fs::exists(t.dir / "run.csv"));
  fs::remove_all(t.dir);
}

TEST(Signals, SigtermWhileHilWaitsForAClientEndsIt) {
  expectWaitEndedBy(SIGTERM, "SIGTERM");
}

TEST(Signals, SighupWhileHilWaitsForAClientEndsIt) {
  expectWaitEndedBy(SIGHUP, "SIGHUP");
}

// A signal during `lazo hil --pty`: what was recorded is written (marked partial), the pty link
// is removed, one line on stderr, exit 1. The signal comes half a second into a run of a
// simulated day paced at 100x (864 s of wall time), so it always lands inside the run; what the
// test asserts does not depend on how much was recorded by then.
void expectRunEndedBy(int signal, const std::string& name) {
  const Terminated t = signalHilOnPty("sigrun" + name,
                                      {"--no-wait", "--pace", "100", "--duration", "86400",
                                       "--no-plot", "--csv", "run.csv", "--lines", "run.txt"},
                                      500000, signal);
  const std::string& text = t.stderrText;
  const fs::path& dir = t.dir;
  ASSERT_TRUE(WIFEXITED(t.status)) << "ended by a signal: " << text;
  EXPECT_EQ(WEXITSTATUS(t.status), 1) << text;
  EXPECT_EQ(text.find('\n'), text.size() - 1) << text;
  EXPECT_NE(text.find("interrupted by " + name), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "tty.link"))) << "the pty link was left";
  ASSERT_TRUE(fs::exists(dir / "run.csv"));
  std::ifstream csv(dir / "run.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,r,y,u");
  std::ifstream lines(dir / "run.txt");
  std::ostringstream all;
  all << lines.rdbuf();
  EXPECT_NE(all.str().find("# partial: interrupted by " + name), std::string::npos);
  // Nothing else: no temporaries left behind.
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 2u);
  fs::remove_all(dir);
}

TEST(Signals, SigtermDuringHilKeepsWhatWasRecordedAndRemovesThePtyLink) {
  expectRunEndedBy(SIGTERM, "SIGTERM");
}

// SIGHUP lost the whole recording and left the link (issue 27): now as SIGTERM.
TEST(Signals, SighupDuringHilKeepsWhatWasRecordedAndRemovesThePtyLink) {
  expectRunEndedBy(SIGHUP, "SIGHUP");
}

// One check of what the firmware can run: a state feedback made for another sample period is
// refused with the PI's words (it was written, and the 100 ms firmware ran 0.2-s constants).
TEST(OneValidator, AnotherSamplePeriodIsRefusedAlikeForEveryLaw) {
  const fs::path dir = fs::temp_directory_path() / ("lazo-validator-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string expected =
      "lazo: --emit-header: Ts = 0.2 s is not the firmware's 0.1 s (it samples every 100 ms): "
      "redesign with --ts 0.1\n";
  const Outcome pi = runLazo({"design", "--ts", "0.2", "--emit-header", "f.hpp"}, dir);
  const Outcome sf = runLazo(
      {"design", "--controller", "state-feedback", "--ts", "0.2", "--emit-header", "f.hpp"}, dir);
  EXPECT_EQ(pi.exitCode, 1);
  EXPECT_EQ(pi.stderrText, expected);
  EXPECT_EQ(sf.exitCode, 1);
  EXPECT_EQ(sf.stderrText, expected);
  EXPECT_FALSE(fs::exists(dir / "f.hpp"));
  fs::remove_all(dir);
}

// `lazo hil --pty` beside the main job: its own default outputs, out/pty.*; out/hil.* untouched.
TEST(DefaultOutputs, HilOnAPtyLeavesTheMainJobsFiles) {
  const fs::path dir = fs::temp_directory_path() / ("lazo-pty-out-" + std::to_string(::getpid()));
  fs::create_directories(dir / "out");
  for (const char* f : {"out/hil.csv", "out/hil.txt", "out/hil.png"}) {
    std::ofstream(dir / f) << "the main job's\n";
  }
  const auto before = snapshot(dir);
  const Outcome r = runLazo({"hil", "--pty", "--no-wait", "--pty-link", "tty.link", "--duration",
                             "2", "--pace", "100", "--no-compare"},
                            dir);
  EXPECT_EQ(r.exitCode, 0) << r.stderrText;
  auto after = snapshot(dir);
  for (const char* f : {"out/pty.csv", "out/pty.txt", "out/pty.png"}) {
    EXPECT_EQ(after.erase(f), 1u) << f << " not written";
  }
  EXPECT_EQ(after, before);
  fs::remove_all(dir);
}

TEST(BadInputTable, HoldsAtLeast300Cases) {
  EXPECT_GE(cases().size(), 300u);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  registerCases(GTEST_FLAG_GET(filter));
  return RUN_ALL_TESTS();
}
