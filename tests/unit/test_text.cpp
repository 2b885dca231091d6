#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "common/text.hpp"

using namespace fluidbed;

TEST_CASE("text: the number formats") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(shortest_text(0.05) == "0.05");
  CHECK(shortest_text(1e-5) == "1e-05");
  CHECK(shortest_text(2.0) == "2");
  CHECK(shortest_text(0.1 + 0.2) == "0.30000000000000004");
  CHECK(shortest_text(inf) == "inf");
  CHECK(json_number_text(2.0) == "2.0");
  CHECK(json_number_text(0.05) == "0.05");
  CHECK(json_number_text(inf) == "null");
  CHECK(printf_g(0.05) == "0.05");
  CHECK(printf_g(1e-5) == "1e-05");
  CHECK(printf_g(1.0 / 3.0) == "0.333333");
  CHECK(printf_g(1.0 / 3.0, 4) == "0.3333");
  CHECK(printf_g(12345678.0) == "1.23457e+07");
  CHECK(printf_text("%.0f", 1308.4) == "1308");
  CHECK(printf_text("%.4f", 0.57812) == "0.5781");
  CHECK(printf_text("%.0f", 1e70).size() == 71);  // longer than any fixed buffer
}

TEST_CASE("text: JSON values described for type errors") {
  using nlohmann::json;
  CHECK(json_value_description(json(nullptr)) == "null");
  CHECK(json_value_description(json(true)) == "boolean true");
  CHECK(json_value_description(json("abc")) == "string \"abc\"");
  CHECK(json_value_description(json(3)) == "number 3");
  CHECK(json_value_description(json::object()) == "an object");
  CHECK(json_value_description(json::array({1, 2})) == "an array");
  CHECK(json_value_description_with_length(json::array({1, 2})) == "an array of 2");
  CHECK(json_value_description_with_length(json(2.5)) == "number 2.5");
  CHECK(json_value_description(json(std::string(100, 'x'))) == "string \"" + std::string(56, 'x') + "...");
}

TEST_CASE("text: split keeps empty pieces") {
  CHECK(split("a::b", ':') == std::vector<std::string>{"a", "", "b"});
  CHECK(split("a:", ':') == std::vector<std::string>{"a", ""});
  CHECK(split("", ':') == std::vector<std::string>{""});
  CHECK(split("sphere:0.003", ':') == std::vector<std::string>{"sphere", "0.003"});
}

TEST_CASE("text: durations") {
  CHECK(duration_text(56.8) == "56.8 s");
  CHECK(duration_text(3 * 60 + 7) == "3 min 07 s");
  CHECK(duration_text(2 * 3600 + 5 * 60) == "2 h 05 min");
  CHECK(duration_text(-1.0) == "?");
  CHECK(compact_duration_text(41.6) == "42s");
  CHECK(compact_duration_text(4 * 60 + 5) == "4m05s");
  CHECK(compact_duration_text(2 * 3600 + 7 * 60 + 30) == "2h07m");
  CHECK(compact_duration_text(std::nan("")) == "?");
}
