#include "framework/core/SceneLoader.h"

#include "framework/base/PrintableText.h"

#include <tinyxml2.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "framework/base/InputFile.h"
#include "framework/core/Factory.h"
#include "framework/core/RequiredPlugin.h"

namespace sutura {

namespace fs = std::filesystem;

namespace {

// A scene is text a person writes: anything this large is not one (and would only cost
// memory before failing).
constexpr std::uintmax_t kMaxSceneBytes = 64u << 20;
// Includes nested deeper than this are a mistake (cycles are caught earlier, this bounds
// long chains of distinct files).
constexpr std::size_t kMaxIncludeDepth = 32;
// Files read in all, counting repeats: bounds a file that includes another many times over.
constexpr std::size_t kMaxIncludedFiles = 10000;
// Bytes read in all, the main file and every include counted each time it is read: a small
// file whose includes fan out (100 x 100 x a 2 MiB part) is refused after this much, not
// after gigabytes.
constexpr std::uintmax_t kMaxTotalSceneBytes = 64u << 20;
// Elements (components and nodes) in all: a real scene has tens; each costs memory.
constexpr std::size_t kMaxElements = 100000;

// Keeps user text short and printable in messages.
std::string shown(std::string_view text, std::size_t max = 60) { return printableText(text, max); }

bool isBlank(const char* text) {
  for (const char* p = text; p && *p; ++p)
    if (!std::strchr(" \t\r\n", *p)) return false;
  return true;
}

int lineOf(const char* text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset; ++i) line += text[i] == '\n';
  return line;
}

std::string describeXmlError(const tinyxml2::XMLDocument& doc) {
  using namespace tinyxml2;
  std::string what;
  switch (doc.ErrorID()) {
    case XML_ERROR_PARSING_ELEMENT:
      what = "malformed element (a tag that is not closed, or a stray '<' or '>'?)";
      break;
    case XML_ERROR_PARSING_ATTRIBUTE:
      what = "malformed attribute (attributes are written name=\"value\", each name once)";
      break;
    case XML_ERROR_PARSING_TEXT:
      what = "malformed text (a stray '&' or '<'?)";
      break;
    case XML_ERROR_PARSING_CDATA:
      what = "malformed CDATA section";
      break;
    case XML_ERROR_PARSING_COMMENT:
      what = "malformed comment (comments are <!-- ... -->)";
      break;
    case XML_ERROR_PARSING_DECLARATION:
      what = "malformed <?...?> declaration";
      break;
    case XML_ERROR_PARSING_UNKNOWN:
      what = "malformed <!...> markup";
      break;
    case XML_ERROR_EMPTY_DOCUMENT:
      what = "the file has no XML content; a scene is <Scene> ... </Scene>";
      break;
    case XML_ERROR_MISMATCHED_ELEMENT:
      what =
          "the element opened here is not closed (or closed by another tag): write <X .../> or <X ...>...</X>";
      break;
    case XML_ELEMENT_DEPTH_EXCEEDED:
      what = "elements nested too deeply";
      break;
    default:
      what = "malformed XML";
      break;
  }
  // tinyxml2's own text names the element involved ("XMLElement name=Node"); keep that part.
  const char* raw = doc.ErrorStr();
  if (raw) {
    std::string detail = raw;
    std::size_t colon = detail.find(": ");
    if (colon != std::string::npos && detail.find("Line number=") != std::string::npos) {
      detail = detail.substr(colon + 2);
      if (!detail.empty()) what += " [" + shown(detail, 80) + "]";
    }
  }
  return "XML error: " + what;
}

// A name of a node or component: how paths, links and --set name it.
void checkName(const std::string& name, const SourceLocation& where, const std::string& what) {
  if (name.empty()) throw InputError(what + ": a name cannot be empty", where);
  for (char c : name) {
    unsigned char u = static_cast<unsigned char>(c);
    if (c == '/' || c == '.' || c == '@' || c == '=' || u <= 0x20 || u == 0x7f)
      throw InputError(what + ": name '" + shown(name) +
                           "' may not contain '/', '.', '@', '=', spaces or control characters" +
                           " (they separate paths, fields and values)",
                       where);
  }
}

std::vector<std::string> componentNames() {
  std::vector<std::string> names{"Node", "Include"};
  for (const ComponentInfo* info : Factory::instance().all()) names.push_back(info->name);
  return names;
}

std::vector<std::string> fieldNames(const Component& c) {
  std::vector<std::string> names;
  for (const BaseData* f : c.fields()) names.push_back(f->name());
  return names;
}

std::vector<std::string> siblingNames(const Node& node) {
  std::vector<std::string> names;
  for (const Component* c : node.components()) names.push_back(c->name());
  for (const Node* n : node.children()) names.push_back(n->name());
  return names;
}

std::string nodeLabel(const Node& node) { return node.parent() ? "node " + node.path() : "the root node"; }

// Where a name is first used in a node, for the "duplicate name" message.
std::string firstUse(const Node& node, const std::string& name) {
  if (const Component* c = node.component(name)) return c->location().text();
  if (const Node* n = node.child(name)) return n->location().text();
  return {};
}

void requireUnique(const Node& node, const std::string& name, const SourceLocation& where) {
  if (!node.hasName(name)) return;
  std::string first = firstUse(node, name);
  throw InputError("duplicate name '" + name + "' in " + nodeLabel(node) +
                       (first.empty() ? "" : " (first used at " + first + ")") +
                       "; names must be unique among the components and nodes of a node",
                   where);
}

// The text of one scene file; every failure an InputError naming the file.
std::string readSceneFile(const fs::path& path, const std::string& shownName,
                          const SourceLocation& includedFrom) {
  const SourceLocation& where = includedFrom;  // empty for the main file: the message names it
  std::string prefix = includedFrom.text().empty() ? "scene file" : "included file";
  std::error_code ec;
  fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw InputError(prefix + " '" + shownName + "' does not exist", where);
  if (fs::is_directory(status))
    throw InputError(prefix + " '" + shownName + "' is a folder, not a scene file", where);
  // Devices and pipes could block or never end.
  if (!fs::is_regular_file(status))
    throw InputError(prefix + " '" + shownName + "' is not a regular file", where);
  std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxSceneBytes)
    throw InputError(prefix + " '" + shownName + "' is " + std::to_string(size >> 20) +
                         " MiB; a scene file is at most " + std::to_string(kMaxSceneBytes >> 20) + " MiB",
                     where);
  noteInputFile(path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + prefix + " '" + shownName + "': " + std::strerror(errno), where);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError("cannot read " + prefix + " '" + shownName + "'", where);
  return text.str();
}

class SceneBuilder {
 public:
  explicit SceneBuilder(const LoadOptions& options) : options_(options) {}

  // Reads the text of `shownName` (a file, or a string named like one) into `into`.
  void readText(const std::string& text, const std::string& shownName, const fs::path& absolute, Node& into,
                const SourceLocation& includedFrom) {
    if (text.empty() || isBlank(text.c_str()))
      throw InputError("the scene file is empty; a scene is <Scene> ... </Scene>", {shownName, 1});
    if (std::size_t nul = text.find('\0'); nul != std::string::npos)
      throw InputError("the file contains a NUL byte (is it a binary file?); a scene is XML text",
                       {shownName, lineOf(text.data(), nul)});
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(absolute, ec);  // symbolic links name one file
    std::string key = (ec ? absolute.lexically_normal() : canonical).string();
    for (std::size_t k = 0; k < includeStack_.size(); ++k)
      if (includeStack_[k].first == key) {
        std::string chain;
        for (std::size_t j = k; j < includeStack_.size(); ++j) chain += includeStack_[j].second + " -> ";
        throw InputError("include cycle: " + chain + shownName, includedFrom);
      }
    bytesRead_ += text.size();
    if (bytesRead_ > kMaxTotalSceneBytes)
      throw InputError("the scene and its includes amount to more than " +
                           std::to_string(kMaxTotalSceneBytes >> 20) +
                           " MiB of text (includes that fan out?); a scene is at most that",
                       includedFrom.text().empty() ? SourceLocation{shownName, 0} : includedFrom);
    if (++filesRead_ > kMaxIncludedFiles)
      throw InputError("more than " + std::to_string(kMaxIncludedFiles) +
                           " files included in all (an include that fans out?)",
                       includedFrom);
    if (includeStack_.size() >= kMaxIncludeDepth)
      throw InputError("includes nested more than " + std::to_string(kMaxIncludeDepth) + " deep",
                       includedFrom);
    includeStack_.emplace_back(key, shownName);

    tinyxml2::XMLDocument doc(true, tinyxml2::PRESERVE_WHITESPACE);
    doc.Parse(text.data(), text.size());
    if (doc.Error()) throw InputError(describeXmlError(doc), {shownName, std::max(1, doc.ErrorLineNum())});

    Source source{shownName, absolute.parent_path().string()};
    const tinyxml2::XMLElement* root = nullptr;
    for (const tinyxml2::XMLNode* n = doc.FirstChild(); n; n = n->NextSibling()) {
      SourceLocation where{shownName, n->GetLineNum()};
      if (n->ToComment() || n->ToDeclaration()) continue;
      if (const tinyxml2::XMLElement* e = n->ToElement()) {
        if (root)
          throw InputError(
              "a scene file has one root element <Scene>; this <" + shown(e->Name()) + "> comes after it",
              where);
        if (std::strcmp(e->Name(), "Scene") != 0)
          throw InputError("the root element must be <Scene>, not <" + shown(e->Name()) + ">", where);
        root = e;
        continue;
      }
      if (n->ToText() && isBlank(n->Value())) continue;
      throw InputError("unexpected content outside <Scene>: '" + shown(n->Value() ? n->Value() : "") + "'",
                       where);
    }
    if (!root) throw InputError("no <Scene> element; a scene is <Scene> ... </Scene>", {shownName, 1});
    if (const tinyxml2::XMLAttribute* a = root->FirstAttribute())
      throw InputError(
          "<Scene> takes no attributes, got '" + shown(a->Name()) + "'; fields belong to components",
          {shownName, a->GetLineNum()});
    readChildren(*root, into, source);
    includeStack_.pop_back();
  }

 private:
  struct Source {
    std::string name;     // as shown in messages
    std::string baseDir;  // folder relative paths resolve against
  };

  void readChildren(const tinyxml2::XMLElement& parent, Node& node, const Source& source) {
    for (const tinyxml2::XMLNode* n = parent.FirstChild(); n; n = n->NextSibling()) {
      SourceLocation where{source.name, n->GetLineNum()};
      if (n->ToComment()) continue;
      if (const tinyxml2::XMLText* t = n->ToText()) {
        if (isBlank(t->Value())) continue;
        std::string text = t->Value() ? t->Value() : "";
        std::size_t first = text.find_first_not_of(" \t\r\n");
        // (tinyxml2 gives the line of the first non-blank character already)
        text = text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
        throw InputError("unexpected text '" + shown(text) + "' in <" + shown(parent.Name()) +
                             ">; fields are attributes, e.g. <MechanicalState mesh=\"@/box\"/>",
                         where);
      }
      const tinyxml2::XMLElement* e = n->ToElement();
      if (!e) throw InputError("unexpected markup in <" + shown(parent.Name()) + ">", where);
      std::string type = e->Name();
      if (type == "Node")
        readNode(*e, node, source);
      else if (type == "Include")
        readInclude(*e, node, source);
      else if (type == "Scene")
        throw InputError("<Scene> is the root element only; use <Node name=\"...\"> for a sub-graph", where);
      else
        readComponent(*e, node, source);
    }
  }

  void readNode(const tinyxml2::XMLElement& e, Node& parent, const Source& source) {
    SourceLocation where{source.name, e.GetLineNum()};
    const char* name = nullptr;
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      if (std::strcmp(a->Name(), "name") == 0)
        name = a->Value();
      else
        throw InputError("<Node> has one attribute, name; got '" + shown(a->Name()) + "'" +
                             didYouMean(a->Name(), {"name"}),
                         {source.name, a->GetLineNum()});
    }
    if (!name) throw InputError("a <Node> needs a name, e.g. <Node name=\"suture\">", where);
    countElement(where);
    checkName(name, where, "<Node>");
    requireUnique(parent, name, where);
    Node& child = parent.addChild(name);
    child.setLocation(where);
    readChildren(e, child, source);
  }

  void readInclude(const tinyxml2::XMLElement& e, Node& node, const Source& source) {
    SourceLocation where{source.name, e.GetLineNum()};
    const char* file = nullptr;
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      if (std::strcmp(a->Name(), "file") == 0)
        file = a->Value();
      else
        throw InputError("<Include> has one attribute, file; got '" + shown(a->Name()) + "'" +
                             didYouMean(a->Name(), {"file"}),
                         {source.name, a->GetLineNum()});
    }
    if (!file || !*file)
      throw InputError("<Include> needs a file, e.g. <Include file=\"materials.xml\"/>", where);
    if (e.FirstChildElement()) throw InputError("<Include> has no child elements", where);
    fs::path given(file);
    fs::path absolute = given.is_absolute() ? given : fs::path(source.baseDir) / given;
    std::string shownName = given.is_absolute()
                                ? given.string()
                                : (fs::path(source.name).parent_path() / given).lexically_normal().string();
    std::string text = readSceneFile(absolute, shownName, where);
    try {
      readText(text, shownName, absolute, node, where);
    } catch (const InputError& error) {
      // Keep the place in the included file; say where it was included from.
      if (error.where().file == source.name) throw;
      throw InputError(error.message() + " (included from " + where.text() + ")", error.where(),
                       error.component(), error.field());
    }
  }

  void readComponent(const tinyxml2::XMLElement& e, Node& node, const Source& source) {
    SourceLocation where{source.name, e.GetLineNum()};
    std::string type = e.Name();
    bool isPlugin = type == "RequiredPlugin";
    if (isPlugin && !options_.allowPlugins)
      throw InputError("<RequiredPlugin> is not allowed here: loading component libraries is switched off",
                       where);
    countElement(where);
    std::unique_ptr<Component> made = Factory::instance().create(type);
    if (!made)
      throw InputError(
          "unknown component <" + shown(type) + ">" + didYouMean(type, componentNames()) +
              "; `sutura components` lists them (a plugin's components need <RequiredPlugin> first)",
          where);
    for (const tinyxml2::XMLNode* n = e.FirstChild(); n; n = n->NextSibling())
      if (!n->ToComment() && !(n->ToText() && isBlank(n->Value())))
        throw InputError(
            "<" + type + "> is a component and has no content; put components in a <Node> to group them",
            {source.name, n->GetLineNum()});

    // A plugin required twice (two included files that both need it) is required once.
    if (isPlugin) {
      const char* name = e.Attribute("name");
      bool onlyName = e.FirstAttribute() && !e.FirstAttribute()->Next();
      if (name && onlyName && dynamic_cast<RequiredPlugin*>(node.component(name))) return;
    }

    Component& c = node.addComponent(std::move(made));
    c.setLocation(where);
    ParseContext context{source.baseDir};
    // The name first, so that messages about the other fields name the component.
    if (const tinyxml2::XMLAttribute* a = e.FindAttribute("name")) {
      SourceLocation at{source.name, a->GetLineNum()};
      checkName(a->Value(), at, c.label());
      requireUnique(node, a->Value(), at);
      c.nameField().read(a->Value(), at, context);
      node.nameChanged(c);
    }
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      if (std::strcmp(a->Name(), "name") == 0) continue;
      SourceLocation at{source.name, a->GetLineNum()};
      BaseData* field = c.findField(a->Name());
      if (!field)
        throw InputError("unknown field '" + shown(a->Name()) + "'" + didYouMean(a->Name(), fieldNames(c)) +
                             "; `sutura help " + type + "` lists the fields",
                         at, c.label());
      field->read(a->Value(), at, context);
    }
    c.setState(ComponentState::Parsed);
    if (isPlugin) static_cast<RequiredPlugin&>(c).load();
  }

  const LoadOptions& options_;
  std::vector<std::pair<std::string, std::string>> includeStack_;  // (absolute file, shown name)
  std::size_t filesRead_ = 0;
  std::uintmax_t bytesRead_ = 0;
  std::size_t elements_ = 0;

  void countElement(const SourceLocation& where) {
    if (++elements_ > kMaxElements)
      throw InputError("more than " + std::to_string(kMaxElements) +
                           " components and nodes in all; a scene is not that large",
                       where);
  }
};

// Components without a name get their class name, made unique among siblings; done after
// the whole file is read so that a name given later in the file keeps its name.
void nameUnnamed(Node& node) {
  for (Component* c : node.components())
    if (!c->nameField().isSet() && c->name().empty()) c->setDefaultName(node.unusedName(c->className()));
  for (Node* child : node.children()) nameUnnamed(*child);
}

void finish(Scene& scene, const LoadOptions& options) {
  nameUnnamed(scene.root());
  for (const FieldOverride& o : options.overrides) applyOverride(scene, o);
}

fs::path absoluteOf(const std::string& file) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(file), ec);
  return ec ? fs::path(file) : p;
}

}  // namespace

FieldOverride parseFieldOverride(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return InputError("--set '" + shown(text) + "': " + why +
                      "; the form is --set node/component.field=value, e.g. --set sag/NeoHookean.mu=2000");
  };
  std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw bad("no '='");
  std::string lhs = text.substr(0, eq);
  std::size_t dot = lhs.rfind('.');
  std::size_t slash = lhs.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    throw bad("no '.field' after the component");
  FieldOverride o;
  o.path = lhs.substr(0, dot);
  o.field = lhs.substr(dot + 1);
  o.value = text.substr(eq + 1);
  o.text = text;
  if (!o.path.empty() && o.path.front() == '/') o.path.erase(0, 1);
  if (o.path.empty()) throw bad("no component before '.'");
  if (o.field.empty()) throw bad("no field name after '.'");
  return o;
}

void applyOverride(Scene& scene, const FieldOverride& o) {
  auto fail = [&](const std::string& why) { return InputError("--set '" + shown(o.text) + "': " + why); };
  Node* node = &scene.root();
  std::vector<std::string> segments;
  for (std::size_t start = 0;;) {
    std::size_t slash = o.path.find('/', start);
    segments.push_back(o.path.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    const std::string& s = segments[i];
    if (s.empty()) throw fail("empty name in the path '" + o.path + "'");
    Node* next = node->child(s);
    if (!next) {
      std::vector<std::string> children;
      for (Node* n : node->children()) children.push_back(n->name());
      std::string what = node->component(s)
                             ? "'" + s + "' is a component, not a node, in " + nodeLabel(*node)
                             : "no node '" + s + "' in " + nodeLabel(*node) + didYouMean(s, children);
      throw fail(what);
    }
    node = next;
  }
  const std::string& last = segments.back();
  Component* c = node->component(last);
  if (!c) {
    std::vector<std::string> names;
    for (Component* k : node->components()) names.push_back(k->name());
    // A type name where a component name belongs: name the components of that type.
    std::vector<std::string> ofType;
    for (Component* k : node->components())
      if (k->className() == last) ofType.push_back(k->name());
    const std::string prefix = o.path.substr(0, o.path.size() - last.size());
    std::string what;
    if (node->child(last))
      what = "'" + last + "' is a node; name a component in it, e.g. " + o.path + "/Component." + o.field;
    else if (!ofType.empty()) {
      what = "no component named '" + last + "' in " + nodeLabel(*node) + "; '" + last +
             "' is a type, and the " + last +
             (ofType.size() > 1 ? " components there are named " : " there is named ");
      for (std::size_t i = 0; i < ofType.size(); ++i) what += (i ? ", '" : "'") + ofType[i] + "'";
      what += ": --set " + prefix + ofType.front() + "." + o.field + "=" + shown(o.value, 40);
    } else
      what = "no component '" + last + "' in " + nodeLabel(*node) + didYouMean(last, siblingNames(*node));
    throw fail(what);
  }
  BaseData* f = c->findField(o.field);
  if (!f) throw fail(c->label() + " has no field '" + o.field + "'" + didYouMean(o.field, fieldNames(*c)));
  if (f == &c->nameField())
    throw fail("a component's name cannot be changed from the command line (links and paths use it)");
  ParseContext context;  // relative paths on the command line are relative to the working directory
  std::error_code ec;
  context.baseDir = fs::current_path(ec).string();
  f->read(o.value, {"--set " + shown(o.text, 120), 0}, context);
}

std::unique_ptr<Scene> loadScene(const std::string& file, const LoadOptions& options) {
  auto scene = std::make_unique<Scene>();
  scene->setFile(file);
  fs::path absolute = absoluteOf(file);
  std::string text = readSceneFile(absolute, file, {});
  SceneBuilder builder(options);
  builder.readText(text, file, absolute, scene->root(), {});
  finish(*scene, options);
  return scene;
}

std::unique_ptr<Scene> loadSceneFromString(const std::string& xml, const std::string& fileName,
                                           const LoadOptions& options) {
  auto scene = std::make_unique<Scene>();
  scene->setFile(fileName);
  if (xml.size() > kMaxSceneBytes)
    throw InputError("the scene text is larger than " + std::to_string(kMaxSceneBytes >> 20) + " MiB",
                     {fileName, 0});
  SceneBuilder builder(options);
  builder.readText(xml, fileName, absoluteOf(fileName), scene->root(), {});
  finish(*scene, options);
  return scene;
}

}  // namespace sutura
