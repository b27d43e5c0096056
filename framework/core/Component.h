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

  // Validate the fields, compute what later steps need. Links are bound, sources of links
  // are initialized when they come earlier in the document (document order, depth-first).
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

}  // namespace sutura

#include "framework/core/Node.h"
