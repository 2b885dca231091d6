#include "args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/errors.hpp"

namespace fluidbed::cli {

Args::Args(const ArgSpec& spec, const std::vector<std::string>& tokens) : command_(spec.command) {
  auto known = [&] {
    std::vector<std::string> all(spec.value_options.begin(), spec.value_options.end());
    all.insert(all.end(), spec.flag_options.begin(), spec.flag_options.end());
    return all;
  };
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if (t.size() > 2 && t.rfind("--", 0) == 0) {
      std::string name = t, value;
      bool inline_value = false;
      if (const auto eq = t.find('='); eq != std::string::npos) {
        name = t.substr(0, eq);
        value = t.substr(eq + 1);
        inline_value = true;
      }
      if (spec.value_options.count(name)) {
        if (!inline_value) {
          if (i + 1 >= tokens.size())
            throw InputError("fluidbed " + command_ + ": option " + name + " needs a value; usage: " + spec.usage);
          value = tokens[++i];
        }
        values_.emplace(name, value);
        ordered_.emplace_back(name, value);
      } else if (spec.flag_options.count(name) && !inline_value) {
        flags_.insert(name);
      } else {
        const auto all = known();
        const std::string guess = closest_match(name, all);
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
