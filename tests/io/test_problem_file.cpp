// Problem-file parsing, overrides and key validation: every message names the key, the allowed
// range and the value given.
#include "primer/io/problem_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "primer/error.hpp"
#include "support/errors.hpp"

namespace {

namespace io = primer::io;

using primer::test::input_error_message;

TEST(ProblemFile, ScalarsBecomeTypedValues) {
  const auto doc = io::parse_yaml("a: 1.5\nb: [1, -2e-3]\nc: fuel\nd: '3'\ne: .nan\nf: true\n", "t");
  EXPECT_DOUBLE_EQ(doc["a"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(doc["b"][1].get<double>(), -2e-3);
  EXPECT_EQ(doc["c"].get<std::string>(), "fuel");
  EXPECT_TRUE(doc["d"].is_string());  // quoted stays a string
  EXPECT_TRUE(std::isnan(doc["e"].get<double>()));
  EXPECT_TRUE(doc["f"].get<bool>());
}

TEST(ProblemFile, MalformedYamlNamesTheLine) {
  const auto msg = input_error_message([] { io::parse_yaml("a: 1\nb: [1, 2\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml: malformed YAML at line"), std::string::npos) << msg;
}

TEST(ProblemFile, DuplicateKeysAreRejected) {
  const auto msg = input_error_message([] { io::parse_yaml("a: 1\na: 2\n", "dup.yaml"); });
  EXPECT_NE(msg.find("'a' is given twice"), std::string::npos) << msg;
}

TEST(ProblemFile, MissingFileIsAnInputError) {
  EXPECT_THROW(io::load_problem_file("/nonexistent/problem.yaml"), primer::input_error);
}

TEST(ProblemFile, OverridesReplaceAndNest) {
  auto doc = io::parse_yaml("x0: [0.1, 0.2]\nT: 1\n", "t");
  io::apply_override(doc, "x0=[0.3,-0.1]");
  io::apply_override(doc, "orbit.e=0.2");
  EXPECT_DOUBLE_EQ(doc["x0"][0].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(doc["x0"][1].get<double>(), -0.1);
  EXPECT_DOUBLE_EQ(doc["orbit"]["e"].get<double>(), 0.2);
  EXPECT_THROW(io::apply_override(doc, "novalue"), primer::input_error);
}

TEST(KeyReader, MessagesNameKeyRangeAndValue) {
  const auto doc = io::parse_yaml("T: -1\nx0: [1]\nv: [1, nan]\nc: energy\nw: abc\n", "t");
  EXPECT_EQ(input_error_message([&] { io::key_reader(doc, "attitude").number("T", 0.0, 10.0); }),
            "attitude: 'T' must be in [0, 10], got -1");
  EXPECT_EQ(input_error_message([&] { io::key_reader(doc, "attitude").vector("x0", 2, -1, 1); }),
            "attitude: 'x0' must be a list of 2 numbers, got [1.0]");
  EXPECT_EQ(input_error_message([&] { io::key_reader(doc, "attitude").vector("v", 2, -5, 5); }),
            "attitude: 'v[1]' must be a finite number, got nan");
  EXPECT_EQ(input_error_message([&] { io::key_reader(doc, "attitude").choice("c", {"time", "fuel"}); }),
            "attitude: 'c' must be one of time, fuel, got 'energy'");
  EXPECT_EQ(input_error_message([&] { io::key_reader(doc, "attitude").number("w", 0, 1); }),
            "attitude: 'w' must be a number, got 'abc'");
  EXPECT_EQ(input_error_message([&] { io::key_reader(doc, "attitude").number("missing", 0, 1); }),
            "attitude: 'missing' must be given (a number), got nothing");
}

TEST(KeyReader, UnknownKeysAreRejectedByName) {
  const auto doc = io::parse_yaml("T: 1\ntypo: 2\n", "t");
  io::key_reader keys(doc, "attitude");
  EXPECT_DOUBLE_EQ(keys.number("T", 0, 5), 1.0);
  try {
    keys.finish({"T"});
    FAIL();
  } catch (const primer::input_error& e) {
    EXPECT_EQ(e.field(), "typo");
    EXPECT_STREQ(e.what(), "attitude: unknown key 'typo' (accepted keys: T)");
  }
}

TEST(KeyReader, DefaultsApplyOnlyWhenAbsent) {
  const auto doc = io::parse_yaml("m: shooting\n", "t");
  io::key_reader keys(doc, "attitude");
  EXPECT_EQ(keys.choice("m", {"closed_form", "shooting"}, "closed_form"), "shooting");
  EXPECT_EQ(keys.choice("n", {"a", "b"}, "b"), "b");
  EXPECT_DOUBLE_EQ(keys.number("z", 0, 1, 0.5), 0.5);
}

}  // namespace
