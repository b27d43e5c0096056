// VTU files are well-formed XML that ParaView's reader layout expects, and every count
// and value reads back exactly, in ASCII and in base64 binary.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

#include "framework/base/Error.h"
#include "framework/io/VtuWriter.h"

namespace sutura {
namespace {

// Two tetrahedra sharing a face, with coordinates that are not short decimals.
Eigen::Matrix3Xd fivePoints() {
  Eigen::Matrix3Xd p(3, 5);
  p << 0, 1, 0, 0, 1.0 / 3.0,  //
      0, 0, 1, 0, 0.1 + 0.2,   //
      0, 0, 0, 1, -2.5e-7;
  return p;
}
const std::vector<std::array<int, 4>> kTets = {{0, 1, 2, 3}, {1, 2, 3, 4}};

const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* e, const char* name) {
  const tinyxml2::XMLElement* c = e ? e->FirstChildElement(name) : nullptr;
  if (!c) ADD_FAILURE() << "missing element <" << name << ">";
  return c;
}

const tinyxml2::XMLElement* arrayNamed(const tinyxml2::XMLElement* group, const std::string& name) {
  for (auto* a = group->FirstChildElement("DataArray"); a; a = a->NextSiblingElement("DataArray"))
    if (a->Attribute("Name") && name == a->Attribute("Name")) return a;
  ADD_FAILURE() << "no DataArray named " << name;
  return nullptr;
}

std::vector<double> asciiValues(const tinyxml2::XMLElement* a) {
  std::vector<double> v;
  std::istringstream in(a->GetText());
  std::string word;
  while (in >> word) v.push_back(std::stod(word));
  return v;
}

// Decodes a binary DataArray: UInt64 byte count, then the values.
template <class T>
std::vector<T> binaryValues(const tinyxml2::XMLElement* a) {
  std::vector<unsigned char> bytes = base64Decode(a->GetText());
  EXPECT_GE(bytes.size(), 8u);
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data(), 8);
  EXPECT_EQ(size, bytes.size() - 8) << "header byte count";
  std::vector<T> v(static_cast<std::size_t>(size / sizeof(T)));
  std::memcpy(v.data(), bytes.data() + 8, v.size() * sizeof(T));
  return v;
}

VtuWriter sampleWriter() {
  VtuWriter w(fivePoints());
  w.setTetrahedra(kTets);
  Eigen::Matrix3Xd u = fivePoints() * 0.01;
  w.addPointVectors("displacement", u);
  w.addPointInts("onSkin", {1, 0, 1, 0, 1});
  w.addCellScalars("detF", {0.98765432101234567, 1.0 + 1e-15});
  w.addCellInts("region", {2, 5});
  w.addFieldString("converged", "false: stopped after 50 iterations");
  w.addFieldInt("iterations", 50);
  return w;
}

TEST(VtuWriter, AsciiIsWellFormedAndValuesRoundTrip) {
  std::string text = sampleWriter().toString(VtuEncoding::Ascii);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  auto* file = doc.FirstChildElement("VTKFile");
  ASSERT_NE(file, nullptr);
  EXPECT_STREQ(file->Attribute("type"), "UnstructuredGrid");
  auto* grid = child(file, "UnstructuredGrid");
  auto* piece = child(grid, "Piece");
  EXPECT_EQ(piece->IntAttribute("NumberOfPoints"), 5);
  EXPECT_EQ(piece->IntAttribute("NumberOfCells"), 2);

  auto* points = child(child(piece, "Points"), "DataArray");
  EXPECT_EQ(points->IntAttribute("NumberOfComponents"), 3);
  std::vector<double> p = asciiValues(points);
  ASSERT_EQ(p.size(), 15u);
  Eigen::Matrix3Xd expected = fivePoints();
  for (int i = 0; i < 15; ++i) EXPECT_EQ(p[i], expected.data()[i]) << "coordinate " << i;  // exact, not near

  auto* cells = child(piece, "Cells");
  std::vector<double> conn = asciiValues(arrayNamed(cells, "connectivity"));
  EXPECT_EQ(conn, (std::vector<double>{0, 1, 2, 3, 1, 2, 3, 4}));
  EXPECT_EQ(asciiValues(arrayNamed(cells, "offsets")), (std::vector<double>{4, 8}));
  EXPECT_EQ(asciiValues(arrayNamed(cells, "types")), (std::vector<double>{10, 10}));

  auto* pointData = child(piece, "PointData");
  std::vector<double> u = asciiValues(arrayNamed(pointData, "displacement"));
  ASSERT_EQ(u.size(), 15u);
  EXPECT_EQ(u[14], expected(2, 4) * 0.01);
  EXPECT_EQ(asciiValues(arrayNamed(pointData, "onSkin")), (std::vector<double>{1, 0, 1, 0, 1}));
  auto* cellData = child(piece, "CellData");
  std::vector<double> detF = asciiValues(arrayNamed(cellData, "detF"));
  EXPECT_EQ(detF, (std::vector<double>{0.98765432101234567, 1.0 + 1e-15}));
  EXPECT_STREQ(arrayNamed(cellData, "region")->Attribute("type"), "Int32");

  // Field data: the string as VTK's character codes, ended by 0.
  auto* field = child(grid, "FieldData");
  auto* converged = arrayNamed(field, "converged");
  EXPECT_STREQ(converged->Attribute("type"), "String");
  std::string decoded;
  for (double c : asciiValues(converged))
    if (c != 0) decoded += static_cast<char>(c);
  EXPECT_EQ(decoded, "false: stopped after 50 iterations");
  EXPECT_EQ(asciiValues(arrayNamed(field, "iterations")), (std::vector<double>{50}));
}

TEST(VtuWriter, Base64BinaryDecodesToTheSameValues) {
  std::string text = sampleWriter().toString(VtuEncoding::Base64);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  auto* file = doc.FirstChildElement("VTKFile");
  EXPECT_STREQ(file->Attribute("header_type"), "UInt64");
  EXPECT_STREQ(file->Attribute("byte_order"), "LittleEndian");
  auto* piece = file->FirstChildElement("UnstructuredGrid")->FirstChildElement("Piece");
  auto* points = piece->FirstChildElement("Points")->FirstChildElement("DataArray");
  EXPECT_STREQ(points->Attribute("format"), "binary");
  std::vector<double> p = binaryValues<double>(points);
  ASSERT_EQ(p.size(), 15u);
  Eigen::Matrix3Xd expected = fivePoints();
  for (int i = 0; i < 15; ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(p[i]), std::bit_cast<std::uint64_t>(expected.data()[i]));
  auto* cells = piece->FirstChildElement("Cells");
  EXPECT_EQ(binaryValues<std::int64_t>(arrayNamed(cells, "connectivity")),
            (std::vector<std::int64_t>{0, 1, 2, 3, 1, 2, 3, 4}));
  EXPECT_EQ(binaryValues<std::int64_t>(arrayNamed(cells, "offsets")), (std::vector<std::int64_t>{4, 8}));
  EXPECT_EQ(binaryValues<std::uint8_t>(arrayNamed(cells, "types")), (std::vector<std::uint8_t>{10, 10}));
  EXPECT_EQ(binaryValues<std::int32_t>(arrayNamed(piece->FirstChildElement("CellData"), "region")),
            (std::vector<std::int32_t>{2, 5}));
  EXPECT_EQ(binaryValues<double>(arrayNamed(piece->FirstChildElement("CellData"), "detF"))[0],
            0.98765432101234567);
}

TEST(VtuWriter, TrianglesUseTheTriangleCellType) {
  VtuWriter w(fivePoints());
  w.setTriangles({{0, 1, 2}, {1, 2, 4}, {0, 3, 4}});
  w.addCellScalars("stretch", {1.0, 1.1, 1.2});
  std::string text = w.toString(VtuEncoding::Ascii);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS);
  auto* piece =
      doc.FirstChildElement("VTKFile")->FirstChildElement("UnstructuredGrid")->FirstChildElement("Piece");
  EXPECT_EQ(piece->IntAttribute("NumberOfCells"), 3);
  auto* cells = piece->FirstChildElement("Cells");
  EXPECT_EQ(asciiValues(arrayNamed(cells, "types")), (std::vector<double>{5, 5, 5}));
  EXPECT_EQ(asciiValues(arrayNamed(cells, "offsets")), (std::vector<double>{3, 6, 9}));
}

TEST(VtuWriter, NodeMajorVectorsMatchColumns) {
  VtuWriter a(fivePoints()), b(fivePoints());
  a.setTetrahedra(kTets);
  b.setTetrahedra(kTets);
  Eigen::Matrix3Xd columns = fivePoints() * 2.0;
  Vector nodeMajor = Eigen::Map<const Vector>(columns.data(), columns.size());
  a.addPointVectors("u", columns);
  b.addPointVectors("u", nodeMajor);
  EXPECT_EQ(a.toString(VtuEncoding::Ascii), b.toString(VtuEncoding::Ascii));
}

TEST(VtuWriter, BadInputIsRefusedWithTheArrayName) {
  VtuWriter w(fivePoints());
  EXPECT_THROW(w.toString(), InputError);  // no cells yet
  EXPECT_THROW(w.setTetrahedra({{0, 1, 2, 5}}), InputError);
  EXPECT_THROW(w.setTriangles({{0, -1, 2}}), InputError);
  w.setTetrahedra(kTets);
  EXPECT_THROW(w.addPointScalars("short", {1, 2, 3}), InputError);
  EXPECT_THROW(w.addCellScalars("long", {1, 2, 3}), InputError);
  EXPECT_THROW(w.addPointVectors("bad", Vector(Vector::Zero(14))), InputError);
  try {
    w.addCellScalars("energyDensity", {1.0, std::numeric_limits<double>::infinity()});
    FAIL() << "infinity accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("energyDensity"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("value 1"), std::string::npos);
  }
  w.addPointScalars("s", {1, 2, 3, 4, 5});
  EXPECT_THROW(w.addPointScalars("s", {1, 2, 3, 4, 5}), InputError);  // duplicate name
  EXPECT_THROW(w.addFieldScalar("nan", std::nan("")), InputError);
  Eigen::Matrix3Xd bad = fivePoints();
  bad(1, 1) = std::nan("");
  EXPECT_THROW(VtuWriter{bad}, InputError);
  EXPECT_THROW(w.write("/nonexistent-folder/x.vtu"), InputError);
}

TEST(VtuWriter, NamesAreXmlEscaped) {
  VtuWriter w(fivePoints());
  w.setTetrahedra(kTets);
  w.addCellScalars("a<b & \"c\"", {1, 2});
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(w.toString(VtuEncoding::Ascii).c_str()), tinyxml2::XML_SUCCESS);
  auto* cellData = doc.FirstChildElement("VTKFile")
                       ->FirstChildElement("UnstructuredGrid")
                       ->FirstChildElement("Piece")
                       ->FirstChildElement("CellData");
  EXPECT_STREQ(cellData->FirstChildElement("DataArray")->Attribute("Name"), "a<b & \"c\"");
}

TEST(Base64, KnownVectorsAndRoundTrip) {
  auto enc = [](const std::string& s) {
    return base64Encode(reinterpret_cast<const unsigned char*>(s.data()), s.size());
  };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("M"), "TQ==");
  EXPECT_EQ(enc("Ma"), "TWE=");
  EXPECT_EQ(enc("Man"), "TWFu");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
  std::vector<unsigned char> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<unsigned char>(i);
  for (std::size_t n = 0; n <= all.size(); n += 37) {
    std::vector<unsigned char> part(all.begin(), all.begin() + static_cast<long>(n));
    EXPECT_EQ(base64Decode(base64Encode(part.data(), part.size())), part);
  }
  EXPECT_THROW(base64Decode("ab$d"), InputError);
}

TEST(Pvd, CollectionListsEveryFile) {
  std::string text = pvdCollection({{0, "suture.vtu", "suture"}, {1, "gravity.vtu", "gravity"}});
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(text.c_str()), tinyxml2::XML_SUCCESS);
  auto* c = doc.FirstChildElement("VTKFile")->FirstChildElement("Collection");
  auto* first = c->FirstChildElement("DataSet");
  EXPECT_STREQ(first->Attribute("file"), "suture.vtu");
  EXPECT_STREQ(first->NextSiblingElement("DataSet")->Attribute("file"), "gravity.vtu");
  EXPECT_EQ(first->NextSiblingElement("DataSet")->DoubleAttribute("timestep"), 1.0);
}

}  // namespace
}  // namespace sutura
