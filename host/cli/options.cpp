#include "host/cli/options.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "host/io/atomic_file.hpp"
#include "host/text/decimal.hpp"
#include "host/text/number_format.hpp"

namespace lazo {
namespace cli {

namespace {

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

// A bound in a message, six significant digits.
std::string show(double v) {
  return text::formatNumber(v);
}

std::string canonical(double v) {
  return text::formatNumber(v, 17);
}

std::string rangeText(double lo, double hi, const std::string& unit) {
  return show(lo) + ".." + show(hi) + (unit.empty() ? "" : " " + unit);
}

std::string kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Why path is not a readable regular file of at most maxBytes, or "".
std::string inputProblem(const std::string& path, uint64_t maxBytes) {
  if (path.empty()) return "an empty file name";
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return path + ": " + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return path + " is " + kindOf(st.st_mode) + ", not a regular file";
  if (uint64_t(st.st_size) > maxBytes) {
    return path + " is larger than " + std::to_string(maxBytes >> 20) + " MB (" +
           std::to_string(uint64_t(st.st_size) >> 20) + " MB)";
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
  if (fd < 0) return path + ": " + std::strerror(errno);
  ::close(fd);
  return "";
}

// The file a path names: absolute, with "." and ".." and the links of the folders that exist
// resolved, so that "x/../a.csv", "./a.csv" and a link to a.csv are the same file.
std::string normalised(const std::string& path) {
  // Absolute first: weakly_canonical leaves a relative path whose first part does not exist as
  // it is ("a.csv"), but resolves "./a.csv".
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(path, error).lexically_normal();
  const std::filesystem::path p = std::filesystem::weakly_canonical(absolute, error);
  return error ? absolute.string() : p.string();
}

// The name of number()'s validators, which addFiniteChecks() leaves alone.
const char* const kNumberValidator = "lazo-number";
// The names of inputFile()'s and outputFile()'s, by which requireOutputsApartFromInputs() finds
// a command's files.
const char* const kInputValidator = "lazo-input";
const char* const kOutputValidator = "lazo-output";

bool hasValidator(const CLI::Option& option, const char* name) {
  try {
    const_cast<CLI::Option&>(option).get_validator(name);
    return true;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

// The files an option names: the values given, else its default.
std::vector<std::string> filesOf(const CLI::Option& option) {
  if (option.count() > 0) return option.results();
  const std::string fallback = option.get_default_str();
  return fallback.empty() ? std::vector<std::string>{} : std::vector<std::string>{fallback};
}

// An option's name for a message: "--csv", or a positional's in capitals ("LOG").
std::string displayName(const CLI::Option& option) {
  if (!option.get_lnames().empty()) return "--" + option.get_lnames()[0];
  if (!option.get_snames().empty()) return "-" + option.get_snames()[0];
  std::string name = option.get_single_name();
  for (char& c : name) c = char(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

}  // namespace

std::optional<double> parseNumber(const std::string& text) {
  return text::parseDecimal(text, true);
}

CLI::Validator number(double lo, double hi, const std::string& unit) {
  return CLI::Validator(
      [lo, hi, unit](std::string& text) -> std::string {
        const auto v = parseNumber(text);
        if (!v) return "'" + text + "' is not a number (decimal, SI suffix allowed: 100u, 9.96k)";
        if (!(*v >= lo && *v <= hi)) {
          return "'" + text + "' is outside " + rangeText(lo, hi, unit);
        }
        text = canonical(*v);
        return "";
      },
      "in " + rangeText(lo, hi, unit), kNumberValidator);
}

void addLadderParts(CLI::App& command, double& r1, double& r2, double& c1, double& c2,
                    CLI::Option* (&options)[4]) {
  const auto ohm = number(kMinOhm, kMaxOhm, "Ohm");
  const auto farad = number(kMinFarad, kMaxFarad, "F");
  options[0] = command.add_option("--r1", r1, "R1 of the RC ladder, from u to C1, Ohm")
                   ->transform(ohm)
                   ->capture_default_str();
  options[1] = command.add_option("--r2", r2, "R2, from C1 to C2, Ohm")
                   ->transform(ohm)
                   ->capture_default_str();
  options[2] = command.add_option("--c1", c1, "C1, F")->transform(farad)->capture_default_str();
  options[3] = command.add_option("--c2", c2, "C2, the output y across it, F")
                   ->transform(farad)
                   ->capture_default_str();
}

CLI::Validator integer(int64_t lo, int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
        bool ok = i < text.size();
        for (size_t k = i; ok && k < text.size(); ++k) ok = isDigit(text[k]);
        if (!ok) return "'" + text + "' is not an integer";
        // More than 18 digits: an integer all the same, and out of every range lazo takes.
        const long long v = text.size() - i <= 18 ? std::strtoll(text.c_str(), nullptr, 10) : 0;
        if (text.size() - i > 18 || v < lo || v > hi) {
          return "'" + text + "' is outside " + std::to_string(lo) + ".." + std::to_string(hi);
        }
        return "";
      },
      "in " + std::to_string(lo) + ".." + std::to_string(hi));
}

CLI::Validator plotTitle() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.size() > kMaxTitleChars) {
          return "a title of " + std::to_string(text.size()) + " characters (at most " +
                 std::to_string(kMaxTitleChars) + ")";
        }
        for (unsigned char c : text) {
          if (c < 0x20 && c != '\n') return "a title with control characters";
        }
        return "";
      },
      "TEXT");
}

CLI::Validator nonEmpty() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? "an empty value" : ""; },
      "TEXT");
}

CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto v = parseNumber(text);
        if (!v) {
          return "'" + text + "' is not a finite number (decimal, SI suffix allowed: 100u, 9.96k)";
        }
        // Rewritten only when it carries an SI suffix, which CLI11's own conversion would refuse;
        // otherwise left as given, so a range check after this one quotes it as typed.
        if (!text::parseDecimal(text, false)) text = canonical(*v);
        return "";
      },
      "");
}

CLI::Validator inputFile(uint64_t maxBytes) {
  return CLI::Validator([maxBytes](std::string& path) { return inputProblem(path, maxBytes); },
                        "FILE", kInputValidator);
}

CLI::Validator outputFile() {
  return CLI::Validator([](std::string& path) { return io::outputProblem(path); }, "",
                        kOutputValidator);
}

CLI::Validator outputFolder() {
  return CLI::Validator([](std::string& path) { return io::outputFolderProblem(path); }, "DIR");
}

void requireInputFile(const std::string& what, const std::string& path, uint64_t maxBytes) {
  const std::string problem = inputProblem(path, maxBytes);
  if (!problem.empty()) throw std::invalid_argument(what + ": " + problem);
}

void requireOutputFile(const std::string& what, const std::string& path) {
  const std::string problem = io::outputProblem(path);
  if (!problem.empty()) throw std::invalid_argument(what + ": " + problem);
}

void requireWork(double steps, double limit, const std::string& what, const std::string& hint) {
  if (std::isfinite(steps) && steps <= limit) return;
  throw std::invalid_argument(what + ": " + (std::isfinite(steps) ? show(steps) : "unbounded") +
                              " steps, more than the " + show(limit) + " allowed" +
                              (hint.empty() ? "" : " (" + hint + ")"));
}

bool sameFile(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  if (normalised(a) == normalised(b)) return true;
  // Two names of one file: a hard link, or a symlink to the other.
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

void requireDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    for (size_t k = i + 1; k < outputs.size(); ++k) {
      if (!sameFile(outputs[i].second, outputs[k].second)) continue;
      throw std::invalid_argument(outputs[i].first + " and " + outputs[k].first +
                                  " name the same file " + outputs[i].second);
    }
  }
}

void requireOutputsApartFromInputs(const CLI::App& command) {
  std::vector<std::pair<std::string, std::string>> inputs, outputs;
  for (const CLI::Option* option : command.get_options()) {
    const bool input = hasValidator(*option, kInputValidator);
    if (!input && !hasValidator(*option, kOutputValidator)) continue;
    for (const std::string& file : filesOf(*option)) {
      (input ? inputs : outputs).emplace_back(displayName(*option), file);
    }
  }
  for (const auto& [output, outPath] : outputs) {
    for (const auto& [input, inPath] : inputs) {
      if (!sameFile(outPath, inPath)) continue;
      // The path once when both were given as the same text, else each as given.
      const std::string names =
          outPath == inPath
              ? output + " names the same file as " + input + " (" + inPath + ")"
              : output + " " + outPath + " names the same file as " + input + " " + inPath;
      throw std::invalid_argument(names + ": an output may not overwrite an input");
    }
  }
  for (const CLI::App* sub : command.get_subcommands()) requireOutputsApartFromInputs(*sub);
}

void addFiniteChecks(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_name().rfind("FLOAT", 0) != 0) continue;
    // number() checks finiteness itself, and its message must show the text as typed (a
    // finiteNumber() run first would have turned "100u" into "1e-04").
    try {
      option->get_validator(kNumberValidator);
      continue;
    } catch (const CLI::OptionNotFound&) {
    }
    option->transform(finiteNumber());
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) addFiniteChecks(*sub);
}

int exitCodeOf(const CLI::ParseError& error) {
  if (error.get_exit_code() == 0) return 0;
  if (dynamic_cast<const CLI::ValidationError*>(&error) ||
      dynamic_cast<const CLI::ConversionError*>(&error) ||
      dynamic_cast<const CLI::FileError*>(&error)) {
    return 1;
  }
  return 2;
}

std::string wrapped(const std::string& text, size_t width, size_t indent, size_t start) {
  std::string out;
  size_t column = start;
  bool lineEmpty = true;
  size_t i = 0;
  while (i <= text.size()) {
    const size_t end = std::min(text.find_first_of(" \n", i), text.size());
    const std::string word = text.substr(i, end - i);
    if (!word.empty()) {
      if (!lineEmpty && column + 1 + word.size() > width) {
        out += "\n" + std::string(indent, ' ');
        column = indent;
        lineEmpty = true;
      }
      if (!lineEmpty) out += ' ', ++column;
      out += word;
      column += word.size();
      lineEmpty = false;
    }
    if (end < text.size() && text[end] == '\n') {
      out += "\n" + std::string(end + 1 < text.size() ? indent : 0, ' ');
      column = indent;
      lineEmpty = true;
    }
    i = end + 1;
  }
  return out;
}

namespace {

// CLI11 2.1's formatter writes each description on one line, however long.
class WrappedFormatter : public CLI::Formatter {
 public:
  std::string make_option(const CLI::Option* opt, bool positional) const override {
    return entry(make_option_name(opt, positional) + make_option_opts(opt), make_option_desc(opt));
  }
  std::string make_subcommand(const CLI::App* sub) const override {
    return entry(sub->get_display_name(true), sub->get_description());
  }
  std::string make_description(const CLI::App* app) const override {
    return wrapped(CLI::Formatter::make_description(app), kHelpColumns);
  }
  std::string make_footer(const CLI::App* app) const override {
    return wrapped(CLI::Formatter::make_footer(app), kHelpColumns);
  }

 private:
  // "  NAME OPTS" in the first column, the description from column get_column_width() on.
  std::string entry(const std::string& name, const std::string& description) const {
    const size_t column = get_column_width();
    std::string out = "  " + wrapped(name, kHelpColumns, 6, 2);
    if (description.empty()) return out + "\n";
    const size_t nl = out.rfind('\n');
    const size_t last = nl == std::string::npos ? out.size() : out.size() - nl - 1;
    out += last >= column ? "\n" + std::string(column, ' ') : std::string(column - last, ' ');
    return out + wrapped(description, kHelpColumns, column, column) + "\n";
  }
};

}  // namespace

void useWrappedHelp(CLI::App& app) {
  app.formatter(std::make_shared<WrappedFormatter>());
}

void addRenamed(CLI::App& command, const std::string& old, const std::string& now,
                const std::string& why, bool flag) {
  const std::string message = old + " is now " + now + ": " + why;
  CLI::Option* o =
      flag ? command.add_flag_function(old,
                                       [message](int64_t) { throw CLI::ArgumentMismatch(message); })
           : command.add_option_function<std::string>(
                 old, [message](const std::string&) { throw CLI::ArgumentMismatch(message); });
  o->group("");
}

std::string oneLine(const std::string& message) {
  std::string out;
  for (char c : message) {
    if (c == '\n') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else if (c != '\r') {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

}  // namespace cli
}  // namespace lazo
