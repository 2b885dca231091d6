#pragma once
// Command-line arguments of one subcommand. Options are "--name value" or "--name=value"; the
// value of an option that takes one is the next token even when it starts with '-', so vector
// arguments take negative numbers ("--slip -1e-3,0,2.5"). Unknown options are InputErrors with a
// did-you-mean and the valid options.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/vec3.hpp"

namespace fluidbed::cli {

struct ArgSpec {
  std::string command;                  //!< "closure eval", for messages
  std::set<std::string> value_options;  //!< e.g. {"--out", "--set", "--threads"}
  std::set<std::string> flag_options;   //!< e.g. {"--json"}
  std::size_t min_positional = 0;
  std::size_t max_positional = 0;
  std::string usage;  //!< one line, shown with usage errors
};

class Args {
 public:
  //! Parses tokens (after the subcommand words). Throws InputError on unknown options, missing values,
  //! or the wrong number of positional arguments.
  Args(const ArgSpec& spec, const std::vector<std::string>& tokens);

  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  //! Last value of an option, if given.
  std::optional<std::string> value(const std::string& name) const;
  //! Every value of a repeatable option, in order.
  std::vector<std::string> values(const std::string& name) const;
  //! The option's value, or an InputError saying that it is required.
  std::string required(const std::string& name) const;

  // Typed readers; each throws InputError naming the option and what was expected.
  double number(const std::string& name) const;
  std::optional<double> number_or(const std::string& name) const;
  long integer(const std::string& name, long fallback) const;
  Vec3 vec3(const std::string& name) const;

 private:
  std::string command_;
  std::vector<std::string> positional_;
  std::set<std::string> flags_;
  std::multimap<std::string, std::string> values_;
  std::vector<std::pair<std::string, std::string>> ordered_;
};

//! Parses a double, throwing InputError("<where>: expected a number, got '<text>'").
double parse_number(const std::string& text, const std::string& where);
//! Parses "x,y,z".
Vec3 parse_vec3(const std::string& text, const std::string& where);

}  // namespace fluidbed::cli
