#pragma once
/// The one place for option checks, so every command refuses bad input the same way: before any
/// work starts, with one line that names the option, what was given and what is allowed.
///
///   c->add_option("--r1", r1, "R1, Ohm")->transform(cli::number(1, 1e8, "Ohm"));
///   c->add_option("--log", log, "CSV log")->check(cli::inputFile());
///   c->add_option("--csv", csv, "CSV output")->check(cli::outputFile());
///   cli::requireWork(duration / h, 1e8, "--duration / --h");        // in the callback
///   cli::requireDistinctOutputs({{"--csv", csv}, {"--rejected", rejected}});
///
/// An option checked by outputFile() may not name the file of one checked by inputFile(): main()
/// refuses that for every command (requireOutputsApartFromInputs).
///
/// Numbers are decimal ("0.5", "-2", "1e-3") with an optional SI suffix (p n u m k M G:
/// "100u", "9.96k"); no blanks, no hex, no inf or nan. main() gives finiteChecks() to every
/// floating-point option of every command, so an option without a range still refuses nan.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "host/cli/cli_fwd.hpp"

namespace lazo {
namespace cli {

/// Bounds of the plant and run options: the parts of a bench ladder, runs of at most a day.
constexpr double kMaxDurationS = 86400;
constexpr double kMinOhm = 1, kMaxOhm = 1e8;
constexpr double kMinFarad = 1e-12, kMaxFarad = 10;

/// Input files above this are refused (a log of a day at 10 Hz is ~20 MB).
constexpr uint64_t kMaxInputBytes = 64ull << 20;
/// Settings and records (JSON of a few kB).
constexpr uint64_t kMaxSettingsBytes = 1ull << 20;

/// The value of text, or nothing when it is not a finite decimal with an optional SI suffix.
std::optional<double> parseNumber(const std::string& text);

/// A number in [lo, hi] (unit named in the message); the option receives it in plain decimal.
CLI::Validator number(double lo, double hi, const std::string& unit = "");
/// --r1, --r2, --c1, --c2: the RC ladder's four parts (SI suffixes, kMinOhm.. and kMinFarad..
/// ranges) into r1, r2, c1, c2; the options in `options`, to tell a given part from a default.
void addLadderParts(CLI::App& command, double& r1, double& r2, double& c1, double& c2,
                    CLI::Option* (&options)[4]);
/// An integer in [lo, hi], decimal digits only.
CLI::Validator integer(int64_t lo, int64_t hi);
/// Any finite number (the check main() adds to every floating-point option).
CLI::Validator finiteNumber();
/// Some text: an option given as "" is refused, not taken as not given.
CLI::Validator nonEmpty();
/// A plot's title: at most kMaxTitleChars characters, no control characters but newlines.
constexpr size_t kMaxTitleChars = 300;
CLI::Validator plotTitle();

/// An existing regular file (a link to one is fine) of at most maxBytes, readable.
CLI::Validator inputFile(uint64_t maxBytes = kMaxInputBytes);
/// A file lazo may write: absent or a regular file (never a link, a device or a folder), in a
/// folder where files can be created (missing folders are created when it is written).
CLI::Validator outputFile();
/// A folder lazo may write files into (created when missing).
CLI::Validator outputFolder();

/// The same checks as functions, for values that come from elsewhere (a default, a derived
/// name): throw std::invalid_argument with "what: ..." as the message.
void requireInputFile(const std::string& what, const std::string& path,
                      uint64_t maxBytes = kMaxInputBytes);
void requireOutputFile(const std::string& what, const std::string& path);

/// Bounded work: throws std::invalid_argument "what: N steps, more than the LIMIT allowed" when
/// steps exceeds limit (or is not finite), so a run cannot go on for hours or fill the memory.
void requireWork(double steps, double limit, const std::string& what, const std::string& hint = "");

/// Whether a and b name one file: the same path once normalised ("./a", "x/../a", links
/// resolved), or, when both exist, the same file (st_dev, st_ino: a hard link). Empty: never.
bool sameFile(const std::string& a, const std::string& b);

/// Outputs that name the same file (ignoring empty ones; sameFile()) would overwrite each other:
/// throws std::invalid_argument naming both options. An input file among them is checked the
/// same way, so that no output replaces it.
void requireDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

/// The one check that no output of a command replaces one of its inputs: every option checked by
/// outputFile() against every option checked by inputFile() (values given, else defaults), in
/// command and the subcommands it ran. Throws std::invalid_argument "--csv names the same file as
/// --settings (d.json): an output may not overwrite an input". main() runs it after parsing,
/// before any command's callback.
void requireOutputsApartFromInputs(const CLI::App& command);

/// Adds finiteNumber() to every floating-point option of app and its subcommands.
void addFiniteChecks(CLI::App& app);

/// The exit code for a parse error: 0 for --help/--version, 1 for a bad value (a number out of
/// range, a missing file), 2 for a usage error (an unknown option, a missing argument).
int exitCodeOf(const CLI::ParseError& error);

/// --help wrapped at kHelpColumns (words moved to the next line, the option's column kept) for
/// app and every subcommand added after this call.
constexpr size_t kHelpColumns = 100;
void useWrappedHelp(CLI::App& app);
/// text wrapped at width columns, its first line starting at column start and the others at
/// indent (spaces between words become one; the text's own newlines are kept).
std::string wrapped(const std::string& text, size_t width, size_t indent = 0, size_t start = 0);

/// An option's old spelling, hidden from --help: given, it is refused as a usage error (exit 2)
/// naming the new one, "--umax is now --peak-control: ..." (why says what the new one is).
/// flag: the old spelling took no value.
void addRenamed(CLI::App& command, const std::string& old, const std::string& now,
                const std::string& why, bool flag = false);

/// message on one line (newlines become "; "), for stderr.
std::string oneLine(const std::string& message);

}  // namespace cli
}  // namespace lazo
