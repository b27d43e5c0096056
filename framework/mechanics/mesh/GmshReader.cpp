#include "framework/mechanics/mesh/GmshReader.h"

#include <cctype>
#include <cstdlib>
#include <map>

#include "framework/mechanics/mesh/MeshBuilder.h"
#include "framework/mechanics/mesh/TextScanner.h"

namespace sutura::mesh {
namespace {

struct GmshType {
  int code;
  const char* name;
  int dim;
  int nodes;
};

// Gmsh's element type codes (GmshDefines.h), enough to name what a file holds.
constexpr GmshType kGmshTypes[] = {
    {1, "2-node line", 1, 2},
    {2, "3-node triangle", 2, 3},
    {3, "4-node quadrangle", 2, 4},
    {4, "4-node tetrahedron", 3, 4},
    {5, "8-node hexahedron", 3, 8},
    {6, "6-node prism", 3, 6},
    {7, "5-node pyramid", 3, 5},
    {8, "3-node second-order line", 1, 3},
    {9, "6-node second-order triangle", 2, 6},
    {10, "9-node second-order quadrangle", 2, 9},
    {11, "10-node second-order tetrahedron", 3, 10},
    {12, "27-node second-order hexahedron", 3, 27},
    {13, "18-node second-order prism", 3, 18},
    {14, "14-node second-order pyramid", 3, 14},
    {15, "1-node point", 0, 1},
    {16, "8-node second-order quadrangle", 2, 8},
    {17, "20-node second-order hexahedron", 3, 20},
    {18, "15-node second-order prism", 3, 15},
    {19, "13-node second-order pyramid", 3, 13},
    {20, "9-node third-order triangle", 2, 9},
    {21, "10-node third-order triangle", 2, 10},
    {22, "12-node fourth-order triangle", 2, 12},
    {23, "15-node fourth-order triangle", 2, 15},
    {24, "15-node fifth-order triangle", 2, 15},
    {25, "21-node fifth-order triangle", 2, 21},
    {26, "4-node third-order line", 1, 4},
    {27, "5-node fourth-order line", 1, 5},
    {28, "6-node fifth-order line", 1, 6},
    {29, "20-node third-order tetrahedron", 3, 20},
    {30, "35-node fourth-order tetrahedron", 3, 35},
    {31, "56-node fifth-order tetrahedron", 3, 56},
    {92, "64-node third-order hexahedron", 3, 64},
    {93, "125-node fourth-order hexahedron", 3, 125},
};

const GmshType* gmshType(long long code) {
  for (const auto& t : kGmshTypes)
    if (t.code == code) return &t;
  return nullptr;
}

const char* kindWord(int dim) { return regionKindName(regionKindOfDimension(dim)); }

class GmshParser {
 public:
  explicit GmshParser(TextScanner scanner) : s_(std::move(scanner)), builder_(s_.file()) {}

  TetMesh parse() {
    Line line;
    if (!s_.nextLine(line) || line.tokens[0] != "$MeshFormat")
      s_.fail(line.number ? line.number : 1, "not a Gmsh MSH file: expected $MeshFormat on the first line");
    readMeshFormat();
    bool haveNodes = false, haveElements = false;
    while (s_.nextLine(line)) {
      const std::string_view head = line.tokens[0];
      if (head.empty() || head[0] != '$')
        s_.fail(line.number,
                "expected a section header such as $Nodes, found '" + std::string(line.text) + "'");
      if (head == "$PhysicalNames")
        readPhysicalNames();
      else if (head == "$Entities")
        readEntities();
      else if (head == "$PartitionedEntities")
        s_.fail(line.number, "partitioned meshes are not supported; save the mesh unpartitioned");
      else if (head == "$Nodes") {
        version4_ ? readNodes4() : readNodes2();
        haveNodes = true;
      } else if (head == "$Elements") {
        if (!haveNodes) s_.fail(line.number, "$Elements before $Nodes");
        version4_ ? readElements4() : readElements2();
        haveElements = true;
      } else
        skipSection(std::string(head.substr(1)), line.number);
    }
    if (!haveNodes) s_.fail(s_.line(), "no $Nodes section (truncated file?)");
    if (!haveElements) s_.fail(s_.line(), "no $Elements section (truncated file?)");
    // A named group without elements is a region that names nothing (reported by the
    // region checks), not a name that silently disappears.
    for (const auto& [key, named] : physicalNames_)
      if (key.first >= 1 && key.first <= 3)
        builder_.region(named.first, regionKindOfDimension(key.first), named.second);
    return builder_.build(s_.line() > 1 ? s_.line() - 1 : 1);
  }

 private:
  Line next(const std::string& context) {
    Line line;
    if (!s_.nextLine(line)) s_.fail(s_.line(), "file ends inside " + context + " (truncated?)");
    if (line.tokens[0][0] == '$')
      s_.fail(line.number, "unexpected '" + std::string(line.tokens[0]) + "' inside " + context +
                               " (section shorter than its counts say)");
    return line;
  }
  void expectEnd(const std::string& name) {
    Line line;
    if (!s_.nextLine(line)) s_.fail(s_.line(), "file ends before $End" + name + " (truncated?)");
    if (line.tokens[0] != "$End" + name)
      s_.fail(line.number, "expected $End" + name + ", found '" + std::string(line.text) +
                               "' (section longer than its counts say?)");
  }
  // The end of a format-4 section whose header announced `total` entries in blocks holding `seen`.
  void expectBlocksEnd(const std::string& name, int headLine, long long total, long long seen) {
    if (seen != total)
      s_.fail(headLine, "$" + name + " announces " + std::to_string(total) + " " + lowercase(name) +
                            " but its blocks hold " + std::to_string(seen));
    expectEnd(name);
  }
  static std::string lowercase(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }
  void expectTokens(const Line& line, size_t n, const std::string& what) {
    if (line.tokens.size() != n)
      s_.fail(line.number, what + ": expected " + std::to_string(n) + " values, found " +
                               std::to_string(line.tokens.size()));
  }
  long long integer(const Line& line, size_t i, const std::string& what) {
    return s_.toInt({line.tokens[i], line.number}, what);
  }
  // A tag stored as int: range-checked before it is narrowed (and before abs()).
  int tag(const Line& line, size_t i, const std::string& what) {
    return static_cast<int>(s_.toIntIn({line.tokens[i], line.number}, what, -kMaxTag, kMaxTag));
  }
  static constexpr long long kMaxTag = 2147483647;
  double number(const Line& line, size_t i, const std::string& what) {
    return s_.toDouble({line.tokens[i], line.number}, what);
  }
  // Counts from the file, checked to be non-negative; used as loop bounds (the loops stop at
  // end of file, so a huge count cannot hang).
  long long count(const Line& line, size_t i, const std::string& what) {
    const long long n = integer(line, i, what);
    if (n < 0) s_.fail(line.number, what + " is negative");
    return n;
  }

  void skipSection(const std::string& name, int startLine) {
    Line line;
    while (s_.nextLine(line))
      if (line.tokens[0] == "$End" + name) return;
    s_.fail(startLine, "section $" + name + " is never closed by $End" + name + " (truncated?)");
  }

  void readMeshFormat() {
    const Line line = next("$MeshFormat");
    if (line.tokens.size() < 3) s_.fail(line.number, "$MeshFormat: expected 'version file-type data-size'");
    const std::string v(line.tokens[0]);
    if (v == "4.1")
      version4_ = true;
    else if (v == "2.2" || v == "2.1" || v == "2.0" || v == "2")
      version4_ = false;
    else
      s_.fail(line.number,
              "MSH format version " + v + " is not supported; save as version 4.1 or 2.2 (ASCII)");
    if (integer(line, 1, "file type") != 0)
      s_.fail(line.number, "binary MSH files are not supported; save as ASCII (Mesh.Binary = 0)");
    expectEnd("MeshFormat");
  }

  void readPhysicalNames() {
    const long long n = count(next("$PhysicalNames"), 0, "number of physical names");
    for (long long i = 0; i < n; ++i) {
      const Line line = next("$PhysicalNames");
      if (line.tokens.size() < 3) s_.fail(line.number, "physical name: expected 'dimension tag \"name\"'");
      const long long dim = integer(line, 0, "physical dimension");
      const int physical = tag(line, 1, "physical tag");
      if (dim < 0 || dim > 3)
        s_.fail(line.number, "physical dimension " + std::to_string(dim) + " is not 0, 1, 2 or 3");
      const size_t open = line.text.find('"'), close = line.text.rfind('"');
      if (open == std::string_view::npos || close == open)
        s_.fail(line.number, "physical name must be in double quotes");
      const std::string name(line.text.substr(open + 1, close - open - 1));
      if (name.empty()) s_.fail(line.number, "empty physical name");
      const auto [it, added] = physicalNames_.emplace(std::make_pair(static_cast<int>(dim), physical),
                                                      std::make_pair(name, line.number));
      if (!added)
        s_.fail(line.number, "physical group (dimension " + std::to_string(dim) + ", tag " +
                                 std::to_string(physical) + ") is named twice (first at line " +
                                 std::to_string(it->second.second) + ")");
    }
    expectEnd("PhysicalNames");
  }

  void readEntities() {
    const Line head = next("$Entities");
    expectTokens(head, 4, "$Entities header (points, curves, surfaces, volumes)");
    long long n[4];
    for (int d = 0; d < 4; ++d) n[d] = count(head, d, "number of entities");
    for (int d = 0; d < 4; ++d)
      for (long long i = 0; i < n[d]; ++i) {
        const Line line = next("$Entities");
        const size_t physAt = d == 0 ? 4 : 7;  // after tag and coordinates / bounding box
        if (line.tokens.size() < physAt + 1)
          s_.fail(line.number, std::string(kindWord(d)) + " entity: too few values");
        const int entityTag = tag(line, 0, "entity tag");
        const long long np = count(line, physAt, "number of physical tags");
        if (line.tokens.size() < physAt + 1 + np)
          s_.fail(line.number,
                  "entity " + std::to_string(entityTag) + ": fewer physical tags than announced");
        std::vector<int> tags;
        for (long long k = 0; k < np; ++k)
          tags.push_back(std::abs(tag(line, physAt + 1 + k, "physical tag")));
        entityPhysicals_[{d, entityTag}] = tags;
      }
    expectEnd("Entities");
  }

  void readNodes4() {
    const Line head = next("$Nodes");
    expectTokens(head, 4, "$Nodes header (blocks, nodes, min tag, max tag)");
    const long long blocks = count(head, 0, "number of node blocks"),
                    total = count(head, 1, "number of nodes");
    long long seen = 0;
    std::vector<std::pair<long long, int>> tags;
    for (long long b = 0; b < blocks; ++b) {
      const Line bh = next("$Nodes");
      expectTokens(bh, 4, "node block header (entity dimension, entity tag, parametric, count)");
      const long long dim = integer(bh, 0, "entity dimension"),
                      parametric = integer(bh, 2, "parametric flag");
      const long long n = count(bh, 3, "number of nodes in block");
      if (dim < 0 || dim > 3) s_.fail(bh.number, "entity dimension " + std::to_string(dim) + " is not 0..3");
      tags.clear();
      for (long long i = 0; i < n; ++i) {
        const Line line = next("$Nodes");
        expectTokens(line, 1, "node tag");
        tags.push_back({integer(line, 0, "node tag"), line.number});
      }
      const size_t values = 3 + (parametric ? static_cast<size_t>(dim) : 0);
      for (long long i = 0; i < n; ++i) {
        const Line line = next("$Nodes");
        expectTokens(line, values, "node " + std::to_string(tags[i].first) + " coordinates");
        builder_.addNode(tags[i].first,
                         Vec3(number(line, 0, "x"), number(line, 1, "y"), number(line, 2, "z")), line.number);
      }
      seen += n;
    }
    expectBlocksEnd("Nodes", head.number, total, seen);
  }

  void readNodes2() {
    const long long n = count(next("$Nodes"), 0, "number of nodes");
    for (long long i = 0; i < n; ++i) {
      const Line line = next("$Nodes");
      expectTokens(line, 4, "node (tag x y z)");
      builder_.addNode(integer(line, 0, "node tag"),
                       Vec3(number(line, 1, "x"), number(line, 2, "y"), number(line, 3, "z")), line.number);
    }
    expectEnd("Nodes");
  }

  // Region set of the physical groups `tags` of dimension `dim`.
  int regionSetFor(int dim, const std::vector<int>& tags, int line) {
    std::vector<int> regions;
    for (int tag : tags) {
      auto it = physicalNames_.find({dim, tag});
      const std::string name = it != physicalNames_.end()
                                   ? it->second.first
                                   : std::string(kindWord(dim)) + "_" + std::to_string(tag);
      regions.push_back(builder_.region(name, regionKindOfDimension(dim),
                                        it != physicalNames_.end() ? it->second.second : line));
    }
    return builder_.regionSet(regions);
  }
  std::string groupName(int regionSet, int dim, const std::vector<int>& tags) {
    (void)regionSet;
    auto it = physicalNames_.find({dim, tags.empty() ? 0 : tags[0]});
    return std::string(kindWord(dim)) + " group '" +
           (it != physicalNames_.end()
                ? it->second.first
                : std::string(kindWord(dim)) + "_" + std::to_string(tags.empty() ? 0 : tags[0])) +
           "'";
  }

  // Checks what can be done with elements of `type` in groups `tags`; false: ignore them.
  bool accept(const GmshType& type, int regionSet, const std::vector<int>& tags, int line) {
    if (type.dim == 3 && type.code != 4)
      s_.fail(line, "element type " + std::to_string(type.code) + " (" + type.name +
                        ") is not supported: sutura needs 4-node tetrahedra");
    if (type.dim == 3) return true;
    const bool linear = type.code == 1 || type.code == 2 || type.code == 15;
    if (regionSet < 0) return false;  // lower-dimensional elements in no group: not needed
    if (!linear)
      s_.fail(line,
              "element type " + std::to_string(type.code) + " (" + type.name + ") in " +
                  groupName(regionSet, type.dim, tags) +
                  " is not supported: region elements must be 3-node triangles, 2-node lines or points");
    return true;
  }

  void add(const GmshType& type, long long id, const Line& line, size_t first, int regionSet) {
    if (type.dim == 3) {
      std::array<long long, 4> v;
      for (int k = 0; k < 4; ++k) v[k] = integer(line, first + k, "node tag");
      builder_.addTet(id, v, line.number, regionSet);
    } else {
      std::array<long long, 3> v{0, 0, 0};
      for (int k = 0; k < type.nodes; ++k) v[k] = integer(line, first + k, "node tag");
      builder_.addCell(id, type.dim, v, line.number, regionSet);
    }
  }

  void readElements4() {
    const Line head = next("$Elements");
    expectTokens(head, 4, "$Elements header (blocks, elements, min tag, max tag)");
    const long long blocks = count(head, 0, "number of element blocks"),
                    total = count(head, 1, "number of elements");
    long long seen = 0;
    for (long long b = 0; b < blocks; ++b) {
      const Line bh = next("$Elements");
      expectTokens(bh, 4, "element block header (entity dimension, entity tag, element type, count)");
      const long long dim = integer(bh, 0, "entity dimension");
      const int entity = tag(bh, 1, "entity tag");
      const long long code = integer(bh, 2, "element type"), n = count(bh, 3, "number of elements in block");
      const GmshType* type = gmshType(code);
      if (!type) s_.fail(bh.number, "unknown Gmsh element type " + std::to_string(code));
      if (dim != type->dim)
        s_.fail(bh.number,
                "element block of dimension " + std::to_string(dim) + " holds " + type->name + " elements");
      std::vector<int> tags;
      if (auto it = entityPhysicals_.find({type->dim, entity}); it != entityPhysicals_.end())
        tags = it->second;
      const int set = regionSetFor(type->dim, tags, bh.number);
      const bool keep = accept(*type, set, tags, bh.number);
      for (long long i = 0; i < n; ++i) {
        const Line line = next("$Elements");
        expectTokens(
            line, 1 + type->nodes,
            std::string(type->name) + " element (tag and " + std::to_string(type->nodes) + " node tags)");
        const long long id = integer(line, 0, "element tag");
        if (keep) add(*type, id, line, 1, set);
      }
      seen += n;
    }
    expectBlocksEnd("Elements", head.number, total, seen);
  }

  void readElements2() {
    const long long n = count(next("$Elements"), 0, "number of elements");
    for (long long i = 0; i < n; ++i) {
      const Line line = next("$Elements");
      if (line.tokens.size() < 3)
        s_.fail(line.number, "element: expected 'id type number-of-tags tags... nodes...'");
      const long long id = integer(line, 0, "element id"), code = integer(line, 1, "element type");
      const long long ntags = count(line, 2, "number of tags");
      const GmshType* type = gmshType(code);
      if (!type)
        s_.fail(line.number, "unknown Gmsh element type " + std::to_string(code) + " (element " +
                                 std::to_string(id) + ")");
      const size_t expected = 3 + static_cast<size_t>(ntags) + type->nodes;
      expectTokens(
          line, expected,
          "element " + std::to_string(id) + " (" + type->name + ", " + std::to_string(ntags) + " tags)");
      std::vector<int> tags;
      if (ntags >= 1) {
        const int physical = tag(line, 3, "physical tag");
        if (physical != 0) tags.push_back(std::abs(physical));
      }
      const int set = regionSetFor(type->dim, tags, line.number);
      if (accept(*type, set, tags, line.number)) add(*type, id, line, 3 + static_cast<size_t>(ntags), set);
    }
    expectEnd("Elements");
  }

  TextScanner s_;
  MeshBuilder builder_;
  bool version4_ = true;
  std::map<std::pair<int, int>, std::pair<std::string, int>> physicalNames_;  // (dim, tag) -> (name, line)
  std::map<std::pair<int, int>, std::vector<int>> entityPhysicals_;  // (dim, entity) -> physical tags
};

}  // namespace

TetMesh readGmsh(const std::string& path) { return GmshParser(TextScanner::fromFile(path)).parse(); }

TetMesh parseGmsh(std::string text, const std::string& sourceName) {
  return GmshParser(TextScanner(std::move(text), sourceName)).parse();
}

}  // namespace sutura::mesh
