#pragma once
// The base of every scene component. A component declares typed fields (Data, Link) as
// members, validates them in init() and does its work, if any, in run().
//
//   class Echo : public Component {
//    public:
//     Data<std::string> text{this, "text", "", "What to print"};
//     void run(RunContext& ctx) override { info(text()); }
//   };
//   SUTURA_REGISTER_COMPONENT(Echo, "Echo", "core", "Prints a text when the scene runs");
//
// Lifecycle (driven by Scene): Created -> Parsed (fields read) -> Linked (links bound) ->
// Initialized (init() done) -> Ran (run() done); Failed when a step threw.
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "framework/base/Error.h"
#include "framework/core/Data.h"
#include "framework/core/Factory.h"
#include "framework/core/Link.h"
#include "framework/core/Messages.h"
#include "framework/core/RunContext.h"

namespace sutura {

class Node;

enum class ComponentState { Created, Parsed, Linked, Initialized, Ran, Failed };
const char* componentStateName(ComponentState state);

class Component {
 public:
  Component();
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  // Validate the fields, compute what later steps need. Links are bound, and the components
  // they point to are initialized first (otherwise document order, depth-first).
  virtual void init() {}
  // The work done when the scene runs (solve, export, ...). Most components have none.
  virtual void run(RunContext& context) { (void)context; }
  // Lines `sutura check` prints about this component after init (sizes, quality, ...);
  // none by default.
  virtual std::vector<std::string> summary() const { return {}; }

  // Field "name": given in the scene, else the class name (made unique among siblings).
  const std::string& name() const { return name_.value(); }
  // Registered XML name ("NeoHookean"); the C++ class name when not created by the factory.
  std::string className() const;
  // "/suture/NeoHookean"; "NeoHookean" when not in a scene.
  std::string path() const;
  // "suture/NeoHookean": the path as --set and metrics.json name the component.
  std::string settingPath() const;
  // How messages name the component: "NeoHookean 'suture/tissue'" (class, then the path
  // as --set takes it).
  std::string label() const;
  const SourceLocation& location() const { return location_; }
  Node* node() const { return node_; }
  ComponentState state() const { return state_; }

  // Stops with an InputError naming this component's file:line, path and the field.
  [[noreturn]] void fail(const BaseData& field, const std::string& message) const;
  [[noreturn]] void fail(const std::string& field, const std::string& message) const;
  [[noreturn]] void fail(const std::string& message) const;
  void warn(const std::string& message) const;
  void info(const std::string& message) const;
  Messages& messages() const;

  const std::vector<BaseData*>& fields() const { return fields_; }
  BaseData* findField(std::string_view name) const;

  // --- framework use ---
  void addField(BaseData* field);  // called by BaseData's constructor
  void setClassName(std::string name) { className_ = std::move(name); }
  void setLocation(SourceLocation where) { location_ = std::move(where); }
  void setNode(Node* node) { node_ = node; }
  void setMessages(Messages* messages) { messages_ = messages; }
  void setState(ComponentState state) { state_ = state; }
  void setDefaultName(std::string name);  // when the scene gave no name
  Data<std::string>& nameField() { return name_; }

 private:
  std::vector<BaseData*> fields_;
  std::string className_;
  SourceLocation location_;
  Node* node_ = nullptr;
  Messages* messages_ = nullptr;
  ComponentState state_ = ComponentState::Created;

 protected:
  Data<std::string> name_{this, "name", "",
                          "Name of this component, unique in its node (default: the component's type)"};
};

// The public methods of Component, for the field-name check below: keep in step with the
// class (tests/unit/core/test_field_names.cpp fails to compile on a name that is not one).
// clang-format off
#define SUTURA_COMPONENT_METHOD_NAMES(X, A)                                                  \
  X(A, init) X(A, run) X(A, summary)                                                         \
  X(A, name) X(A, className) X(A, path) X(A, label) X(A, location) X(A, node) X(A, state)     \
  X(A, fail) X(A, warn) X(A, info) X(A, messages) X(A, fields) X(A, findField)               \
  X(A, addField) X(A, setClassName) X(A, setLocation) X(A, setNode) X(A, setMessages)        \
  X(A, setState) X(A, setDefaultName) X(A, nameField)
// clang-format on

// A field must not hide a method of Component (docs/architecture.md, "Object model"): in
// `Data<bool> summary{this, "summary", ...}`, `exporter.summary()` would be the field, no
// longer Component::summary(). The compiler's own name lookup decides: `&T::summary` is a
// pointer to a data member exactly when a member of T (or of a base between T and
// Component) hides the method. SUTURA_REGISTER_COMPONENT applies the check to every
// registered component (a plugin's too), so a hiding field does not compile.
namespace detail {
#define SUTURA_DETAIL_DATA_MEMBER_TEST(unused, method)                  \
  template <class T, class = void>                                      \
  struct DataMemberNamed_##method : std::false_type {};                 \
  template <class T>                                                    \
  struct DataMemberNamed_##method<T, std::void_t<decltype(&T::method)>> \
      : std::is_member_object_pointer<decltype(&T::method)> {};
SUTURA_COMPONENT_METHOD_NAMES(SUTURA_DETAIL_DATA_MEMBER_TEST, )
#undef SUTURA_DETAIL_DATA_MEMBER_TEST

#define SUTURA_DETAIL_OR_DATA_MEMBER(T, method) || DataMemberNamed_##method<T>::value
// True when a data member of T hides one of Component's methods.
template <class T>
constexpr bool fieldHidesComponentMethod() {
  return false SUTURA_COMPONENT_METHOD_NAMES(SUTURA_DETAIL_OR_DATA_MEMBER, T);
}
#undef SUTURA_DETAIL_OR_DATA_MEMBER
}  // namespace detail

}  // namespace sutura

// One static_assert per method name, so that the error names the field.
#define SUTURA_DETAIL_ASSERT_NOT_HIDDEN(Class, method)                                                  \
  static_assert(!::sutura::detail::DataMemberNamed_##method<Class>::value, #Class                       \
                ": a field member named '" #method "' hides Component::" #method "(); name it " #method \
                "Field or " #method "Link (docs/architecture.md, Object model)");
#define SUTURA_CHECK_FIELD_NAMES(Class) SUTURA_COMPONENT_METHOD_NAMES(SUTURA_DETAIL_ASSERT_NOT_HIDDEN, Class)

#include "framework/core/Node.h"
