// The schema machinery on a toy section: keys allowed, types and ranges checked with the key path, the
// echo round-trips, a section's own check runs after reading.
#include "optimize/config/json_schema.hpp"

#include <gtest/gtest.h>

#include "expect_error.hpp"

namespace orthocast::optimize {
namespace {

struct Toy {
  double length_mm = 2;
  int count = 3;
  bool on = true;
  std::string name = "a";
  std::optional<geometry::Vec3> where;
  int mode = 1;
};

Schema<Toy> toy_schema() {
  return {
      {number<Toy>("length_mm", &Toy::length_mm, 0.0, 10.0, true), integer<Toy>("count", &Toy::count, 1, 5),
       boolean<Toy>("on", &Toy::on), text<Toy>("name", &Toy::name), optional_point<Toy>("where", &Toy::where),
       choice<Toy, int>("mode", &Toy::mode, {{"one", 1}, {"two", 2}}, "\"one\" or \"two\"")},
      [](const Toy& t, const JsonReader&) {
        if (t.count > 4 && t.on) throw std::invalid_argument("'toy.count' > 4 needs \"on\": false");
      }};
}

Toy read(const std::string& text) {
  Toy t;
  read_section(JsonReader(parse_json_text(text, "toy"), "toy"), toy_schema(), t);
  return t;
}

void expect_error(const std::string& text, const std::string& fragment) {
  test::expect_invalid([&] { read(text); }, fragment);
}

TEST(JsonSchema, ReadsPresentKeysAndKeepsDefaults) {
  const Toy t = read(R"({"length_mm": 4.5, "where": [1, 2, 3], "mode": "two"})");
  EXPECT_DOUBLE_EQ(t.length_mm, 4.5);
  EXPECT_EQ(t.count, 3);
  ASSERT_TRUE(t.where);
  EXPECT_EQ(*t.where, geometry::Vec3(1, 2, 3));
  EXPECT_EQ(t.mode, 2);
}

TEST(JsonSchema, EchoRoundTripsAndOmitsAbsentOptionals) {
  const nlohmann::json echo = write_section(toy_schema(), read(R"({"count": 2})"));
  EXPECT_FALSE(echo.contains("where"));
  EXPECT_EQ(echo["mode"], "one");
  EXPECT_EQ(write_section(toy_schema(), read(echo.dump())), echo);
}

TEST(JsonSchema, ErrorsNameTheKeyPathTheProblemAndTheRange) {
  expect_error(R"({"lenght_mm": 1})",
               "unknown key 'toy.lenght_mm'; allowed here: length_mm, count, on, name, where, mode");
  expect_error(R"({"length_mm": 0})", "'toy.length_mm' = 0 is out of range; it must be > 0 and <= 10");
  expect_error(R"({"length_mm": "2"})", "'toy.length_mm' must be a number");
  expect_error(R"({"count": 2.5})", "'toy.count' must be a whole number");
  expect_error(R"({"count": 9})", "'toy.count' = 9 is out of range [1, 5]");
  expect_error(R"({"on": 1})", "'toy.on' must be true or false");
  expect_error(R"({"where": [1, 2]})", "'toy.where' must be an array of three numbers");
  expect_error(R"({"mode": "three"})", "'toy.mode' must be \"one\" or \"two\"");
  expect_error(R"({"count": 5})", "needs \"on\": false");
  expect_error(R"([1])", "'toy' must be a JSON object");
  expect_error(R"({"count": )", "toy is not valid JSON");
}

}  // namespace
}  // namespace orthocast::optimize
