#pragma once
// Case files (docs/design.md §3): loading, `extends` chains (RFC 7386 merge patches), --set overrides,
// and validation against the one schema (core/case/schema.json, embedded at build time), which
// also fills the defaults and generates the key reference (docs/case-reference.md).
//
//   const Case c = load_case("cases/mema2020/ar1.json", {"/fluid/inlet/u_over_umf=2.3"}, &plugin_registry());
//   double end = c.number("/time/end");
//   std::filesystem::path bed = c.path_of("/particles/initial/file");   // relative to the file that set it
//
// Every error is one line "<file>: <JSON pointer>: <what>; <valid choices or hint>", and all of them
// are reported together in one InputError.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "common/vec3.hpp"

namespace fluidbed {

class ModelRegistry;

//! A loaded, merged and validated case: the JSON with every default filled (and the parameters of
//! the hydrodynamic models completed from their schemas), plus where each value came from.
class Case {
 public:
  Case() = default;
  Case(nlohmann::json merged, std::filesystem::path file, std::map<std::string, std::string> provenance,
       std::vector<std::filesystem::path> sources);

  const nlohmann::json& json() const noexcept { return json_; }
  //! The case file that was loaded (as given).
  const std::filesystem::path& file() const noexcept { return file_; }
  //! The files of the extends chain, the loaded file first, then its base, and so on.
  const std::vector<std::filesystem::path>& sources() const noexcept { return sources_; }

  bool has(const std::string& pointer) const;  //!< present and not null
  //! The value at a JSON pointer; InputError "<file>: <pointer>: missing" if absent.
  const nlohmann::json& at(const std::string& pointer) const;
  double number(const std::string& pointer) const;
  std::int64_t integer(const std::string& pointer) const;
  bool flag(const std::string& pointer) const;
  std::string string(const std::string& pointer) const;
  Vec3 vec3(const std::string& pointer) const;

  //! Where the value at `pointer` was set: a case file, "--set", or "default".
  std::string source_of(const std::string& pointer) const;
  //! A path-valued key resolved against the folder of the file that set it (the working directory
  //! for --set), lexically normalised; absolute paths are returned as they are.
  std::filesystem::path path_of(const std::string& pointer) const;
  //! "<file>: <pointer>", the location prefix for messages about a key.
  std::string where(const std::string& pointer) const;

 private:
  nlohmann::json json_;
  std::filesystem::path file_;
  std::map<std::string, std::string> provenance_;  //!< JSON pointer -> source
  std::vector<std::filesystem::path> sources_;
};

//! Loads a case: reads `file` and its extends chain, applies the overlays (--overlay: JSON merge
//! patches from files, RFC 7386, in order; paths in them are relative to the overlay file), then
//! the --set overrides ("/json/pointer=value", value parsed as JSON when it parses, else taken as a
//! string), validates against the schema and fills defaults. With a registry, /hydrodynamics/*
//! model names and parameters are checked against the plugins' schemas and each model is created
//! once for the case's particle shape (so a model that refuses the shape is reported here); without
//! one, only their structure is checked. Throws InputError with every problem.
Case load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
               const ModelRegistry* registry = nullptr, const std::vector<std::filesystem::path>& overlays = {});

//! /particles/initial/file resolved (Case::path_of) with `{seed}` replaced by /seed: the bed file
//! of the case, one per seed when the name holds the placeholder.
std::filesystem::path bed_file(const Case& c);

//! A case given as JSON rather than a file (tests, benchmarks, generated variants): validated,
//! defaults filled and models checked exactly as load_case does; `name` stands for the file in
//! messages and resolves relative paths. No `extends`: the document is the whole case.
Case case_from_json(nlohmann::json document, const std::filesystem::path& name = "case.json",
                    const ModelRegistry* registry = nullptr);

//! The schema (core/case/schema.json), keys in file order.
const nlohmann::ordered_json& case_schema();

//! The key reference in Markdown, generated from the schema (docs/case-reference.md).
std::string case_reference_markdown();

//! Parses JSON text; a syntax error becomes InputError "<name>: line N, column M: <what>". Duplicate
//! object keys are errors too ("<name>: <pointer>: duplicate key 'k'").
nlohmann::json parse_json_text(const std::string& text, const std::string& name);

//! A stored merged case (a results folder's case.json) completed with the defaults of keys that a
//! later schema added (e.g. /contact/max_overlap), so that a run started by an earlier build
//! resumes; returns the pointers filled. A key whose absence meant another behaviour than its
//! default takes the schema's `absent_in_older_runs` value (/domain/top: "open"). Absent objects
//! stay absent (a DEM-only case gets no fluid).
std::vector<std::string> add_defaults_of_new_keys(nlohmann::json& merged);

//! RFC 7386 merge patch of `patch` onto `target` (null in the patch removes the key).
void merge_patch(nlohmann::json& target, const nlohmann::json& patch);

//! Splits a --set argument "/a/b=value" into pointer and parsed value; InputError if malformed.
std::pair<nlohmann::json::json_pointer, nlohmann::json> parse_override(const std::string& text);

}  // namespace fluidbed
