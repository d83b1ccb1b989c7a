// `lazo flash`: this build's firmware onto a UNO through its bootloader.
#include <sys/stat.h>
#include <CLI/CLI.hpp>

#include <memory>

#include "host/board/command_options.hpp"
#include "host/board/flash.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/options.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/record/firmware_image.hpp"

#ifndef LAZO_BUILD_DIR
#error "LAZO_BUILD_DIR names the host build tree (it builds the firmware as firmware_avr)"
#endif

namespace {

bool fileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace

namespace lazo {
namespace cli {

void addFlashCommand(CLI::App& app) {
  struct Options {
    board::FlashConfig config;
    bool build = false;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "flash",
      "Upload the firmware .hex to an Arduino UNO with avrdude (its bootloader, 115200 "
      "baud); builds the firmware first when this build's image is missing");
  board::addPortOptions(*c, opts->config.port, opts->config.portGlobs);
  c->add_option("--hex", opts->config.hex,
                "Firmware image to upload (default: this build's lazo.hex)")
      ->check(cli::inputFile(1 << 20));
  c->add_flag("--build", opts->build,
              "Run `cmake --build " LAZO_BUILD_DIR " --target firmware_avr` first");
  c->add_option("--avrdude", opts->config.avrdude, "avrdude program (name on PATH, or a path)")
      ->capture_default_str();
  board::addBaudOption(*c, opts->config.baud, "Bootloader baud rate (UNO optiboot: 115200)");
  c->add_flag("--dry-run", opts->config.dryRun, "Print the commands instead of running them");
  c->add_flag("--verbose,-v", opts->config.verbose, "Show avrdude's own output");
  c->callback([opts] {
    board::FlashConfig config = opts->config;
    const bool defaultImage = config.hex.empty();
    if (defaultImage) config.hex = hil::defaultFirmwarePath();
    // "Builds if needed": this build's image when it is missing, or always with --build.
    if (opts->build || (defaultImage && !fileExists(config.hex))) {
      config.buildCommand = {"cmake", "--build", LAZO_BUILD_DIR, "--target", "firmware_avr"};
    }
    // Records, checksums and addresses checked before avrdude sees the image (a built one is
    // checked by flash() after the build).
    if (config.buildCommand.empty()) record::readFirmwareImage(config.hex);
    board::flash(config);
  });
}

}  // namespace cli
}  // namespace lazo
