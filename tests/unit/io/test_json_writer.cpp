// The JSON writer keeps key order, escapes strings, refuses NaN/inf, and every double it
// writes reads back bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "framework/io/Json.h"

namespace sutura {
namespace {

TEST(Json, DoublesRoundTripBitForBit) {
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                -2.5e-300,
                                1e308,
                                DBL_MAX,
                                DBL_MIN,
                                4.9e-324 /* subnormal */,
                                -0.0,
                                0.0,
                                123456789.123456789,
                                1e-7,
                                2.0,
                                9007199254740993.0,
                                M_PI};
  std::mt19937_64 random(12345);
  while (values.size() < 5000) {
    double d = std::bit_cast<double>(random());
    if (std::isfinite(d)) values.push_back(d);
  }
  JsonArray array(values.begin(), values.end());
  JsonValue parsed = parseJson(toJson(JsonValue(array)));
  ASSERT_EQ(parsed.asArray().size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    double back = parsed.asArray()[i].asDouble();
    ASSERT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(values[i]))
        << "value " << values[i] << " written as " << formatDouble(values[i]);
  }
}

TEST(Json, WholeDoublesStayDoubles) {
  EXPECT_EQ(formatDouble(2.0), "2.0");
  EXPECT_EQ(formatDouble(1e300).find_first_of("eE") != std::string::npos, true);
  JsonValue back = parseJson(toJson(JsonValue(2.0)));
  EXPECT_EQ(back.type(), JsonValue::Type::Number);
  JsonValue integer = parseJson(toJson(JsonValue(7)));
  EXPECT_EQ(integer.type(), JsonValue::Type::Integer);
  EXPECT_EQ(integer.asInteger(), 7);
}

TEST(Json, KeysKeepInsertionOrderAndSetReplacesInPlace) {
  JsonObject o;
  o.set("zeta", 1).set("alpha", 2).set("mid", 3).set("alpha", 20);
  std::string text = toJson(JsonValue(o), 0);
  EXPECT_EQ(text, "{\"zeta\": 1, \"alpha\": 20, \"mid\": 3}");
  JsonValue back = parseJson(text);
  ASSERT_EQ(back.asObject().size(), 3u);
  EXPECT_EQ(back.asObject().items()[1].first, "alpha");
  EXPECT_EQ(back.asObject().at("alpha").asInteger(), 20);
}

TEST(Json, NestedObjectsAndArraysRoundTrip) {
  JsonObject root;
  root.child("suture").set("converged", true).set("energy", 1.25e-3).set("note", nullptr);
  root.child("gravity").set("apex", JsonArray{0.0, 0.071, -0.0123});
  root.set("stages", JsonArray{JsonValue("suture"), JsonValue("gravity")});
  JsonValue back = parseJson(toJson(JsonValue(root)));
  const JsonObject& o = back.asObject();
  EXPECT_TRUE(o.at("suture").asObject().at("converged").asBool());
  EXPECT_EQ(o.at("suture").asObject().at("energy").asDouble(), 1.25e-3);
  EXPECT_TRUE(o.at("suture").asObject().at("note").isNull());
  EXPECT_EQ(o.at("gravity").asObject().at("apex").asArray()[2].asDouble(), -0.0123);
  EXPECT_EQ(o.at("stages").asArray()[1].asString(), "gravity");
}

TEST(Json, StringsAreEscapedAndReadBack) {
  std::string tricky = "quote \" backslash \\ newline \n tab \t bell \x07 unit \x1f slash / ünïcode µ";
  std::string text = toJson(JsonValue(tricky), 0);
  EXPECT_EQ(text.find('\n'), std::string::npos);       // no raw newline inside the string
  EXPECT_NE(text.find("\\u0007"), std::string::npos);  // control characters as \u escapes
  EXPECT_NE(text.find("\\\""), std::string::npos);
  EXPECT_EQ(parseJson(text).asString(), tricky);
  EXPECT_EQ(parseJson("\"\\u00b5\\ud83d\\ude00\"").asString(), "µ\xF0\x9F\x98\x80");
}

TEST(Json, NonFiniteNumbersAreRefusedNamingTheKey) {
  JsonObject o;
  o.child("gravity").set("minDetF", std::numeric_limits<double>::quiet_NaN());
  try {
    toJson(JsonValue(o));
    FAIL() << "NaN was written";
  } catch (const JsonError& e) {
    EXPECT_NE(std::string(e.what()).find("gravity.minDetF"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
  EXPECT_THROW(formatDouble(std::numeric_limits<double>::infinity()), JsonError);
  EXPECT_THROW(toJson(JsonValue(JsonArray{1.0, -std::numeric_limits<double>::infinity()})), JsonError);
}

TEST(Json, BadTextIsRefusedWithItsPosition) {
  for (const char* bad : {"{\"a\": 1,}", "[1, 2", "{\"a\": 1, \"a\": 2}", "01", "1.", "nan", "\"open",
                          "[1] x", "{a: 1}", "\"\\x\"", "-", "1e"}) {
    EXPECT_THROW(parseJson(bad), JsonError) << bad;
  }
  try {
    parseJson("{\n  \"a\": 1,\n  \"b\": tru\n}");
    FAIL();
  } catch (const JsonError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(Json, WrongTypeAccessThrows) {
  JsonValue v(3.5);
  EXPECT_THROW(v.asString(), JsonError);
  EXPECT_THROW(v.asInteger(), JsonError);
  EXPECT_EQ(v.asDouble(), 3.5);
  JsonObject o;
  EXPECT_THROW(o.at("missing"), std::out_of_range);
}

}  // namespace
}  // namespace sutura
