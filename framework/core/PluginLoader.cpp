#include "framework/core/PluginLoader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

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

std::vector<std::string> pluginSearchPath(const std::string& sceneDir) {
  std::vector<std::string> dirs;
  auto add = [&](const std::string& d) {
    if (d.empty()) return;
    std::string normal = fs::path(d).lexically_normal().string();
    for (const auto& known : dirs)
      if (known == normal) return;
    dirs.push_back(normal);
  };
  if (const char* env = std::getenv("SUTURA_PLUGIN_PATH")) {
    std::string list = env;
    for (std::size_t start = 0;;) {
      std::size_t colon = list.find(':', start);
      add(list.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  add(sceneDir);
  if (std::string bin = programDir(); !bin.empty()) add((fs::path(bin).parent_path() / "lib").string());
  return dirs;
}

bool isPluginLoaded(const std::string& name) {
  std::lock_guard<std::mutex> lock(pluginMutex());
  return loadedPlugins().count(name) != 0;
}

std::string loadPlugin(const std::string& name, const std::string& sceneDir, const SourceLocation& where) {
  std::lock_guard<std::mutex> lock(pluginMutex());
  if (!validPluginName(name))
    throw InputError("plugin name '" + name +
                         "' is not valid: letters, digits, '_' and '-' only (the library is libNAME.so)",
                     where);
  if (auto it = loadedPlugins().find(name); it != loadedPlugins().end()) return it->second;

  std::vector<std::string> dirs = pluginSearchPath(sceneDir);
  std::string fileName = "lib" + name + ".so";
  std::string file;
  for (const auto& d : dirs) {
    std::error_code ec;
    fs::path candidate = fs::path(d) / fileName;
    if (fs::is_regular_file(candidate, ec)) {
      file = candidate.string();
      break;
    }
  }
  if (file.empty()) {
    std::string searched;
    for (const auto& d : dirs) searched += "\n  " + d;
    throw InputError("plugin '" + name + "' not found: no " + fileName + " in" + searched +
                         "\nbuild the plugin, or add its folder to SUTURA_PLUGIN_PATH",
                     where);
  }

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
  loadedPlugins().emplace(name, file);
  return file;
}

}  // namespace sutura
