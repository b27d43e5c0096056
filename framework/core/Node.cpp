#include "framework/core/Node.h"

#include "framework/core/Scene.h"

namespace sutura {

std::string Node::path() const {
  if (!parent_) return "/";
  std::string base = parent_->path();
  return (base == "/" ? "/" : base + "/") + name_;
}

Node* Node::child(std::string_view name) const {
  auto it = childIndex_.find(std::string(name));
  return it != childIndex_.end() && it->second->name() == name ? it->second : nullptr;
}

Component* Node::component(std::string_view name) const {
  auto it = componentIndex_.find(std::string(name));
  if (it == componentIndex_.end()) return nullptr;
  if (it->second->name() == name) return it->second;
  // Renamed since it was indexed: the first component that has the name now, if any.
  for (Component* c : components_)
    if (c->name() == name) return it->second = c;
  componentIndex_.erase(it);
  return nullptr;
}

void Node::nameChanged(Component& component) { componentIndex_.emplace(component.name(), &component); }

std::string Node::unusedName(const std::string& base) const {
  if (!hasName(base)) return base;
  long long& k = nextSuffix_.try_emplace(base, 2).first->second;
  for (;; ++k) {
    std::string candidate = base + std::to_string(k);
    if (!hasName(candidate)) return candidate;
  }
}

Component& Node::addComponent(std::unique_ptr<Component> component) {
  Component* c = component.get();
  c->setNode(this);
  if (scene_) c->setMessages(&scene_->messages());
  ownedComponents_.push_back(std::move(component));
  components_.push_back(c);
  componentIndex_.emplace(c->name(), c);
  entries_.emplace_back(c);
  return *c;
}

Node& Node::addChild(std::string name) {
  ownedChildren_.push_back(std::make_unique<Node>(std::move(name), this, scene_));
  Node* n = ownedChildren_.back().get();
  children_.push_back(n);
  childIndex_.emplace(n->name(), n);
  entries_.emplace_back(n);
  return *n;
}

void Node::failSeveral(const std::string& type, std::size_t count) const {
  throw InputError("node " + path() + " has " + std::to_string(count) + " components of type " + type +
                       "; it must have at most one",
                   location_);
}

}  // namespace sutura
