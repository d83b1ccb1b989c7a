#include "host/hil/elf_image.hpp"

#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <functional>
#include <stdexcept>

namespace lazo {
namespace hil {

namespace {

// Calls visit for every section of the .elf until it returns true.
void forEachSection(const std::string& path,
                    const std::function<bool(Elf*, Elf_Scn*, const GElf_Shdr&)>& visit) {
  if (elf_version(EV_CURRENT) == EV_NONE) throw std::runtime_error("libelf: version mismatch");
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  Elf* elf = elf_begin(fd, ELF_C_READ, nullptr);
  if (!elf || elf_kind(elf) != ELF_K_ELF) {
    if (elf) elf_end(elf);
    ::close(fd);
    throw std::runtime_error(path + " is not an ELF file");
  }
  Elf_Scn* section = nullptr;
  while ((section = elf_nextscn(elf, section)) != nullptr) {
    GElf_Shdr header;
    if (gelf_getshdr(section, &header) && visit(elf, section, header)) break;
  }
  elf_end(elf);
  ::close(fd);
}

}  // namespace

bool isElfPath(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".elf") == 0;
}

std::optional<uint32_t> elfSymbolAddress(const std::string& path, const std::string& name) {
  std::optional<uint32_t> address;
  forEachSection(path, [&](Elf* elf, Elf_Scn* section, const GElf_Shdr& header) {
    if (header.sh_type != SHT_SYMTAB || header.sh_entsize == 0) return false;
    Elf_Data* data = elf_getdata(section, nullptr);
    const size_t count = header.sh_size / header.sh_entsize;
    for (size_t i = 0; i < count; ++i) {
      GElf_Sym symbol;
      if (!gelf_getsym(data, int(i), &symbol)) continue;
      const char* symbolName = elf_strptr(elf, header.sh_link, symbol.st_name);
      if (symbolName && std::strncmp(symbolName, name.c_str(), name.size()) == 0) {
        address = uint32_t(symbol.st_value);
        return true;
      }
    }
    return false;
  });
  return address;
}

uint32_t elfStaticRam(const std::string& path) {
  uint32_t bytes = 0;
  forEachSection(path, [&](Elf* elf, Elf_Scn*, const GElf_Shdr& header) {
    size_t names = 0;
    if (elf_getshdrstrndx(elf, &names) != 0) return true;
    const char* name = elf_strptr(elf, names, header.sh_name);
    if (name && (std::strcmp(name, ".data") == 0 || std::strcmp(name, ".bss") == 0)) {
      bytes += uint32_t(header.sh_size);
    }
    return false;
  });
  return bytes;
}

}  // namespace hil
}  // namespace lazo
