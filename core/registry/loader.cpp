// The plugin loader: discovery, dlopen, the ABI handshake, descriptor checks, buffered registration.
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <mutex>
#include <set>
#include <system_error>

#include "common/build_info.hpp"
#include "common/text.hpp"
#include "registry/registry.hpp"

#ifndef FLUIDBED_PLUGIN_INSTALL_REL
#define FLUIDBED_PLUGIN_INSTALL_REL "lib/fluidbed/plugins"
#endif

namespace fluidbed {

namespace fs = std::filesystem;

struct ModelRegistry::Library {
  std::string path;       //!< as found on the search path
  std::string file_name;  //!< its last component: the same name is loaded once
  fs::path canonical;
  void* handle = nullptr;  //!< never dlclose'd
};

namespace {

// The size of the version-1.0 model descriptor: a plugin's struct_size must cover it.
constexpr std::size_t kModelDescSize10 =
    offsetof(fluidbed_model_desc, evaluate) + sizeof(fluidbed_model_desc::evaluate);

bool is_snake_case(const char* text) {
  if (!text || !*text) return false;
  if (!std::islower(static_cast<unsigned char>(text[0]))) return false;
  for (const char* c = text; *c; ++c)
    if (!(std::islower(static_cast<unsigned char>(*c)) || std::isdigit(static_cast<unsigned char>(*c)) || *c == '_'))
      return false;
  return true;
}

std::string text_or_empty(const char* s) { return s ? std::string(s) : std::string(); }

//! Converts one parameter descriptor, or returns the reason it is malformed.
std::string read_param(const fluidbed_param_desc& d, ParamSchema& p) {
  if (!is_snake_case(d.name)) return "parameter name '" + text_or_empty(d.name) + "' is not snake_case";
  p.name = d.name;
  p.type = text_or_empty(d.type);
  static const std::vector<std::string> types{"number", "integer", "boolean", "string", "object"};
  if (std::find(types.begin(), types.end(), p.type) == types.end())
    return "parameter '" + p.name + "' has type '" + p.type + "'; valid: " + join(types);
  p.units = text_or_empty(d.units);
  p.doc = text_or_empty(d.doc);
  p.minimum = d.minimum;
  p.maximum = d.maximum;
  if (p.type == "number" || p.type == "integer") {
    if (std::isnan(p.minimum) || std::isnan(p.maximum) || p.minimum > p.maximum)
      return "parameter '" + p.name + "' has an empty or NaN range";
  } else {
    p.minimum = -HUGE_VAL;
    p.maximum = HUGE_VAL;
  }
  if (d.choices) {
    for (auto& c : split(d.choices, '|'))
      if (!c.empty()) p.choices.push_back(c);
  }
  const std::string dflt = text_or_empty(d.default_json);
  p.default_value = nlohmann::json::parse(dflt, nullptr, false);
  if (dflt.empty() || p.default_value.is_discarded())
    return "parameter '" + p.name + "' has a default that is not JSON: '" + dflt + "'";
  const nlohmann::json& v = p.default_value;
  bool type_ok = false;
  if (p.type == "number") type_ok = v.is_number();
  if (p.type == "integer")
    type_ok = v.is_number_integer() || (v.is_number() && v.get<double>() == std::floor(v.get<double>()));
  if (p.type == "boolean") type_ok = v.is_boolean();
  if (p.type == "string") type_ok = v.is_string();
  if (p.type == "object") type_ok = v.is_object();
  if (!type_ok) return "parameter '" + p.name + "' has default " + dflt + ", which is not of its type " + p.type;
  if ((p.type == "number" || p.type == "integer") && (v.get<double>() < p.minimum || v.get<double>() > p.maximum))
    return "parameter '" + p.name + "' has default " + dflt + " outside its own range";
  if (p.type == "string" && !p.choices.empty() &&
      std::find(p.choices.begin(), p.choices.end(), v.get<std::string>()) == p.choices.end())
    return "parameter '" + p.name + "' has default " + dflt + ", which is not one of its choices " + join(p.choices);
  return {};
}

//! Converts a model descriptor, or returns the reason it is malformed.
std::string read_model(const fluidbed_model_desc* d, ModelInfo& m) {
  if (!d) return "registered a null model descriptor";
  if (d->struct_size < kModelDescSize10)
    return "model descriptor has struct_size " + std::to_string(d->struct_size) + ", smaller than the " +
           std::to_string(kModelDescSize10) + " bytes of ABI 1.0";
  const auto family = family_from_string(text_or_empty(d->family));
  const std::string name = text_or_empty(d->name);
  const std::string label = "model '" + name + "'";
  if (!family) return label + " has family '" + text_or_empty(d->family) + "'; valid: " + join(family_names());
  if (!is_snake_case(d->name)) return label + ": the name must be snake_case (a-z, 0-9, _), starting with a letter";
  if (!d->create || !d->destroy || !d->evaluate) return label + ": create, destroy and evaluate must all be set";
  if (d->param_count > 0 && !d->params)
    return label + ": param_count is " + std::to_string(d->param_count) + " but params is null";
  m.family = *family;
  m.name = name;
  m.version = text_or_empty(d->version);
  m.summary = text_or_empty(d->summary);
  m.citation = text_or_empty(d->citation);
  m.validity = text_or_empty(d->validity);
  m.needs = d->needs;
  m.desc = d;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < d->param_count; ++i) {
    ParamSchema p;
    if (std::string why = read_param(d->params[i], p); !why.empty()) return label + ": " + why;
    if (!seen.insert(p.name).second) return label + ": parameter '" + p.name + "' is declared twice";
    m.params.push_back(std::move(p));
  }
  if (m.needs_voidage_model()) {
    if (m.family != Family::drag) return label + ": only drag models may declare FLUIDBED_NEEDS_VOIDAGE_MODEL";
    const ParamSchema* v = m.param("voidage");
    if (!v || v->type != "string")
      return label + ": declares FLUIDBED_NEEDS_VOIDAGE_MODEL but has no string parameter 'voidage'";
  }
  return {};
}

fs::path self_executable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

bool is_inside(const fs::path& file, const fs::path& folder) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(file, ec);
  const fs::path d = fs::weakly_canonical(folder, ec);
  if (ec || d.empty()) return false;
  auto fi = f.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++fi) {
    if (di->empty()) continue;  // trailing separator
    if (fi == f.end() || *fi != *di) return false;
  }
  return true;
}

}  // namespace

// Registrations of one library, buffered while its entry runs. The host table handed to the plugin
// and its context live forever (the SDK keeps the host pointer for logging from create/evaluate,
// and the library is never unloaded), so they are allocated once per load and never freed.
struct LoadSession {
  ModelRegistry* registry = nullptr;
  std::string origin;
  std::vector<std::shared_ptr<ModelInfo>> pending;
  std::vector<std::string> errors;
};

namespace {

struct HostContext {
  std::string origin;              //!< the plugin file, for log lines
  std::string short_name;          //!< its file name
  LoadSession* session = nullptr;  //!< only while fluidbed_plugin_entry runs
  std::mutex mutex;
};

void host_log(void* context, int level, const char* message) {
  auto* ctx = static_cast<HostContext*>(context);
  const std::string who = ctx ? ctx->short_name : std::string("plugin");
  const std::string text = message ? message : "";
  switch (level) {
    case FLUIDBED_LOG_DEBUG:
      spdlog::debug("{}: {}", who, text);
      break;
    case FLUIDBED_LOG_WARN:
      spdlog::warn("{}: {}", who, text);
      break;
    case FLUIDBED_LOG_ERROR:
      spdlog::error("{}: {}", who, text);
      break;
    default:
      spdlog::info("{}: {}", who, text);
      break;
  }
}

int host_register(void* context, const fluidbed_model_desc* desc) {
  auto* ctx = static_cast<HostContext*>(context);
  if (!ctx) return FLUIDBED_ERROR;
  std::lock_guard lock(ctx->mutex);
  LoadSession* s = ctx->session;
  if (!s) {
    spdlog::error("{}: register_model called outside fluidbed_plugin_entry; ignored", ctx->short_name);
    return FLUIDBED_ERROR;
  }
  auto model = std::make_shared<ModelInfo>();
  if (std::string why = read_model(desc, *model); !why.empty()) {
    s->errors.push_back(s->origin + ": " + why);
    return FLUIDBED_ERROR;
  }
  model->origin = s->origin;
  for (const auto& p : s->pending) {
    if (p->family == model->family && p->name == model->name) {
      s->errors.push_back(s->origin + ": " + model->label() + " is registered twice by this library");
      return FLUIDBED_ERROR;
    }
  }
  if (const ModelInfo* existing = s->registry->find(model->family, model->name)) {
    s->errors.push_back(s->origin + ": " + model->label() + " is already registered by " + existing->origin);
    return FLUIDBED_ERROR;
  }
  s->pending.push_back(std::move(model));
  return FLUIDBED_OK;
}

std::string version_text(std::uint32_t major, std::uint32_t minor) {
  return std::to_string(major) + "." + std::to_string(minor);
}

}  // namespace

ModelRegistry::ModelRegistry() = default;
ModelRegistry::~ModelRegistry() = default;

std::vector<std::string> ModelRegistry::libraries() const {
  std::vector<std::string> out;
  for (const auto& l : libraries_) out.push_back(l->path);
  return out;
}

std::vector<fs::path> ModelRegistry::default_search_path() {
  std::vector<fs::path> out;
  if (const char* env = std::getenv("FLUIDBED_PLUGIN_PATH")) {
    for (const auto& entry : split(env, ':'))
      if (!entry.empty()) out.emplace_back(entry);
  }
  // FLUIDBED_PLUGIN_PATH_ONLY=1: nothing but FLUIDBED_PLUGIN_PATH (tests, controlled environments).
  if (const char* only = std::getenv("FLUIDBED_PLUGIN_PATH_ONLY"); only && std::string(only) == "1") return out;
  const fs::path exe = self_executable();
  const fs::path build_plugins = build_info::build_plugin_dir;
  const bool in_build_tree = !exe.empty() && is_inside(exe, build_plugins.parent_path());
  std::error_code ec;
  if (in_build_tree && fs::is_directory(build_plugins, ec)) out.push_back(build_plugins);
  // The install folder: relative to the executable (a relocated install works), else as configured.
  fs::path install = in_build_tree || exe.empty() ? fs::path(build_info::install_plugin_dir)
                                                  : exe.parent_path().parent_path() / FLUIDBED_PLUGIN_INSTALL_REL;
  install = install.lexically_normal();
  if (fs::is_directory(install, ec) && std::find(out.begin(), out.end(), install) == out.end()) out.push_back(install);
  return out;
}

std::vector<std::string> ModelRegistry::load_all(const std::vector<fs::path>& search_path) {
  std::vector<std::string> failures;
  auto try_load = [&](const fs::path& file) {
    const std::string name = file.filename().string();
    for (const auto& l : libraries_) {
      if (l->file_name == name) {
        if (fs::path(l->path) != file)
          spdlog::debug("plugin {}: skipped, already loaded from {}", file.string(), l->path);
        return;
      }
    }
    try {
      load_library(file);
    } catch (const InputError& e) {
      failures.insert(failures.end(), e.lines().begin(), e.lines().end());
    }
  };
  for (const auto& entry : search_path) {
    std::error_code ec;
    if (fs::is_directory(entry, ec)) {
      std::vector<fs::path> files;
      for (const auto& f : fs::directory_iterator(entry, ec))
        if (f.path().extension() == ".so" && !fs::is_directory(f.path(), ec)) files.push_back(f.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) try_load(f);
    } else if (fs::exists(entry, ec)) {
      try_load(entry);
    } else {
      failures.push_back(entry.string() + ": plugin search path entry does not exist");
    }
  }
  failures_.insert(failures_.end(), failures.begin(), failures.end());
  return failures;
}

namespace {

// A damaged library can crash the dynamic loader itself (SIGBUS on a truncated file, an ld.so
// assertion on corrupted relocations), which no error return reports: each library is loaded in
// a child process first, and one that kills the child is refused with what the loader said. A
// child that does not finish within 10 s (a loader lock held at the fork) is killed and the
// library loaded directly, as before the probe.
std::optional<std::string> loader_crash(const fs::path& lib) {
  int err_pipe[2];
  if (pipe(err_pipe) != 0) return std::nullopt;
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(err_pipe[0]);
    close(err_pipe[1]);
    return std::nullopt;
  }
  if (pid == 0) {
    close(err_pipe[0]);
    dup2(err_pipe[1], 2);
    void* handle = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    _exit(handle ? 0 : 1);
  }
  close(err_pipe[1]);
  fcntl(err_pipe[0], F_SETFL, O_NONBLOCK);
  std::string said;
  int status = 0;
  bool done = false;
  for (int i = 0; i < 1000 && !done; ++i) {  // 10 s in 10 ms steps
    char buf[512];
    for (ssize_t n; (n = read(err_pipe[0], buf, sizeof buf)) > 0;) said.append(buf, static_cast<std::size_t>(n));
    const pid_t r = waitpid(pid, &status, WNOHANG);
    done = r == pid || (r < 0 && errno != EINTR);
    if (!done) usleep(10000);
  }
  if (!done) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    close(err_pipe[0]);
    return std::nullopt;
  }
  char buf[512];
  for (ssize_t n; (n = read(err_pipe[0], buf, sizeof buf)) > 0;) said.append(buf, static_cast<std::size_t>(n));
  close(err_pipe[0]);
  const std::string first = said.substr(0, said.find('\n'));
  if (WIFSIGNALED(status))
    return "the dynamic loader crashed on it (" + std::string(strsignal(WTERMSIG(status))) +
           "): the file is damaged or truncated" + (first.empty() ? "" : " (" + first + ")");
  if (WIFEXITED(status) && WEXITSTATUS(status) > 1)
    return "the dynamic loader gave up on it" + (first.empty() ? std::string() : ": " + first) +
           "; the file is damaged";
  return std::nullopt;
}

}  // namespace

void ModelRegistry::load_library(const fs::path& file) {
  const std::string where = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(where + ": cannot load plugin: no such file");
  const fs::path canonical = fs::canonical(file, ec);
  for (const auto& l : libraries_)
    if (l->canonical == canonical) return;  // already loaded

  // Serialise loads: dlerror() is per thread, but plugin entries and the SDK's host slot are not.
  static std::mutex load_mutex;
  std::lock_guard lock(load_mutex);

  if (const auto crash = loader_crash(canonical)) throw InputError(where + ": cannot load plugin: " + *crash);
  dlerror();
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw InputError(where + ": cannot load plugin: " + (why ? std::string(why) : std::string("dlopen failed")));
  }
  dlerror();
  void* symbol = dlsym(handle, FLUIDBED_PLUGIN_ENTRY_SYMBOL);
  if (!symbol) {
    dlerror();
    throw InputError(where + ": not a fluidbed plugin: it does not export '" FLUIDBED_PLUGIN_ENTRY_SYMBOL "'");
  }
  auto entry = reinterpret_cast<fluidbed_plugin_entry_fn>(symbol);

  auto* context = new HostContext;  // never freed: the plugin may keep the host table (see LoadSession)
  context->origin = where;
  context->short_name = file.filename().string();
  auto* host = new fluidbed_host{FLUIDBED_ABI_MAJOR, FLUIDBED_ABI_MINOR, sizeof(fluidbed_host), context,
                                 &host_log,          &host_register};

  LoadSession session;
  session.registry = this;
  session.origin = where;
  context->session = &session;
  std::uint32_t plugin_major = 0, plugin_minor = 0;
  const int status = entry(host, &plugin_major, &plugin_minor);
  {
    std::lock_guard ctx_lock(context->mutex);
    context->session = nullptr;
  }

  if (plugin_major != FLUIDBED_ABI_MAJOR)
    throw InputError(where + ": plugin built for fluidbed plugin ABI " + version_text(plugin_major, plugin_minor) +
                     ", but this fluidbed " + build_info::version + " has ABI " +
                     version_text(FLUIDBED_ABI_MAJOR, FLUIDBED_ABI_MINOR) + "; rebuild the plugin against it");
  if (!session.errors.empty()) throw InputError(session.errors);
  if (status != FLUIDBED_OK)
    throw InputError(where + ": fluidbed_plugin_entry failed with status " + std::to_string(status));
  if (session.pending.empty()) throw InputError(where + ": the plugin registered no models");
  if (plugin_minor > FLUIDBED_ABI_MINOR)
    spdlog::debug("plugin {}: built for ABI {}, newer than the host's {}; fields it added are ignored", where,
                  version_text(plugin_major, plugin_minor), version_text(FLUIDBED_ABI_MAJOR, FLUIDBED_ABI_MINOR));

  auto lib = std::make_unique<Library>();
  lib->path = where;
  lib->file_name = file.filename().string();
  lib->canonical = canonical;
  lib->handle = handle;
  for (auto& m : session.pending) {
    spdlog::debug("plugin {}: registered {} {}", lib->file_name, m->label(), m->version);
    add_model(std::move(m));
  }
  libraries_.push_back(std::move(lib));
}

}  // namespace fluidbed
