#pragma once
/// Firmware images on the host: an Intel .hex or an AVR .elf read and checked before anything
/// runs it (every record's checksum, addresses inside the ATmega328P's 32 KB of flash, all the
/// chunks), and the controller record the image carries in its descriptor
/// (firmware/core/image_descriptor.hpp), found by its marker.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/core/board.hpp"
#include "firmware/core/image_descriptor.hpp"

namespace lazo {
namespace record {

constexpr uint32_t kFlashBytes = board::kFlashBytes;

struct FirmwareImage {
  std::string path;
  std::vector<uint8_t> flash;  ///< from address 0; bytes no record wrote are 0xFF (erased)
  uint32_t used = 0;           ///< one past the highest address written
};

/// Reads path (.hex, or .elf by its extension). Throws std::runtime_error naming the file and
/// what is wrong: missing, not a regular file, larger than 1 MB, a malformed or truncated record,
/// a bad checksum (with the line), data outside the flash, no data, no end record.
FirmwareImage readFirmwareImage(const std::string& path);
/// An Intel .hex already read (path names it in messages), with the same checks.
FirmwareImage parseHex(const std::string& text, const std::string& path);

/// The descriptor in an image, if it carries one (an image built before lazo 0.2 does not).
/// Throws std::runtime_error when a marker is found but what follows it is not a descriptor this
/// lazo can read (size, version).
std::optional<core::ImageDescriptor> findDescriptor(const FirmwareImage& image);

/// The descriptor, or an error that says the image has none and what to do.
core::ImageDescriptor requireDescriptor(const FirmwareImage& image);

}  // namespace record
}  // namespace lazo
