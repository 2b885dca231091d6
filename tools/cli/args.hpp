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

//! One option of a subcommand: what the parser accepts and the line the help prints.
struct OptionSpec {
  std::string name;   //!< "--out"
  std::string value;  //!< what it takes, "DIR"; empty for a flag
  std::string help;   //!< one line
};

//! A subcommand's arguments and its help, in one place: the parser accepts exactly the options the
//! help lists. `--help` and `-h` are accepted by every subcommand (Args throws HelpRequested).
struct ArgSpec {
  std::string command;  //!< "closure eval", for messages
  std::vector<OptionSpec> options;
  std::size_t min_positional = 0;
  std::size_t max_positional = 0;
  std::string usage;        //!< the synopsis: one line, or lines separated by " | " forms; shown with usage errors
  std::string description;  //!< what it does, a line or two (help only)
  std::string positionals;  //!< the positional arguments, "CASE.json   the case file" lines (help only)
  std::string example;      //!< one command line (help only)
  std::string exit_status = "0 success, 1 a failure while running, 2 bad input";

  //! The help text: usage, description, arguments, options (one line each), example, exit status.
  std::string help() const;
};

//! Thrown by Args for --help or -h: main() prints `text` on stdout and exits 0.
struct HelpRequested {
  std::string text;
};

class Args {
 public:
  //! Parses tokens (after the subcommand words). Throws InputError on unknown options, missing values,
  //! or the wrong number of positional arguments; HelpRequested for --help or -h.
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
