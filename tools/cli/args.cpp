#include "args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/errors.hpp"

namespace fluidbed::cli {

std::string ArgSpec::help() const {
  std::string text;
  std::size_t start = 0;
  const std::string sep = " | fluidbed ";
  for (bool first = true;; first = false) {  // one line per form of the synopsis
    const std::size_t bar = usage.find(sep, start);
    text += (first ? "usage: " : "       ") + usage.substr(start, bar == std::string::npos ? bar : bar - start) + "\n";
    if (bar == std::string::npos) break;
    start = bar + 3;
  }
  if (!description.empty()) text += "\n" + description + "\n";
  if (!positionals.empty()) text += "\narguments:\n" + positionals;
  text += "\noptions:\n";
  std::vector<std::pair<std::string, std::string>> lines;
  for (const auto& o : options) lines.emplace_back(o.name + (o.value.empty() ? "" : " " + o.value), o.help);
  lines.emplace_back("-h, --help", "print this help and exit");
  std::size_t width = 0;
  for (const auto& [left, right] : lines) width = std::max(width, left.size());
  for (const auto& [left, right] : lines)
    text += "  " + left + std::string(width + 2 - left.size(), ' ') + right + "\n";
  if (!example.empty()) text += "\nexample:\n  " + example + "\n";
  if (!exit_status.empty()) text += "\nexit status: " + exit_status + "\n";
  return text;
}

Args::Args(const ArgSpec& spec, const std::vector<std::string>& tokens) : command_(spec.command) {
  auto find = [&](const std::string& name) -> const OptionSpec* {
    for (const auto& o : spec.options)
      if (o.name == name) return &o;
    return nullptr;
  };
  auto known = [&] {  // sorted, as the messages list them
    std::vector<std::string> all;
    for (const auto& o : spec.options) all.push_back(o.name);
    std::sort(all.begin(), all.end());
    return all;
  };
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if (t == "--help" || t == "-h") throw HelpRequested{spec.help()};
    if (t.size() > 2 && t.rfind("--", 0) == 0) {
      std::string name = t, value;
      bool inline_value = false;
      if (const auto eq = t.find('='); eq != std::string::npos) {
        name = t.substr(0, eq);
        value = t.substr(eq + 1);
        inline_value = true;
      }
      const OptionSpec* option = find(name);
      if (option && !option->value.empty()) {
        if (!inline_value) {
          if (i + 1 >= tokens.size())
            throw InputError("fluidbed " + command_ + ": option " + name + " needs a value; usage: " + spec.usage);
          value = tokens[++i];
        }
        values_.emplace(name, value);
        ordered_.emplace_back(name, value);
      } else if (option && !inline_value) {
        flags_.insert(name);
      } else {
        const auto all = known();
        std::vector<std::string> candidates = all;
        candidates.push_back("--help");
        const std::string guess = closest_match(name, candidates);
        throw InputError("fluidbed " + command_ + ": unknown option '" + name + "'" +
                         (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                         "; valid options: " + (all.empty() ? std::string("none") : join(all)));
      }
    } else {
      positional_.push_back(t);
    }
  }
  if (positional_.size() < spec.min_positional || positional_.size() > spec.max_positional)
    throw InputError("fluidbed " + command_ + ": expected " +
                     (spec.min_positional == spec.max_positional
                          ? std::to_string(spec.min_positional)
                          : std::to_string(spec.min_positional) + " to " + std::to_string(spec.max_positional)) +
                     " positional argument(s), got " + std::to_string(positional_.size()) + "; usage: " + spec.usage);
}

std::optional<std::string> Args::value(const std::string& name) const {
  std::optional<std::string> last;
  for (const auto& [k, v] : ordered_)
    if (k == name) last = v;
  return last;
}

std::vector<std::string> Args::values(const std::string& name) const {
  std::vector<std::string> out;
  for (const auto& [k, v] : ordered_)
    if (k == name) out.push_back(v);
  return out;
}

std::string Args::required(const std::string& name) const {
  auto v = value(name);
  if (!v) throw InputError("fluidbed " + command_ + ": option " + name + " is required");
  return *v;
}

double parse_number(const std::string& text, const std::string& where) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    throw InputError(where + ": expected a number, got '" + text + "'");
  return v;
}

Vec3 parse_vec3(const std::string& text, const std::string& where) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) parts.push_back(item);
  if (parts.size() != 3 || text.back() == ',')
    throw InputError(where + ": expected three comma-separated numbers X,Y,Z, got '" + text + "'");
  return {parse_number(parts[0], where), parse_number(parts[1], where), parse_number(parts[2], where)};
}

double Args::number(const std::string& name) const {
  return parse_number(required(name), "fluidbed " + command_ + " " + name);
}

std::optional<double> Args::number_or(const std::string& name) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  return parse_number(*v, "fluidbed " + command_ + " " + name);
}

long Args::integer(const std::string& name, long fallback) const {
  auto v = value(name);
  if (!v) return fallback;
  const double d = parse_number(*v, "fluidbed " + command_ + " " + name);
  if (d != std::floor(d) || std::fabs(d) > 9.0e15)
    throw InputError("fluidbed " + command_ + " " + name + ": expected an integer, got '" + *v + "'");
  return static_cast<long>(d);
}

Vec3 Args::vec3(const std::string& name) const {
  return parse_vec3(required(name), "fluidbed " + command_ + " " + name);
}

}  // namespace fluidbed::cli
