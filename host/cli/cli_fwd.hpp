#pragma once
/// CLI11's types by name only. CLI11 2.1 is header-only and costs about 4 s of compile time in
/// every file that includes it, so a header that only takes a CLI::App& or holds a CLI::Option*
/// includes this; the files that add or parse options include <CLI/CLI.hpp> themselves.
namespace CLI {
class App;
class Option;
class Validator;
class ParseError;
}  // namespace CLI
