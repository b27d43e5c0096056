#pragma once
// A loaded scene: the node tree and its messages, and the lifecycle steps after loading.
//   auto scene = loadScene("scene.xml");   // parse, includes, --set (SceneLoader.h)
//   scene->link();                         // every Link and field link, cycles rejected
//   scene->init();                         // every component's init(), document order
//   scene->run(context);                   // every component's run(), document order
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/Component.h"
#include "framework/core/Messages.h"
#include "framework/core/Node.h"
#include "framework/core/RunContext.h"

namespace sutura {

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  Node& root() { return *root_; }
  const Node& root() const { return *root_; }
  Messages& messages() { return messages_; }
  const std::vector<Message>& messageList() const { return messages_.all(); }
  // The main scene file ("" when built in memory).
  const std::string& file() const { return file_; }
  void setFile(std::string file) { file_ = std::move(file); }

  // Every component, document order, depth-first.
  std::vector<Component*> components() const;
  // Whether `a` runs before `b` (comes earlier in document order); false when either is
  // not in this scene.
  bool runsBefore(const Component& a, const Component& b) const;
  std::vector<Node*> nodes() const;  // root first, depth-first

  // Checks names (unique in each node) and required fields, binds every link, rejects
  // cycles of field links and of component links.
  void link();
  // Checks each field's constraint, then calls init(): the components a component links
  // to (and whose fields it reads) first, otherwise document order.
  void init();
  // The order init() uses (valid after link()).
  std::vector<Component*> initOrder() const;
  // Calls run(), document order. A ConvergenceError thrown by a component marks the context
  // as not converged and stops the remaining components.
  void run(RunContext& context);
  // The same for the components `which` accepts only (the others are left as they are).
  void run(RunContext& context, const std::function<bool(const Component&)>& which);
  void linkAndInit() {
    link();
    init();
  }

  // Creates a component by its XML name in `node` (programmatic scenes, tests); fields are
  // then given with `read` or setValue. Throws InputError for an unknown name.
  Component& create(Node& node, const std::string& className,
                    const std::vector<std::pair<std::string, std::string>>& fields = {});

  // Resolves "@..." text (without '@') as seen from `from`: a node or a component.
  struct Target {
    Node* node = nullptr;
    Component* component = nullptr;
  };
  // Throws InputError (naming `where`, `owner` and `field`) when it names nothing.
  Target resolve(const Node& from, const std::string& path, const SourceLocation& where,
                 const std::string& owner, const std::string& field) const;

 private:
  Component* bindFieldLink(Component* c, BaseData* f) const;

  std::unique_ptr<Node> root_;
  Messages messages_;
  std::string file_;
  bool linked_ = false;
  // What each component needs initialised before itself (link targets, field sources).
  std::map<const Component*, std::vector<Component*>> dependsOn_;
};

}  // namespace sutura
