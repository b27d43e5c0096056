#include "framework/core/PluginLoader.h"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>

#include "framework/base/PrintableText.h"
#include "framework/core/ElfSymbols.h"
#include "framework/core/Factory.h"

namespace sutura {

namespace fs = std::filesystem;

namespace {

// name -> file loaded. Libraries stay loaded for the life of the process: the factory keeps
// pointers to their creators.
std::map<std::string, std::string>& loadedPlugins() {
  static std::map<std::string, std::string> loaded;
  return loaded;
}

std::mutex& pluginMutex() {
  static std::mutex m;
  return m;
}

struct Policy {
  bool allowed = true;
  std::vector<std::string> dirs;  // --plugin-dir
};
Policy& policy() {
  static Policy p;
  return p;
}

// The folder of the running program (build/bin), "" when unknown.
std::string programDir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

// Plugin names become file names: letters, digits, '_' and '-' only (no paths).
bool validPluginName(const std::string& name) {
  if (name.empty() || name.size() > 100) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

// Tags factory registrations with the library's name while it loads, whatever happens.
struct LibraryScope {
  explicit LibraryScope(const std::string& name) { Factory::instance().beginLibrary(name); }
  ~LibraryScope() { Factory::instance().endLibrary(); }
};

}  // namespace

std::vector<std::string> pluginSearchPath() {
  std::vector<std::string> dirs;
  auto add = [&](const std::string& d) {
    // Only absolute folders: a relative one would mean another folder in every working folder.
    if (d.empty() || d.front() != '/') return;
    std::string normal = fs::path(d).lexically_normal().string();
    for (const auto& known : dirs)
      if (known == normal) return;
    dirs.push_back(normal);
  };
  for (const auto& d : policy().dirs) add(d);
  if (const char* env = std::getenv("SUTURA_PLUGIN_PATH")) {
    std::string list = env;
    for (std::size_t start = 0;;) {
      std::size_t colon = list.find(':', start);
      add(list.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  if (std::string bin = programDir(); !bin.empty()) add((fs::path(bin).parent_path() / "lib").string());
  return dirs;
}

void setPluginDirs(std::vector<std::string> absoluteDirs) {
  std::lock_guard<std::mutex> lock(pluginMutex());
  policy().dirs = std::move(absoluteDirs);
}

void setPluginsAllowed(bool allowed) {
  std::lock_guard<std::mutex> lock(pluginMutex());
  policy().allowed = allowed;
}

bool pluginsAllowed() {
  std::lock_guard<std::mutex> lock(pluginMutex());
  return policy().allowed;
}

std::string pluginFileProblem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "cannot be examined";
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  if (st.st_mode & (S_IWGRP | S_IWOTH))
    return "is writable by other users (group or world): anyone could change the code it runs; "
           "chmod go-w it";
  if (st.st_uid != ::getuid() && st.st_uid != 0) return "belongs to another user (neither you nor root)";
  return {};
}

bool isPluginLoaded(const std::string& name) {
  std::lock_guard<std::mutex> lock(pluginMutex());
  return loadedPlugins().count(name) != 0;
}

namespace {

// The plugin's library file: the first libNAME.so on the search path, symbolic links
// resolved, vetted (owner, permissions, entry point) before dlopen runs any of its code.
std::string findPluginFile(const std::string& name, const SourceLocation& where) {
  const std::vector<std::string> dirs = pluginSearchPath();
  const std::string fileName = "lib" + name + ".so";
  for (const auto& d : dirs) {
    std::error_code ec;
    fs::path candidate = fs::path(d) / fileName;
    if (!fs::exists(candidate, ec)) continue;
    fs::path real = fs::canonical(candidate, ec);
    if (ec) throw InputError("plugin '" + name + "': cannot resolve " + candidate.string(), where);
    if (std::string why = pluginFileProblem(real.string()); !why.empty())
      throw InputError("plugin '" + name + "': " + real.string() + " " + why + "; it was not loaded", where);
    // Its entry point, read from the file: a library that is no sutura plugin is refused
    // before dlopen runs its constructors.
    std::string why;
    if (!elfDefinesSymbol(real.string(), "sutura_component_library_name", why))
      throw InputError("plugin '" + name + "' (" + real.string() +
                           ") is not a sutura component library: it " + why +
                           " (SUTURA_COMPONENT_LIBRARY(\"" + name + "\")); it was not loaded",
                       where);
    return real.string();
  }
  std::string searched;
  for (const auto& d : dirs) searched += "\n  " + d;
  throw InputError("plugin '" + name + "' not found: no " + fileName + " in" + searched +
                       "\nbuild the plugin, or add its folder to SUTURA_PLUGIN_PATH (absolute) or give "
                       "--plugin-dir DIR; a scene's own folder is never searched",
                   where);
}

// Opens the vetted library, whose static registrations then add its components, and checks
// that it declares the name it was loaded by and registers no name twice.
void openPluginFile(const std::string& name, const std::string& file, const SourceLocation& where) {
  Factory& factory = Factory::instance();
  std::size_t conflictsBefore = factory.conflicts().size();
  void* handle = nullptr;
  {
    LibraryScope scope(name);
    dlerror();
    handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  }
  if (!handle) {
    const char* why = dlerror();
    throw InputError("cannot load plugin '" + name + "' from " + file + ": " + (why ? why : "unknown error"),
                     where);
  }
  // Never dlclose: components it registered point into it.
  using NameFunction = const char* (*)();
  auto entry = reinterpret_cast<NameFunction>(dlsym(handle, "sutura_component_library_name"));
  if (!entry)
    throw InputError("plugin '" + name + "' (" + file + ") is not a sutura component library: it has no " +
                         "SUTURA_COMPONENT_LIBRARY(\"" + name + "\") entry point",
                     where);
  std::string declared = entry() ? entry() : "";
  if (declared != name)
    throw InputError("plugin '" + name + "' (" + file + ") declares itself as '" + declared +
                         "'; the library name and SUTURA_COMPONENT_LIBRARY must agree",
                     where);
  if (factory.conflicts().size() > conflictsBefore) {
    std::string text;
    for (std::size_t k = conflictsBefore; k < factory.conflicts().size(); ++k)
      text += (k > conflictsBefore ? "; " : "") + factory.conflicts()[k];
    throw InputError("plugin '" + name + "' (" + file + ") registers names that already exist: " + text,
                     where);
  }
}

}  // namespace

std::string loadPlugin(const std::string& name, const SourceLocation& where) {
  std::lock_guard<std::mutex> lock(pluginMutex());
  if (!policy().allowed)
    throw InputError("plugin '" + printableText(name) +
                         "' refused: plugins are switched off (--no-plugins); a plugin is code, and "
                         "loading one means trusting whoever wrote it",
                     where);
  if (!validPluginName(name))
    throw InputError("plugin name '" + printableText(name) +
                         "' is not valid: letters, digits, '_' and '-' only (the library is libNAME.so)",
                     where);
  if (auto it = loadedPlugins().find(name); it != loadedPlugins().end()) return it->second;
  const std::string file = findPluginFile(name, where);
  openPluginFile(name, file, where);
  loadedPlugins().emplace(name, file);
  std::cerr << "sutura: loaded plugin " << name << " from " << file << '\n';
  return file;
}

}  // namespace sutura
