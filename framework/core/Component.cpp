#include "framework/core/Component.h"

#include "framework/core/Node.h"

namespace sutura {

const char* componentStateName(ComponentState state) {
  switch (state) {
    case ComponentState::Created:
      return "created";
    case ComponentState::Parsed:
      return "parsed";
    case ComponentState::Linked:
      return "linked";
    case ComponentState::Initialized:
      return "initialized";
    case ComponentState::Ran:
      return "ran";
    case ComponentState::Failed:
      return "failed";
  }
  return "?";
}

Component::Component() = default;
Component::~Component() = default;

std::string Component::className() const {
  return className_.empty() ? readableTypeName(typeid(*this)) : className_;
}

std::string Component::path() const {
  std::string own = name().empty() ? className() : name();
  if (!node_) return own;
  std::string base = node_->path();
  return base == "/" ? "/" + own : base + "/" + own;
}

std::string Component::settingPath() const {
  std::string p = path();
  if (!p.empty() && p.front() == '/') p.erase(0, 1);
  return p;
}

std::string Component::label() const { return className() + " '" + settingPath() + "'"; }

void Component::fail(const BaseData& field, const std::string& message) const { fail(field.name(), message); }

void Component::fail(const std::string& field, const std::string& message) const {
  SourceLocation where = location_;
  if (BaseData* f = findField(field); f && !f->givenAt().text().empty()) where = f->givenAt();
  throw InputError(message, where, label(), field);
}

void Component::fail(const std::string& message) const { throw InputError(message, location_, label()); }

void Component::warn(const std::string& message) const { messages().warning(message, location_, label()); }
void Component::info(const std::string& message) const { messages().info(message, location_, label()); }

Messages& Component::messages() const { return messages_ ? *messages_ : Messages::fallback(); }

BaseData* Component::findField(std::string_view name) const {
  for (BaseData* f : fields_)
    if (f->name() == name) return f;
  return nullptr;
}

void Component::addField(BaseData* field) { fields_.push_back(field); }

void Component::setDefaultName(std::string name) {
  // A default name is not "given": isSet() stays false.
  name_.setDefault(std::move(name));
  if (node_) node_->nameChanged(*this);
}

}  // namespace sutura
