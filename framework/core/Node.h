#pragma once
// A node of the scene tree (<Node name="...">): components and child nodes, kept in
// document order. The root is the <Scene> element.
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

#include "framework/core/Component.h"

namespace sutura {

class Scene;

class Node {
 public:
  Node(std::string name, Node* parent, Scene* scene)
      : name_(std::move(name)), parent_(parent), scene_(scene) {}
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  std::string path() const;  // "/" for the root, "/suture/left" below
  Node* parent() const { return parent_; }
  Scene* scene() const { return scene_; }
  const SourceLocation& location() const { return location_; }

  const std::vector<Node*>& children() const { return children_; }
  const std::vector<Component*>& components() const { return components_; }
  // Components and child nodes in document order.
  using Entry = std::variant<Component*, Node*>;
  const std::vector<Entry>& entries() const { return entries_; }

  // By name, in constant time (a hashed index: scenes with many thousands of siblings load
  // in linear time). nullptr when none.
  Node* child(std::string_view name) const;
  Component* component(std::string_view name) const;  // by name()

  // Every component of this node (not of its children, not of its parents) that is a T.
  template <class T>
  std::vector<T*> findComponent() const {
    std::vector<T*> found;
    for (Component* c : components_)
      if (auto* t = dynamic_cast<T*>(c)) found.push_back(t);
    return found;
  }
  // The one T of this node: nullptr when none; InputError (naming this node) when several.
  template <class T>
  T* findOneComponent() const {
    std::vector<T*> found = findComponent<T>();
    if (found.size() > 1) failSeveral(readableTypeName(typeid(T)), found.size());
    return found.empty() ? nullptr : found.front();
  }

  // True when a component or a child node of this node has that name.
  bool hasName(std::string_view name) const { return component(name) || child(name); }
  // `base` when no component or child node has that name, else base2, base3, ... (a
  // counter per base name: naming n unnamed siblings costs n steps, not n^2).
  std::string unusedName(const std::string& base) const;

  // --- building (loader, tests) ---
  Component& addComponent(std::unique_ptr<Component> component);
  Node& addChild(std::string name);
  void setLocation(SourceLocation where) { location_ = std::move(where); }
  void setName(std::string name) { name_ = std::move(name); }
  // A component of this node has a new name: indexes it (Component::setDefaultName, the
  // loader and Scene::create call it after setting a name).
  void nameChanged(Component& component);

 private:
  [[noreturn]] void failSeveral(const std::string& type, std::size_t count) const;
  std::string name_;
  Node* parent_;
  Scene* scene_;
  SourceLocation location_;
  std::vector<std::unique_ptr<Component>> ownedComponents_;
  std::vector<std::unique_ptr<Node>> ownedChildren_;
  std::vector<Node*> children_;
  std::vector<Component*> components_;
  std::vector<Entry> entries_;
  // name -> the first component / child node that has it (stale entries are checked against
  // the current name on lookup).
  mutable std::unordered_map<std::string, Component*> componentIndex_;
  std::unordered_map<std::string, Node*> childIndex_;
  mutable std::unordered_map<std::string, long long> nextSuffix_;
};

}  // namespace sutura
