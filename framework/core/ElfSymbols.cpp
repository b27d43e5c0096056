#include "framework/core/ElfSymbols.h"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

namespace sutura {

namespace {

bool readAt(std::ifstream& in, std::uint64_t offset, void* into, std::uint64_t size, std::uint64_t fileSize) {
  if (offset > fileSize || size > fileSize - offset) return false;
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(static_cast<char*>(into), static_cast<std::streamsize>(size));
  return static_cast<std::uint64_t>(in.gcount()) == size;
}

}  // namespace

bool elfDefinesSymbol(const std::string& path, const std::string& name, std::string& why) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    why = "cannot be read";
    return false;
  }
  const std::uint64_t fileSize = static_cast<std::uint64_t>(in.tellg());
  Elf64_Ehdr header{};
  if (!readAt(in, 0, &header, sizeof header, fileSize) || std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0 ||
      header.e_ident[EI_CLASS] != ELFCLASS64 || header.e_type != ET_DYN ||
      header.e_shentsize != sizeof(Elf64_Shdr) || header.e_shnum == 0 || header.e_shnum > 65000) {
    why = "is not a 64-bit ELF shared library";
    return false;
  }
  std::vector<Elf64_Shdr> sections(header.e_shnum);
  if (!readAt(in, header.e_shoff, sections.data(), sections.size() * sizeof(Elf64_Shdr), fileSize)) {
    why = "has a damaged section table";
    return false;
  }
  for (const Elf64_Shdr& s : sections) {
    if (s.sh_type != SHT_DYNSYM || s.sh_link >= sections.size() || s.sh_entsize != sizeof(Elf64_Sym))
      continue;
    const Elf64_Shdr& strings = sections[s.sh_link];
    if (s.sh_size > fileSize || strings.sh_size > fileSize) break;
    std::vector<Elf64_Sym> symbols(s.sh_size / sizeof(Elf64_Sym));
    std::vector<char> names(strings.sh_size + 1, '\0');
    if (!readAt(in, s.sh_offset, symbols.data(), symbols.size() * sizeof(Elf64_Sym), fileSize) ||
        !readAt(in, strings.sh_offset, names.data(), strings.sh_size, fileSize))
      break;
    for (const Elf64_Sym& sym : symbols)
      if (sym.st_name < strings.sh_size && sym.st_shndx != SHN_UNDEF && name == &names[sym.st_name])
        return true;
    why = "does not define " + name;
    return false;
  }
  why = "has no dynamic symbol table";
  return false;
}

}  // namespace sutura
