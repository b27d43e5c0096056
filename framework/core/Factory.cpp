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

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                  std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::vector<std::string> closestWords(std::string_view word, const std::vector<std::string>& candidates,
                                      std::size_t max) {
  // Close means: at most a third of the longer word changed (at least 2 edits allowed), or
  // one word contains the other ("Hookean" for "NeoHookean").
  auto lower = [](std::string_view s) {
    std::string l(s);
    for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  };
  std::string w = lower(word.substr(0, 200));
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& c : candidates) {
    std::size_t d = editDistance(w, c);
    std::size_t limit = std::max<std::size_t>(2, std::max(w.size(), c.size()) / 3);
    std::string lc = lower(c);
    bool contains = w.size() >= 3 && (lc.find(w) != std::string::npos || w.find(lc) != std::string::npos);
    if (d <= limit || contains) scored.emplace_back(d, c);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& [d, c] : scored) {
    if (out.size() >= max) break;
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  return out;
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  std::vector<std::string> close = closestWords(word, candidates);
  if (close.empty()) return {};
  std::string s;
  for (const auto& c : close) {
    if (!s.empty()) s += ", ";
    s += c;
  }
  return " (did you mean " + s + "?)";
}

}  // namespace sutura
