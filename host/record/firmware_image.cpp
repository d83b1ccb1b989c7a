#include "host/record/firmware_image.hpp"

#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace lazo {
namespace record {

namespace {

constexpr off_t kMaxFileBytes = 1 << 20;

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void requireRegularFile(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    throw std::runtime_error("firmware " + path + " is missing or unreadable (" +
                             std::strerror(errno) +
                             "): build it with `cmake --build build` (or pass --firmware)");
  }
  if (!S_ISREG(st.st_mode)) throw std::runtime_error("firmware " + path + " is not a regular file");
  if (st.st_size > kMaxFileBytes) {
    throw std::runtime_error("firmware " + path + " is larger than 1 MB: not an UNO image");
  }
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

void write(FirmwareImage& image, uint32_t address, const std::vector<uint8_t>& data,
           const std::string& where) {
  if (address + data.size() > kFlashBytes) {
    std::ostringstream m;
    m << where << ": data at 0x" << std::hex << address << " lies outside the ATmega328P's 32 KB "
      << "of flash";
    throw std::runtime_error(m.str());
  }
  std::copy(data.begin(), data.end(), image.flash.begin() + address);
  image.used = std::max<uint32_t>(image.used, uint32_t(address + data.size()));
}

}  // namespace

FirmwareImage parseHex(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  FirmwareImage image{path, std::vector<uint8_t>(kFlashBytes, 0xFF), 0};
  std::string line;
  size_t number = 0;
  uint32_t base = 0;
  bool end = false, data = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(number);
    if (end) throw std::runtime_error(where + ": a record after the end-of-file record");
    if (line[0] != ':' || line.size() < 11 || line.size() % 2 == 0) {
      throw std::runtime_error(where + ": not an Intel hex record");
    }
    std::vector<uint8_t> bytes;
    for (size_t i = 1; i + 1 < line.size(); i += 2) {
      const int hi = hexDigit(line[i]), lo = hexDigit(line[i + 1]);
      if (hi < 0 || lo < 0) throw std::runtime_error(where + ": a character that is not hex");
      bytes.push_back(uint8_t(hi * 16 + lo));
    }
    const size_t count = bytes[0];
    if (bytes.size() != count + 5) throw std::runtime_error(where + ": truncated record");
    uint8_t sum = 0;
    for (uint8_t b : bytes) sum = uint8_t(sum + b);
    if (sum != 0) throw std::runtime_error(where + ": checksum does not match");
    const uint32_t offset = uint32_t(bytes[1]) << 8 | bytes[2];
    const uint8_t type = bytes[3];
    const std::vector<uint8_t> payload(bytes.begin() + 4, bytes.end() - 1);
    switch (type) {
      case 0:
        write(image, base + offset, payload, where);
        data = data || !payload.empty();
        break;
      case 1:
        end = true;
        break;
      case 2:  // extended segment address
        if (count != 2) throw std::runtime_error(where + ": bad segment address record");
        base = (uint32_t(payload[0]) << 8 | payload[1]) << 4;
        break;
      case 4:  // extended linear address
        if (count != 2) throw std::runtime_error(where + ": bad linear address record");
        base = (uint32_t(payload[0]) << 8 | payload[1]) << 16;
        break;
      case 3:
      case 5:  // start addresses: not used by the AVR
        break;
      default:
        throw std::runtime_error(where + ": unknown record type " + std::to_string(type));
    }
  }
  if (!end) throw std::runtime_error(path + ": no end-of-file record (truncated file?)");
  if (!data) throw std::runtime_error(path + ": holds no flash data");
  return image;
}

namespace {

FirmwareImage readHex(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read firmware " + path + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return parseHex(text.str(), path);
}

FirmwareImage readElf(const std::string& path) {
  if (elf_version(EV_CURRENT) == EV_NONE) throw std::runtime_error("libelf: version mismatch");
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0)
    throw std::runtime_error("cannot read firmware " + path + ": " + std::strerror(errno));
  Elf* elf = elf_begin(fd, ELF_C_READ, nullptr);
  FirmwareImage image{path, std::vector<uint8_t>(kFlashBytes, 0xFF), 0};
  try {
    GElf_Ehdr header;
    if (!elf || elf_kind(elf) != ELF_K_ELF || !gelf_getehdr(elf, &header) ||
        header.e_machine != EM_AVR) {
      throw std::runtime_error(path + " is not an AVR .elf");
    }
    size_t segments = 0;
    elf_getphdrnum(elf, &segments);
    bool data = false;
    for (size_t i = 0; i < segments; ++i) {
      GElf_Phdr ph;
      if (!gelf_getphdr(elf, int(i), &ph) || ph.p_type != PT_LOAD || ph.p_filesz == 0) continue;
      // Program memory is loaded at its physical address below 0x800000 (data space above).
      if (ph.p_paddr >= 0x800000) continue;
      // Checked before the allocation and the cast: the header's numbers are the file's word.
      if (ph.p_filesz > kFlashBytes || ph.p_paddr + ph.p_filesz > kFlashBytes) {
        std::ostringstream m;
        m << path << ": a segment at 0x" << std::hex << ph.p_paddr << " of 0x" << ph.p_filesz
          << " bytes lies outside the ATmega328P's 32 KB of flash";
        throw std::runtime_error(m.str());
      }
      std::vector<uint8_t> bytes(ph.p_filesz);
      if (::pread(fd, bytes.data(), bytes.size(), off_t(ph.p_offset)) != ssize_t(bytes.size())) {
        throw std::runtime_error(path + ": truncated segment");
      }
      write(image, uint32_t(ph.p_paddr), bytes, path);
      data = true;
    }
    if (!data) throw std::runtime_error(path + ": holds no flash data");
  } catch (...) {
    if (elf) elf_end(elf);
    ::close(fd);
    throw;
  }
  elf_end(elf);
  ::close(fd);
  return image;
}

}  // namespace

FirmwareImage readFirmwareImage(const std::string& path) {
  requireRegularFile(path);
  return endsWith(path, ".elf") ? readElf(path) : readHex(path);
}

std::optional<core::ImageDescriptor> findDescriptor(const FirmwareImage& image) {
  const auto& f = image.flash;
  const auto* marker = reinterpret_cast<const uint8_t*>(core::kImageMarker);
  const auto at = std::search(f.begin(), f.begin() + image.used, marker, marker + 8);
  if (at == f.begin() + image.used) return std::nullopt;
  const size_t offset = size_t(at - f.begin());
  if (offset + sizeof(core::ImageDescriptor) > image.used ||
      f[offset + 8] != sizeof(core::ImageDescriptor)) {
    throw std::runtime_error(image.path + ": its descriptor has another layout (" +
                             std::to_string(offset + 8 < f.size() ? f[offset + 8] : 0) +
                             " bytes) than this lazo reads: rebuild the firmware or update lazo");
  }
  core::ImageDescriptor d;
  std::memcpy(&d, f.data() + offset, sizeof d);
  if (d.defaults.controller.format != core::kRecordFormat) {
    throw std::runtime_error(image.path + ": controller record format " +
                             std::to_string(d.defaults.controller.format) + ", this lazo reads " +
                             std::to_string(core::kRecordFormat));
  }
  return d;
}

core::ImageDescriptor requireDescriptor(const FirmwareImage& image) {
  const auto d = findDescriptor(image);
  if (!d) {
    throw std::runtime_error(image.path +
                             " carries no lazo descriptor (not a lazo image, or built before "
                             "lazo 0.2): its controller is unknown, so nothing can be compared "
                             "with it");
  }
  return *d;
}

}  // namespace record
}  // namespace lazo
