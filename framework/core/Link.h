#pragma once
// A field that names another object of the scene: "@name" (a component or child node of
// this component's node), "@a/b/c" (relative to this node), "@/a/b" (from the root),
// "@../x" (from the parent node). Resolved once, after parsing and before init; never by
// searching up the tree.
//
//   Link<MeshProvider> mesh{this, "mesh", "Mesh to read (e.g. @/breast)"};
//   RequiredLink<MechanicalState> stateLink{this, "state", "..."};  // not `state`: Component::state()
//   ... mesh.get()->mesh() ...   // valid from init() on
//
// T may be any class a component implements (dynamic_cast), or Node to name a node.
#include <string>
#include <type_traits>

#include "framework/core/Data.h"

namespace sutura {

class Node;
// "/path/name (ClassName)", for messages.
std::string describeComponent(const Component* component);

class BaseLink : public BaseData {
 public:
  BaseLink(Component* owner, const char* name, std::string help, bool required)
      : BaseData(owner, name, std::move(help), std::string(), required, Constraint{}) {}

  std::string typeName() const override { return "link to " + targetTypeName(); }
  std::string defaultText() const override { return {}; }
  std::string valueText() const override { return path_.empty() ? std::string() : "@" + path_; }
  bool hasDefault() const override { return !isRequired(); }
  bool isComponentLink() const override { return true; }
  const BaseData* source() const override { return nullptr; }
  bool bindSource(const BaseData&) override { return false; }
  std::string checkValue() const override { return {}; }

  // The path as written, without '@' ("" when not set).
  const std::string& linkPath() const { return path_; }
  virtual std::string targetTypeName() const = 0;
  // --- framework use: binds the resolved object; returns "" or why it does not fit.
  virtual std::string bind(Component* component, Node* node) = 0;
  virtual bool isBound() const = 0;

 protected:
  std::optional<std::string> parseValue(std::string_view text, const ParseContext& context) override;

 private:
  std::string path_;
};

template <class T>
class Link : public BaseLink {
 public:
  Link(Component* owner, const char* name, std::string help)
      : BaseLink(owner, name, std::move(help), false) {}

  T* get() const { return target_; }
  T* operator->() const { return target_; }
  explicit operator bool() const { return target_ != nullptr; }

  std::string targetTypeName() const override { return readableTypeName(typeid(T)); }
  std::string bind(Component* component, Node* node) override {
    if constexpr (std::is_same_v<T, Node>) {
      if (!node) return "names a component, but a node is expected";
      target_ = node;
      return {};
    } else {
      if (!component) return "names a node, but a component (" + targetTypeName() + ") is expected";
      T* typed = dynamic_cast<T*>(component);
      if (!typed) return "names " + describeComponent(component) + ", which is not a " + targetTypeName();
      target_ = typed;
      return {};
    }
  }
  bool isBound() const override { return target_ != nullptr; }

 protected:
  Link(Component* owner, const char* name, std::string help, bool required)
      : BaseLink(owner, name, std::move(help), required) {}

 private:
  T* target_ = nullptr;
};

template <class T>
class RequiredLink : public Link<T> {
 public:
  RequiredLink(Component* owner, const char* name, std::string help)
      : Link<T>(owner, name, std::move(help), true) {}
};

}  // namespace sutura
