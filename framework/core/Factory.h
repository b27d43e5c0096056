#pragma once
// The component factory: XML name -> (category, one-line description, creator). Components
// register themselves with one line next to their class:
//
//   SUTURA_REGISTER_COMPONENT(NeoHookeanForceField, "NeoHookean", "forcefield",
//                             "Compressible neo-Hookean tetrahedra");
//
// and each component library (the built-in one, or a plugin loaded by <RequiredPlugin>)
// has one entry point, in one of its source files:
//
//   SUTURA_COMPONENT_LIBRARY("myplugin");
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/base/ClosestWords.h"

namespace sutura {

class Component;

// The documentation of one field, taken from a default-constructed component.
struct FieldDoc {
  std::string name, type, defaultText, unit, help, constraint;
  bool required = false;
};

struct ComponentInfo {
  std::string name;         // XML element name
  std::string category;     // "forcefield", "solver", "core", ...
  std::string description;  // one line
  std::string library;      // "builtin" or the plugin's name
  std::function<std::unique_ptr<Component>()> create;
};

class Factory {
 public:
  static Factory& instance();

  void add(ComponentInfo info);  // a second registration of a name is recorded in conflicts()
  const ComponentInfo* find(std::string_view name) const;
  // nullptr when the name is unknown; the component knows its className().
  std::unique_ptr<Component> create(std::string_view name) const;
  // All components, sorted by category then name.
  std::vector<const ComponentInfo*> all() const;
  // Registered names closest to `name` (edit distance), best first.
  std::vector<std::string> closestNames(std::string_view name, std::size_t max = 3) const;
  static std::vector<FieldDoc> fieldDocs(const ComponentInfo& info);

  // Libraries: registrations made while a library loads are tagged with its name.
  void beginLibrary(std::string name) { currentLibrary_ = std::move(name); }
  void endLibrary() { currentLibrary_ = "builtin"; }
  void addLibrary(std::string name);  // called by SUTURA_COMPONENT_LIBRARY's registrar
  const std::vector<std::string>& libraries() const { return libraries_; }
  // "Name registered by a and by b" lines; empty when all names are unique.
  const std::vector<std::string>& conflicts() const { return conflicts_; }

 private:
  Factory() = default;
  std::vector<ComponentInfo> components_;
  std::vector<std::string> libraries_;
  std::vector<std::string> conflicts_;
  std::string currentLibrary_ = "builtin";
};

template <class C>
struct ComponentRegistrar {
  ComponentRegistrar(const char* xmlName, const char* category, const char* description) {
    Factory::instance().add(
        {xmlName, category, description, {}, [] { return std::unique_ptr<Component>(new C()); }});
  }
};

struct LibraryRegistrar {
  explicit LibraryRegistrar(const char* name) { Factory::instance().addLibrary(name); }
};

}  // namespace sutura

#define SUTURA_CONCAT_IMPL(a, b) a##b
#define SUTURA_CONCAT(a, b) SUTURA_CONCAT_IMPL(a, b)

// Also checks, at compile time, that no field member of Class hides a method of Component
// (SUTURA_CHECK_FIELD_NAMES, Component.h).
#define SUTURA_REGISTER_COMPONENT(Class, xmlName, category, description)                                  \
  SUTURA_CHECK_FIELD_NAMES(Class)                                                                         \
  static const ::sutura::ComponentRegistrar<Class> SUTURA_CONCAT(suturaComponentRegistrar_, __COUNTER__)( \
      xmlName, category, description)

// The entry point of a component library: its name, found with dlsym by the plugin loader.
#define SUTURA_COMPONENT_LIBRARY(libraryName)                                                     \
  extern "C" __attribute__((visibility("default"))) const char* sutura_component_library_name() { \
    return libraryName;                                                                           \
  }                                                                                               \
  static const ::sutura::LibraryRegistrar SUTURA_CONCAT(suturaLibraryRegistrar_, __COUNTER__)(libraryName)
