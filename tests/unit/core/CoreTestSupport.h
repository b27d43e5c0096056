#pragma once
// Small components used only by the object-model tests, and helpers to check messages.
// Included by one test program each (every test_*.cpp is its own program), so each
// registration happens once per program.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/core/Component.h"
#include "framework/core/SceneLoader.h"

namespace sutura::test {

enum class ProbeMode { Fast, Exact };
SUTURA_ENUM_WORDS(ProbeMode, {ProbeMode::Fast, "fast"}, {ProbeMode::Exact, "exact"})

// Every kind of field, with limits that the tests can break.
class TestProbe : public Component {
 public:
  Data<double> number{this, "number", 1.0, "A length", "m", Positive()};
  Data<int> count{this, "count", 3, "A small integer", InRange(0, 10)};
  Data<bool> flag{this, "flag", false, "A boolean"};
  Data<Vec3> vector{this, "vector", Vec3(0, 0, 0), "Three numbers"};
  Data<std::vector<double>> list{this, "list", {}, "Numbers"};
  Data<std::vector<int>> indices{this, "indices", {}, "Node indices", NonNegative()};
  Data<std::vector<std::string>> words{this, "words", {}, "Words"};
  Data<ProbeMode> mode{this, "mode", ProbeMode::Fast, "How to work"};
  Data<FilePath> file{this, "file", FilePath(), "A file"};
  Data<std::string> text{this, "text", "", "Free text"};
  Link<TestProbe> peer{this, "peer", "Another probe"};

  void init() override { initLog().push_back(path()); }
  static std::vector<std::string>& initLog() {
    static std::vector<std::string> log;
    return log;
  }
};

// A required field, an unconstrained integer (to link into a constrained one) and a
// link to a probe (to make wrong-type links).
class TestNeedsValue : public Component {
 public:
  RequiredData<double> value{this, "value", "Must be given", "Pa"};
  Data<int> big{this, "big", 20, "An integer without limits"};
  Link<TestProbe> probe{this, "probe", "A probe"};
  void init() override { TestProbe::initLog().push_back(path()); }
};

SUTURA_REGISTER_COMPONENT(TestProbe, "TestProbe", "test", "Fields of every kind (tests only)");
SUTURA_REGISTER_COMPONENT(TestNeedsValue, "TestNeedsValue", "test", "A required field (tests only)");

// The message of the InputError `f` throws ("" and a test failure when it throws none).
template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

// Loads, links and inits a scene given as text named `file`.
inline std::unique_ptr<Scene> loadAndInit(const std::string& xml,
                                          const std::string& file = "/scenes/test.xml",
                                          const LoadOptions& options = {}) {
  auto scene = loadSceneFromString(xml, file, options);
  scene->link();
  scene->init();
  return scene;
}

inline std::string errorOfScene(const std::string& xml, const std::string& file = "/scenes/test.xml",
                                const LoadOptions& options = {}) {
  return inputErrorOf([&] { loadAndInit(xml, file, options); });
}

}  // namespace sutura::test

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text)
