#pragma once
// The model registry: one table per family (drag, lift, torque, voidage), filled by loading plugin
// libraries (the built-in models are plugins too, docs/design.md §2). Names are unique per family;
// an unknown name is answered with the valid names. Libraries are never unloaded.
//
// Loading (loader.cpp): dlopen(RTLD_NOW | RTLD_LOCAL), the single entry symbol, the ABI major/minor
// handshake, descriptor checks; a library's registrations are buffered and committed only when its
// entry succeeds, so a failed library leaves nothing behind. Every failure is one line naming the
// file; load_all collects them all.
//
// Use: `const ModelRegistry& r = plugin_registry();` (loads the default search path once), then
// `r.require(Family::drag, name, where)`, `r.resolve_params(...)`, `r.create(...)`, or the
// composition helpers of drag_model.hpp.
#include <fluidbed/plugin_abi.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.hpp"

namespace fluidbed {

enum class Family { drag, lift, torque, voidage };
std::string to_string(Family family);
std::optional<Family> family_from_string(std::string_view text);
const std::vector<std::string>& family_names();  //!< {"drag", "lift", "torque", "voidage"}

//! One parameter of a model's schema (copied from the plugin's fluidbed_param_desc).
struct ParamSchema {
  std::string name, type, units, doc;  //!< type: number, integer, boolean, string or object
  nlohmann::json default_value;
  double minimum = -HUGE_VAL, maximum = HUGE_VAL;  //!< inclusive; numbers and integers only
  std::vector<std::string> choices;                //!< strings; empty: free
  nlohmann::json to_json() const;  //!< {name, type, default, units, minimum, maximum, choices, doc}; open bounds null
};

//! Everything known about a registered model, plus the plugin file it came from.
struct ModelInfo {
  Family family;
  std::string name, version, summary, citation, validity;
  std::vector<ParamSchema> params;
  std::uint32_t needs = 0;  //!< fluidbed_needs bits
  std::string origin;       //!< path of the plugin library, as found on the search path
  const fluidbed_model_desc* desc = nullptr;

  bool needs_voidage_model() const noexcept { return (needs & FLUIDBED_NEEDS_VOIDAGE_MODEL) != 0; }
  const ParamSchema* param(const std::string& key) const;
  //! {family, name, origin, version, summary, citation, validity, needs, parameters}. The registry's
  //! describe() also fills the valid voidage models into the "voidage" parameter's choices.
  nlohmann::json to_json() const;
  //! "drag model 'gidaspow'".
  std::string label() const;
};

//! A created model (RAII over the plugin's instance). Keeps its ModelInfo alive, so it may outlive
//! the registry that created it; the library itself stays loaded until the process exits.
class ModelInstance {
 public:
  ModelInstance(std::shared_ptr<const ModelInfo> info, void* handle) : info_(std::move(info)), handle_(handle) {}
  ~ModelInstance();
  ModelInstance(const ModelInstance&) = delete;
  ModelInstance& operator=(const ModelInstance&) = delete;

  const ModelInfo& info() const noexcept { return *info_; }
  //! Evaluates one batch; the plugin adds to result.outside_validity, and so does the instance's
  //! running total. Throws RunError "<family> model '<name>' (<origin>): <plugin message>" on failure.
  //! Safe to call from several threads at once on disjoint batches (the ABI requires it).
  void evaluate(const fluidbed_batch& batch, fluidbed_result& result) const;
  //! Particles evaluated outside the model's fitted range, over every evaluate() so far.
  std::uint64_t outside_validity() const noexcept { return outside_validity_.load(std::memory_order_relaxed); }
  //! Particles evaluated so far.
  std::uint64_t evaluated() const noexcept { return evaluated_.load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<const ModelInfo> info_;
  void* handle_;
  mutable std::atomic<std::uint64_t> outside_validity_{0};
  mutable std::atomic<std::uint64_t> evaluated_{0};
};

//! Where a parameter error is reported: the location prefix for a key ("" = the params object itself),
//! e.g. "case.json: /hydrodynamics/drag/params/reynolds".
using ParamLocator = std::function<std::string(const std::string& key)>;

class ModelRegistry {
 public:
  ModelRegistry();
  ~ModelRegistry();
  ModelRegistry(const ModelRegistry&) = delete;
  ModelRegistry& operator=(const ModelRegistry&) = delete;

  //! The plugin search path, in order: FLUIDBED_PLUGIN_PATH (':'-separated folders or files), then
  //! the build tree's plugin folder (only when this executable lives in the build tree), then the
  //! install folder (next to the executable: <prefix>/bin/.. /lib/fluidbed/plugins). Folders of
  //! the last two that do not exist are left out; FLUIDBED_PLUGIN_PATH entries are kept as given,
  //! so that a mistyped entry is reported. FLUIDBED_PLUGIN_PATH_ONLY=1 leaves out the last two.
  static std::vector<std::filesystem::path> default_search_path();

  //! Loads every plugin library in `search_path` (folders: every *.so inside, sorted by name; files:
  //! that file). A library whose file name was already loaded from an earlier entry is skipped
  //! (first found wins). Never throws: failures are collected, one line each, and returned (also
  //! appended to load_failures()).
  std::vector<std::string> load_all(const std::vector<std::filesystem::path>& search_path);
  //! Loads one library; throws InputError with the exact reason (missing file, dlopen error,
  //! missing entry symbol, ABI major mismatch naming both versions, a bad descriptor, duplicate
  //! name naming both files, registered nothing). Loading the same file twice is a no-op.
  void load_library(const std::filesystem::path& file);
  const std::vector<std::string>& load_failures() const noexcept { return failures_; }
  //! The libraries loaded so far, in load order.
  std::vector<std::string> libraries() const;

  const ModelInfo* find(Family family, const std::string& name) const;
  std::vector<std::string> names(Family family) const;  //!< sorted
  std::vector<const ModelInfo*> models() const;         //!< all, sorted by family then name

  //! The model, or an InputError "<where>: unknown <family> model '<name>' (did you mean ..?); valid: ...".
  const ModelInfo& require(Family family, const std::string& name, const std::string& where) const;

  //! The model as JSON (ModelInfo::to_json, with the registered voidage models as the choices of a
  //! "voidage" parameter of a drag model that needs one).
  nlohmann::json describe(const ModelInfo& model) const;

  //! Checks `params` (an object, or null for none) against the schema and returns it with defaults
  //! filled. Unknown keys (did-you-mean), wrong types, out-of-range numbers and invalid choices are
  //! added to `errors`, located by `where` + "/" + key (where is a JSON pointer prefix such as
  //! "case.json: /hydrodynamics/drag/params"). The "voidage" parameter of a drag model that needs a
  //! voidage model must name a registered voidage model.
  nlohmann::json resolve_params(const ModelInfo& model, const nlohmann::json& params, const std::string& where,
                                ErrorList& errors) const;
  //! The same, with a locator that gives the location of each key (e.g. the file that set it).
  nlohmann::json resolve_params(const ModelInfo& model, const nlohmann::json& params, const ParamLocator& locate,
                                ErrorList& errors) const;

  //! Creates an instance for a shape from resolved parameters; throws InputError
  //! "<where>: <family> model '<name>' refused: <plugin message>" (where may be empty).
  std::unique_ptr<ModelInstance> create(const ModelInfo& model, const nlohmann::json& resolved_params,
                                        const fluidbed_shape& shape, const std::string& where = "") const;

 private:
  friend struct LoadSession;
  struct Library;
  void add_model(std::shared_ptr<ModelInfo> model);
  std::vector<std::unique_ptr<Library>> libraries_;
  std::vector<std::shared_ptr<ModelInfo>> models_;
  std::vector<std::string> failures_;
};

//! The process-wide registry, loaded once from ModelRegistry::default_search_path(). Throws
//! InputError with every load failure (one line each) when any library failed to load, on every
//! call, so that no command runs with a broken plugin set.
const ModelRegistry& plugin_registry();

//! Parses a command-line or --set value: JSON when it parses as JSON (numbers, true, null,
//! objects, arrays, quoted strings), otherwise the text itself as a string.
nlohmann::json parse_value_text(const std::string& text);

}  // namespace fluidbed
