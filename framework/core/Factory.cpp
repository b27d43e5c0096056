#include "framework/core/Factory.h"

#include <algorithm>
#include <cctype>

#include "framework/core/Component.h"

namespace sutura {

Factory& Factory::instance() {
  static Factory factory;
  return factory;
}

void Factory::add(ComponentInfo info) {
  info.library = currentLibrary_;
  for (const auto& c : components_)
    if (c.name == info.name) {
      conflicts_.push_back("component '" + info.name + "' is registered by library '" + c.library +
                           "' and by library '" + info.library + "'");
      return;
    }
  components_.push_back(std::move(info));
}

const ComponentInfo* Factory::find(std::string_view name) const {
  for (const auto& c : components_)
    if (c.name == name) return &c;
  return nullptr;
}

std::unique_ptr<Component> Factory::create(std::string_view name) const {
  const ComponentInfo* info = find(name);
  if (!info) return nullptr;
  std::unique_ptr<Component> c = info->create();
  c->setClassName(info->name);
  return c;
}

std::vector<const ComponentInfo*> Factory::all() const {
  std::vector<const ComponentInfo*> list;
  for (const auto& c : components_) list.push_back(&c);
  std::sort(list.begin(), list.end(), [](const ComponentInfo* a, const ComponentInfo* b) {
    return a->category != b->category ? a->category < b->category : a->name < b->name;
  });
  return list;
}

std::vector<std::string> Factory::closestNames(std::string_view name, std::size_t max) const {
  std::vector<std::string> names;
  for (const auto& c : components_) names.push_back(c.name);
  return closestWords(name, names, max);
}

std::vector<FieldDoc> Factory::fieldDocs(const ComponentInfo& info) {
  std::unique_ptr<Component> c = info.create();
  std::vector<FieldDoc> docs;
  for (const BaseData* f : c->fields())
    docs.push_back({f->name(), f->typeName(), f->defaultText(), f->unit(), f->help(),
                    f->constraint().describe(), f->isRequired()});
  return docs;
}

void Factory::addLibrary(std::string name) {
  if (std::find(libraries_.begin(), libraries_.end(), name) == libraries_.end())
    libraries_.push_back(std::move(name));
}

}  // namespace sutura
