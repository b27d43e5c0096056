#pragma once
// Reads the dynamic symbol table of an ELF shared library without loading it, so that a
// library that is not a sutura plugin is refused before dlopen() runs any of its code
// (its constructors run at dlopen).
#include <string>

namespace sutura {

// True when the ELF file at `path` defines the dynamic symbol `name`. False, with `why`
// set, when it does not or the file is not a readable 64-bit ELF shared object.
bool elfDefinesSymbol(const std::string& path, const std::string& name, std::string& why);

}  // namespace sutura
