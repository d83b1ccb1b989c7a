#pragma once
/// What an AVR .elf says beyond its flash: its symbols and its sections (libelf).
#include <cstdint>
#include <optional>
#include <string>

namespace lazo {
namespace hil {

/// Byte address in flash of the first function whose name starts with `name` (a prefix names a
/// clone too: ".constprop.N" suffixes vary with the compiler); nothing when there is none.
/// Throws std::runtime_error when the file cannot be read.
std::optional<uint32_t> elfSymbolAddress(const std::string& path, const std::string& name);

/// Static RAM of an .elf: the sizes of its .data and .bss sections (what avr-size calls "Data"
/// without .noinit), B. Throws std::runtime_error when the file cannot be read as an ELF.
uint32_t elfStaticRam(const std::string& path);

/// The path names an .elf (by its extension, as the image reader decides).
bool isElfPath(const std::string& path);

}  // namespace hil
}  // namespace lazo
