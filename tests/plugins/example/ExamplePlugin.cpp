// A tiny external component library ("plugin"), built as libsutura_example.so and loaded by
// <RequiredPlugin name="sutura_example"/>. It shows everything a plugin needs: components
// registered with SUTURA_REGISTER_COMPONENT and one SUTURA_COMPONENT_LIBRARY entry point.
// The tests use its one component for fields of every kind and for the run outputs.
#include <cmath>
#include <fstream>

#include "framework/core/Component.h"

namespace sutura::example {

enum class ReportMode { Linear, Quadratic };
SUTURA_ENUM_WORDS(ReportMode, {ReportMode::Linear, "linear"}, {ReportMode::Quadratic, "quadratic"})

class ExampleOutput : public Component {
 public:
  Data<double> value{this, "value", 1.0, "A length to report", "m", NonNegative()};
  Data<int> repeat{this, "repeat", 1, "How many lines to write", InRange(0, 1000)};
  Data<Vec3> direction{this, "direction", Vec3(0, 0, 1), "A direction (3 numbers)"};
  Data<ReportMode> mode{this, "mode", ReportMode::Linear, "How the value is reported"};
  Data<bool> converge{this, "converge", true,
                      "false: the run reports that it did not converge (to test exit code 3)"};
  Data<std::vector<int>> indices{
      this, "indices", {}, "Node indices (for the tests of index lists)", NonNegative()};
  Data<FilePath> input{this, "input", FilePath(),
                       "A file that must exist when given (relative to the scene)"};
  Link<Component> other{this, "other", "Another component this one reports on"};

  void init() override {
    if (!input().empty()) {
      std::ifstream f(input().resolved());
      if (!f) fail(input, "cannot open '" + input().resolved() + "'");
    }
  }

  void run(RunContext& context) override {
    std::ofstream out(context.outputFile(name() + ".txt"));
    double v = mode() == ReportMode::Quadratic ? value() * value() : value();
    for (int k = 0; k < repeat(); ++k) out << v << '\n';
    if (other) out << "other " << other->path() << '\n';
    if (!out) fail("cannot write " + context.outputFile(name() + ".txt").string());
    if (!converge()) throw ConvergenceError("ExampleOutput was told not to converge");
  }

  std::vector<std::string> summary() const override {
    return {"reports " + std::string(enumWord(mode())) + " value " + std::to_string(value())};
  }
};

SUTURA_REGISTER_COMPONENT(ExampleOutput, "ExampleOutput", "example",
                          "Writes its value to NAME.txt when the scene runs (plugin example)");

}  // namespace sutura::example

SUTURA_COMPONENT_LIBRARY("sutura_example");
