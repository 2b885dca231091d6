#pragma once
// Text of numbers, durations and JSON values for messages, logs, tables and files: one function
// per format, shared by the modules. Each output keeps the exact text the modules wrote before
// (tests compare the strings).
#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace fluidbed {

//! The shortest text that reads back to the same double (std::to_chars): "0.05", "1e-05", "2",
//! "1e+10", "inf", "nan". Used where an input value is repeated in a message.
std::string shortest_text(double v);

//! The text nlohmann::json writes for a double: the shortest round trip, but with ".0" on whole
//! numbers ("2.0"), fixed notation up to 1e15 and "null" for inf and NaN (files that JSON readers and
//! XDMF readers parse alike).
std::string json_number_text(double v);

//! printf's "%.*g" with `significant_digits` (6, printf's "%g", by default): "0.05", "1e-05", "2".
std::string printf_g(double v, int significant_digits = 6);

//! printf of one double with the caller's format ("%.4f", "%.0f", "%.3g"), of any length.
std::string printf_text(const char* format, double v);

//! What a JSON value is, for type errors: "null", "boolean true", "string \"abc\"", "number 3",
//! "an object", "an array" (the value's text cut to 60 characters).
std::string json_value_description(const nlohmann::json& v);

//! The same, with the length of an array: "an array of 2".
std::string json_value_description_with_length(const nlohmann::json& v);

//! `text` cut at every `separator`; empty pieces are kept ("a::b" -> a, "", b; "" -> one empty piece).
std::vector<std::string> split(std::string_view text, char separator);

//! `s` as one word for a POSIX shell: unchanged when it holds nothing the shell would expand or
//! split, else in single quotes (for logged command lines and generated batch scripts).
std::string shell_quoted(const std::string& s);

//! A wall time for people: "12.3 s", "4 min 05 s", "2 h 07 min"; "?" if not finite or negative,
//! "more than 100000 h" beyond.
std::string duration_text(double seconds);

//! A wall time in whole seconds, compact, for progress lines: "42s", "4m05s", "2h07m"; "?" if not finite.
std::string compact_duration_text(double seconds);

}  // namespace fluidbed
