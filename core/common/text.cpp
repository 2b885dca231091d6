// Text of numbers, durations and JSON values (common/text.hpp).
#include "common/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace fluidbed {

std::string shortest_text(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

std::string json_number_text(double v) { return nlohmann::json(v).dump(); }

std::string printf_g(double v, int significant_digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, v);
  return buffer;
}

std::string printf_text(const char* format, double v) {
  char buffer[64];
  const int n = std::snprintf(buffer, sizeof buffer, format, v);
  if (n < 0) return {};
  if (static_cast<std::size_t>(n) < sizeof buffer) return std::string(buffer, static_cast<std::size_t>(n));
  std::string text(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(text.data(), text.size(), format, v);
  text.resize(static_cast<std::size_t>(n));
  return text;
}

namespace {

std::string describe(const nlohmann::json& v, bool with_length) {
  std::string text = v.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return "boolean " + text;
    case nlohmann::json::value_t::string:
      return "string " + text;
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return with_length ? "an array of " + std::to_string(v.size()) : "an array";
    default:
      return "number " + text;
  }
}

}  // namespace

std::string json_value_description(const nlohmann::json& v) { return describe(v, false); }

std::string json_value_description_with_length(const nlohmann::json& v) { return describe(v, true); }

std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t\n\"'\\$`*?[]{}()<>|&;#~!") == std::string::npos) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<std::string> split(std::string_view text, char separator) {
  std::vector<std::string> out;
  std::string item;
  for (char c : text) {
    if (c == separator) {
      out.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  out.push_back(item);
  return out;
}

std::string duration_text(double s) {
  char buf[64];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s >= 3.6e8) return "more than 100000 h";  // a rate near zero; the int casts below would overflow
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return buf;
}

std::string compact_duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  char buf[32];
  const auto total = static_cast<long>(s + 0.5);
  if (total >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total % 3600) / 60);
  else if (total >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", total);
  return buf;
}

}  // namespace fluidbed
