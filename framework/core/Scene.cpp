#include "framework/core/Scene.h"

#include <algorithm>

#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>

#include "framework/core/Factory.h"

namespace sutura {

namespace {

void collect(const Node& node, std::vector<Component*>& out) {
  for (const Node::Entry& e : node.entries()) {
    if (auto* c = std::get_if<Component*>(&e))
      out.push_back(*c);
    else
      collect(*std::get<Node*>(e), out);
  }
}

void collectNodes(Node& node, std::vector<Node*>& out) {
  out.push_back(&node);
  for (Node* c : node.children()) collectNodes(*c, out);
}

std::vector<std::string> namesIn(const Node& node) {
  std::vector<std::string> names;
  for (Component* c : node.components()) names.push_back(c->name());
  for (Node* n : node.children()) names.push_back(n->name());
  return names;
}

std::string nodeLabel(const Node& node) { return node.parent() ? "node " + node.path() : "the root node"; }

std::string fieldPath(const BaseData& field) { return field.owner()->path() + "." + field.name(); }

// The error thrown by a component, with the component's place added when it lacks it.
[[noreturn]] void rethrowWithContext(const InputError& e, const Component& c) {
  SourceLocation where = e.where().text().empty() ? c.location() : e.where();
  std::string component = e.component().empty() ? c.label() : e.component();
  if (dynamic_cast<const MeshError*>(&e)) throw MeshError(e.message(), where, component, e.field());
  throw InputError(e.message(), where, component, e.field());
}

}  // namespace

Scene::Scene() : root_(std::make_unique<Node>("", nullptr, this)) {}
Scene::~Scene() = default;

std::vector<Component*> Scene::components() const {
  std::vector<Component*> out;
  collect(*root_, out);
  return out;
}

bool Scene::runsBefore(const Component& a, const Component& b) const {
  const std::vector<Component*> all = components();
  const auto at = [&](const Component& c) { return std::find(all.begin(), all.end(), &c); };
  const auto ia = at(a), ib = at(b);
  return ia != all.end() && ib != all.end() && ia < ib;
}

std::vector<Node*> Scene::nodes() const {
  std::vector<Node*> out;
  collectNodes(*root_, out);
  return out;
}

Scene::Target Scene::resolve(const Node& from, const std::string& path, const SourceLocation& where,
                             const std::string& owner, const std::string& field) const {
  auto failure = [&](const std::string& why) -> InputError {
    return InputError("link @" + path + ": " + why, where, owner, field);
  };
  Node* node = const_cast<Node*>(&from);
  std::string rest = path;
  if (!rest.empty() && rest.front() == '/') {
    node = root_.get();
    rest.erase(0, 1);
    if (rest.empty()) return {node, nullptr};
  }
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    std::size_t slash = rest.find('/', start);
    segments.push_back(rest.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& s = segments[i];
    bool last = i + 1 == segments.size();
    if (s.empty()) throw failure("empty name in the path");
    if (s == "..") {
      if (!node->parent()) throw failure("'..' goes above the root node");
      node = node->parent();
      if (last) return {node, nullptr};
      continue;
    }
    if (s == ".") {
      if (last) return {node, nullptr};
      continue;
    }
    if (last) {
      if (Component* c = node->component(s)) return {nullptr, c};
      if (Node* n = node->child(s)) return {n, nullptr};
      throw failure("no component or node '" + s + "' in " + nodeLabel(*node) +
                    didYouMean(s, namesIn(*node)));
    }
    Node* next = node->child(s);
    if (!next) {
      if (node->component(s)) throw failure("'" + s + "' is a component, not a node, in " + nodeLabel(*node));
      std::vector<std::string> children;
      for (Node* n : node->children()) children.push_back(n->name());
      throw failure("no node '" + s + "' in " + nodeLabel(*node) + didYouMean(s, children));
    }
    node = next;
  }
  return {node, nullptr};
}

namespace {

// Names are how links and --set find things: two siblings with one name would make a path
// mean two things.
void checkUniqueNames(const Node& node) {
  std::map<std::string, SourceLocation> seen;
  auto check = [&](const std::string& name, const SourceLocation& where, const std::string& what) {
    auto [it, inserted] = seen.emplace(name, where);
    if (!inserted) {
      std::string first =
          it->second.text().empty() ? std::string() : " (first used at " + it->second.text() + ")";
      throw InputError("duplicate name '" + name + "' in " + nodeLabel(node) + ": " + what +
                           " has the same name as another" + " component or node" + first +
                           "; names must be unique among siblings",
                       where);
    }
  };
  for (const Node::Entry& e : node.entries()) {
    if (auto* c = std::get_if<Component*>(&e))
      check((*c)->name(), (*c)->location(), "this " + (*c)->className());
    else
      check(std::get<Node*>(e)->name(), std::get<Node*>(e)->location(), "this node");
  }
}

// The component links of each component: (target, link).
using ComponentLinks = std::map<const Component*, std::vector<std::pair<Component*, const BaseLink*>>>;

// Required fields first: a missing one is the clearest message.
void requireRequiredFields(const std::vector<Component*>& all) {
  for (Component* c : all)
    for (BaseData* f : c->fields())
      if (f->isRequired() && !f->isSet())
        throw InputError("missing required field '" + f->name() + "' (" + f->typeName() + "): " + f->help(),
                         c->location(), c->label(), f->name());
}

// Field-link cycles: a chain of sources that comes back. Each field has at most one source,
// so one walk per field that stops at the first field already walked finds every cycle in
// linear time (a long chain @a.f -> @b.f -> ... costs its length, not its square).
void refuseFieldLinkCycles(const std::vector<Component*>& all) {
  enum class Walk { OnPath, Done };
  std::unordered_map<const BaseData*, Walk> walked;
  for (Component* c : all)
    for (BaseData* f : c->fields()) {
      std::vector<const BaseData*> chain;
      const BaseData* s = f;
      for (; s; s = s->source()) {
        auto it = walked.find(s);
        if (it == walked.end()) {
          walked.emplace(s, Walk::OnPath);
          chain.push_back(s);
          continue;
        }
        if (it->second == Walk::OnPath) {
          std::string text;
          std::size_t first = 0;
          while (chain[first] != s) ++first;
          for (std::size_t k = first; k < chain.size(); ++k) text += fieldPath(*chain[k]) + " -> ";
          text += fieldPath(*s);
          throw InputError("field links form a cycle: " + text, f->givenAt(), c->label(), f->name());
        }
        break;
      }
      for (const BaseData* g : chain) walked[g] = Walk::Done;
    }
}

// Component-link cycles (A links B, B links A): no init order can serve both. An iterative
// depth-first walk: a chain of thousands of links cannot overflow the stack.
void refuseComponentLinkCycles(const std::vector<Component*>& all, ComponentLinks& linksTo) {
  enum class Mark { None, Open, Done };
  std::unordered_map<const Component*, Mark> mark;
  struct Frame {
    Component* component;
    std::size_t next;
  };
  std::vector<Frame> stack;
  std::vector<std::pair<Component*, const BaseLink*>> path;  // the link taken out of each open frame
  for (Component* start : all) {
    if (mark[start] != Mark::None) continue;
    mark[start] = Mark::Open;
    stack.push_back({start, 0});
    while (!stack.empty()) {
      Frame& top = stack.back();
      const auto& out = linksTo[top.component];
      if (top.next == out.size()) {
        mark[top.component] = Mark::Done;
        stack.pop_back();
        if (!path.empty()) path.pop_back();
        continue;
      }
      const auto [target, link] = out[top.next++];
      Component* from = top.component;
      Mark& m = mark[target];
      if (m == Mark::Open) {
        path.emplace_back(from, link);
        std::size_t first = 0;
        while (path[first].first != target) ++first;
        std::string text;
        for (std::size_t k = first; k < path.size(); ++k)
          text += path[k].first->path() + "." + path[k].second->name() + " -> ";
        text += target->path();
        throw InputError("component links form a cycle: " + text, link->givenAt(), from->label(),
                         link->name());
      }
      if (m == Mark::None) {
        m = Mark::Open;
        path.emplace_back(from, link);
        stack.push_back({target, 0});
      }
    }
  }
}

}  // namespace

// "@a/b/comp.field" of field f of c: binds f to that field; returns its component.
Component* Scene::bindFieldLink(Component* c, BaseData* f) const {
  // "a/b/comp.field": the field is after the last '.' of the last segment.
  const std::string& text = f->fieldLinkPath();
  std::size_t slash = text.rfind('/');
  std::size_t lastStart = slash == std::string::npos ? 0 : slash + 1;
  std::size_t dot = text.rfind('.');
  std::string lastSegment = text.substr(lastStart);
  if (dot == std::string::npos || dot < lastStart || lastSegment == ".." || lastSegment == "." ||
      dot + 1 == text.size() || dot == lastStart)
    throw InputError(
        "a field is linked to another field, e.g. @component.field or @/node/component.field; got @" + text,
        f->givenAt(), c->label(), f->name());
  std::string objectPath = text.substr(0, dot), fieldName = text.substr(dot + 1);
  Target t = resolve(*c->node(), objectPath, f->givenAt(), c->label(), f->name());
  if (!t.component)
    throw InputError(
        "link @" + text + ": '" + objectPath + "' is a node; a field link names a component's field",
        f->givenAt(), c->label(), f->name());
  BaseData* source = t.component->findField(fieldName);
  if (!source) {
    std::vector<std::string> names;
    for (BaseData* g : t.component->fields()) names.push_back(g->name());
    throw InputError("link @" + text + ": " + t.component->label() + " has no field '" + fieldName + "'" +
                         didYouMean(fieldName, names),
                     f->givenAt(), c->label(), f->name());
  }
  if (source == f)
    throw InputError("link @" + text + ": a field cannot link to itself", f->givenAt(), c->label(),
                     f->name());
  if (source->isComponentLink() || !f->bindSource(*source))
    throw InputError("link @" + text + ": type mismatch: this field is a " + f->typeName() + ", but " +
                         t.component->label() + " field '" + fieldName + "' is a " + source->typeName(),
                     f->givenAt(), c->label(), f->name());
  return t.component;
}

void Scene::link() {
  std::vector<Component*> all = components();
  for (Node* n : nodes()) checkUniqueNames(*n);
  requireRequiredFields(all);
  dependsOn_.clear();
  ComponentLinks linksTo;
  for (Component* c : all) {
    for (BaseData* f : c->fields()) {
      if (auto* link = dynamic_cast<BaseLink*>(f)) {
        if (link->linkPath().empty()) continue;
        Target t = resolve(*c->node(), link->linkPath(), link->givenAt(), c->label(), f->name());
        std::string why = link->bind(t.component, t.node);
        if (!why.empty())
          throw InputError("link @" + link->linkPath() + " " + why, link->givenAt(), c->label(), f->name());
        if (t.component) {
          linksTo[c].emplace_back(t.component, link);
          if (t.component != c) dependsOn_[c].push_back(t.component);
        }
      } else if (!f->fieldLinkPath().empty()) {
        if (Component* source = bindFieldLink(c, f); source != c) dependsOn_[c].push_back(source);
      }
    }
  }
  refuseFieldLinkCycles(all);
  refuseComponentLinkCycles(all, linksTo);
  for (Component* c : all) c->setState(ComponentState::Linked);
  linked_ = true;
}

std::vector<Component*> Scene::initOrder() const {
  std::vector<Component*> order;
  std::set<const Component*> visited;
  // Iterative depth-first post-order: sources before the components that use them.
  for (Component* start : components()) {
    if (!visited.insert(start).second) continue;
    std::vector<std::pair<Component*, std::size_t>> stack{{start, 0}};
    while (!stack.empty()) {
      auto& [c, next] = stack.back();
      auto it = dependsOn_.find(c);
      if (it != dependsOn_.end() && next < it->second.size()) {
        Component* d = it->second[next++];
        if (visited.insert(d).second) stack.emplace_back(d, 0);
        continue;
      }
      order.push_back(c);
      stack.pop_back();
    }
  }
  return order;
}

void Scene::init() {
  if (!linked_) link();
  for (Component* c : initOrder()) {
    for (BaseData* f : c->fields()) {
      std::string why = f->checkValue();
      if (why.empty()) continue;
      if (const BaseData* s = f->source())
        why += " (value linked from " + s->owner()->path() + "." + s->name() + ")";
      c->setState(ComponentState::Failed);
      SourceLocation where = f->givenAt().text().empty() ? c->location() : f->givenAt();
      throw InputError(why, where, c->label(), f->name());
    }
    try {
      c->init();
    } catch (const InputError& e) {
      c->setState(ComponentState::Failed);
      rethrowWithContext(e, *c);
    } catch (const ConvergenceError&) {
      c->setState(ComponentState::Failed);
      throw;
    } catch (const std::exception& e) {
      c->setState(ComponentState::Failed);
      messages_.error(std::string("init failed: ") + e.what(), c->location(), c->label());
      throw;
    }
    c->setState(ComponentState::Initialized);
  }
}

void Scene::run(RunContext& context) {
  run(context, [](const Component&) { return true; });
}

void Scene::run(RunContext& context, const std::function<bool(const Component&)>& which) {
  if (!linked_) link();
  for (Component* c : components()) {
    if (!which(*c)) continue;
    try {
      c->run(context);
    } catch (const InputError& e) {
      c->setState(ComponentState::Failed);
      rethrowWithContext(e, *c);
    } catch (const ConvergenceError& e) {
      c->setState(ComponentState::Failed);
      context.markNotConverged(c->path() + ": " + e.what());
      messages_.error(std::string("did not converge: ") + e.what() + "; the components after it were not run",
                      c->location(), c->label());
      return;
    } catch (const std::exception& e) {
      c->setState(ComponentState::Failed);
      messages_.error(std::string("run failed: ") + e.what(), c->location(), c->label());
      throw;
    }
    c->setState(ComponentState::Ran);
  }
}

Component& Scene::create(Node& node, const std::string& className,
                         const std::vector<std::pair<std::string, std::string>>& fields) {
  std::unique_ptr<Component> made = Factory::instance().create(className);
  if (!made)
    throw InputError("unknown component '" + className + "'" + didYouMean(className, [] {
                       std::vector<std::string> names;
                       for (const ComponentInfo* i : Factory::instance().all()) names.push_back(i->name);
                       return names;
                     }()));
  Component& c = node.addComponent(std::move(made));
  c.setLocation(node.location());
  ParseContext context;
  if (!file_.empty()) context.baseDir = std::filesystem::path(file_).parent_path().string();
  for (const auto& [name, value] : fields) {
    BaseData* f = c.findField(name);
    if (!f) {
      std::vector<std::string> names;
      for (BaseData* g : c.fields()) names.push_back(g->name());
      throw InputError("unknown field '" + name + "'" + didYouMean(name, names), c.location(), c.label());
    }
    f->read(value, c.location(), context);
  }
  if (!c.nameField().isSet())
    c.setDefaultName(node.unusedName(c.className()));
  else
    node.nameChanged(c);
  c.setState(ComponentState::Parsed);
  return c;
}

}  // namespace sutura
