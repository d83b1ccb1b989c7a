#pragma once
/// The descriptor every firmware image carries in flash, so that the host reads the record an
/// image runs from the image itself (a .hex without symbols too): it scans the flash bytes for
/// kImageMarker and reads the descriptor that starts there.
#include <stdint.h>

#include "controller_record.hpp"

namespace lazo {
namespace core {

/// 0.3: the state in ten lines, each short enough to share a period with a checked telemetry line;
/// 0.4: the answer to "?" opens with "#fw", "#boot" is only printed at a start (host/board's
/// BenchLink refuses a board of another version by either line); 0.5: the square wave's half
/// period, `half S` and the "#sq" line (the boot line's text says the version too).
constexpr uint8_t kFirmwareVersionMajor = 0;
constexpr uint8_t kFirmwareVersionMinor = 5;

/// 8 bytes that open the descriptor; the marker is not text that the image prints.
constexpr char kImageMarker[8] = {'l', 'a', 'z', 'o', '-', 'i', 'm', 'g'};

struct ImageDescriptor {
  char marker[8];           ///< kImageMarker
  uint8_t descriptorBytes;  ///< sizeof(ImageDescriptor), so a reader can tell the layout
  uint8_t firmwareMajor;
  uint8_t firmwareMinor;
  uint8_t reserved;   ///< 0
  Settings defaults;  ///< what the image runs when its EEPROM holds no valid settings
};
static_assert(sizeof(ImageDescriptor) == 12 + sizeof(Settings), "no padding");

constexpr ImageDescriptor imageDescriptor() {
  return ImageDescriptor{{kImageMarker[0], kImageMarker[1], kImageMarker[2], kImageMarker[3],
                          kImageMarker[4], kImageMarker[5], kImageMarker[6], kImageMarker[7]},
                         uint8_t(sizeof(ImageDescriptor)),
                         kFirmwareVersionMajor,
                         kFirmwareVersionMinor,
                         0,
                         defaultSettings()};
}

}  // namespace core
}  // namespace lazo
