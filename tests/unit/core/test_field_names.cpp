// Field members must not hide methods of Component (docs/architecture.md, "Object model"):
// the compile-time check SUTURA_REGISTER_COMPONENT applies, and the XML names that stay
// the same when a member takes the Field/Link suffix.
#include <algorithm>
#include <string>
#include <vector>

#include "CoreTestSupport.h"

using namespace sutura;

namespace {

// Every name of SUTURA_COMPONENT_METHOD_NAMES is a method of Component: this does not
// compile when the list names something Component no longer has.
#define SUTURA_TEST_USING(unused, method) using Component::method;
struct ListedNamesAreComponentMethods : Component {
  SUTURA_COMPONENT_METHOD_NAMES(SUTURA_TEST_USING, )
};
#undef SUTURA_TEST_USING

struct HidesSummary : Component {
  Data<bool> summary{this, "summary", true, "Hides Component::summary()"};
};
struct HidesState : Component {
  Link<Component> state{this, "state", "Hides Component::state()"};
};
struct HidesNodeThroughABase : HidesState {
  Link<Node> node{this, "node", "Hides Component::node()"};
};
struct InheritsAHidingField : HidesSummary {};
struct SuffixedNames : Component {
  Data<bool> summaryField{this, "summary", true, "Named after the rule"};
  Link<Component> stateLink{this, "state", "Named after the rule"};
};
struct OverridesSummary : Component {
  std::vector<std::string> summary() const override { return {"one line"}; }
};

}  // namespace

TEST(FieldNames, AFieldNamedAfterAComponentMethodIsDetected) {
  EXPECT_TRUE(detail::fieldHidesComponentMethod<HidesSummary>());
  EXPECT_TRUE(detail::DataMemberNamed_summary<HidesSummary>::value);
  EXPECT_TRUE(detail::DataMemberNamed_state<HidesState>::value);
  EXPECT_TRUE(detail::DataMemberNamed_node<HidesNodeThroughABase>::value);
  EXPECT_TRUE(detail::DataMemberNamed_state<HidesNodeThroughABase>::value);
  EXPECT_TRUE(detail::fieldHidesComponentMethod<InheritsAHidingField>());
}

TEST(FieldNames, SuffixedFieldsAndOverridesAreAccepted) {
  EXPECT_FALSE(detail::fieldHidesComponentMethod<Component>());
  EXPECT_FALSE(detail::fieldHidesComponentMethod<SuffixedNames>());
  EXPECT_FALSE(detail::fieldHidesComponentMethod<OverridesSummary>());
  EXPECT_FALSE(detail::fieldHidesComponentMethod<test::TestProbe>());
  // Overloaded methods (fail) are not data members either.
  EXPECT_FALSE(detail::DataMemberNamed_fail<SuffixedNames>::value);
}

TEST(FieldNames, RenamedMembersKeepTheirXmlNames) {
  const auto hasField = [](const char* component, const std::string& field) {
    const ComponentInfo* info = Factory::instance().find(component);
    if (!info) return false;
    const std::vector<FieldDoc> docs = Factory::fieldDocs(*info);
    return std::any_of(docs.begin(), docs.end(), [&](const FieldDoc& d) { return d.name == field; });
  };
  EXPECT_TRUE(hasField("MetricsExporter", "summary"));
  EXPECT_TRUE(hasField("VtuExporter", "state"));
  EXPECT_TRUE(hasField("SvgViewExporter", "state"));
  EXPECT_TRUE(hasField("GmshLoader", "scale"));
  EXPECT_TRUE(hasField("VtkLoader", "scale"));
}
