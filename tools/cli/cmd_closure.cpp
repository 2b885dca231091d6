// `fluidbed closure eval`: one closure at one particle state, as the coupling evaluates it (drag
// composed with its voidage model through DragModel), printed as one JSON object.
// `fluidbed closure bench`: the cost of every model (or the selected ones) in ns per particle.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <random>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "common/build_info.hpp"
#include "common/text.hpp"
#include "registry/drag_model.hpp"
#include "registry/registry.hpp"

namespace fluidbed::cli {

namespace {

//! "sphere:D" or "spherocylinder:D:L" (metres).
fluidbed_shape parse_shape(const std::string& text, const std::string& where) {
  const std::string usage =
      "expected sphere:D or spherocylinder:D:L (diameter D and total length L in metres), got '" + text + "'";
  const auto parts = split(text, ':');
  if (parts.size() == 2 && parts[0] == "sphere") {
    const double d = parse_number(parts[1], where + " (diameter)");
    if (!(d > 0) || !std::isfinite(d)) throw InputError(where + ": the diameter must be > 0 m, got " + parts[1]);
    return {FLUIDBED_SHAPE_SPHERE, d, d};
  }
  if (parts.size() == 3 && parts[0] == "spherocylinder") {
    const double d = parse_number(parts[1], where + " (diameter)");
    const double L = parse_number(parts[2], where + " (length)");
    if (!(d > 0) || !std::isfinite(d)) throw InputError(where + ": the diameter must be > 0 m, got " + parts[1]);
    if (!(L > d) || !std::isfinite(L))
      throw InputError(where + ": the total length L must exceed the diameter D (" + parts[1] + " m), got " + parts[2] +
                       "; for L = D use sphere:D");
    return {FLUIDBED_SHAPE_SPHEROCYLINDER, d, L};
  }
  if (!parts.empty() && parts[0] != "sphere" && parts[0] != "spherocylinder") {
    const std::string guess = closest_match(parts[0], {"sphere", "spherocylinder"});
    throw InputError(where + ": unknown shape '" + parts[0] + "'" +
                     (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; " + usage);
  }
  throw InputError(where + ": " + usage);
}

Family required_family(const Args& args, const std::string& command) {
  const std::string text = args.required("--family");
  if (auto f = family_from_string(text)) return *f;
  const std::string guess = closest_match(text, family_names());
  throw InputError("fluidbed " + command + " --family: unknown family '" + text + "'" +
                   (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; valid: " + join(family_names()));
}

double positive(const Args& args, const std::string& name, const std::string& command, const std::string& units) {
  const double v = args.number(name);
  if (!(v > 0) || !std::isfinite(v))
    throw InputError("fluidbed " + command + " " + name + ": must be a finite number > 0" +
                     (units.empty() ? "" : " " + units) + ", got " + *args.value(name));
  return v;
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

nlohmann::json vector_json(const double* v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

void require_finite(const double* v, int n, const ModelInfo& m, const std::string& what) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw RunError(m.label() + " (" + m.origin + ") returned a non-finite " + what + " at this state");
}

}  // namespace

int cmd_closure_eval(const Tokens& tokens) {
  const std::string cmd = "closure eval";
  const ArgSpec spec{
      cmd,
      {{"--family", "F", "drag, lift, torque or voidage (required)"},
       {"--model", "NAME", "the model's registered name (fluidbed models)"},
       {"--param", "key=value", "a model parameter (repeatable)"},
       {"--shape", "sphere:D|spherocylinder:D:L", "diameter D and total tip-to-tip length L [m]"},
       {"--rho-f", "RHO", "gas density [kg/m^3]"},
       {"--mu-f", "MU", "gas dynamic viscosity [Pa s]"},
       {"--slip", "X,Y,Z", "slip velocity u_f - v_p [m/s]"},
       {"--axis", "X,Y,Z", "particle axis (spherocylinders; normalised)"},
       {"--fluid-fraction", "EPS", "local fluid fraction"},
       {"--re", "RE", "particle Reynolds number (voidage only)"}},
      0,
      0,
      "fluidbed closure eval --family F --model NAME [--param key=value ...] --shape sphere:D | "
      "spherocylinder:D:L --rho-f RHO --mu-f MU --slip X,Y,Z --axis X,Y,Z --fluid-fraction EPS "
      "[--re RE (voidage only)]",
      "Evaluates one closure at one particle state (drag composed with its voidage model) and prints one\n"
      "JSON object: family, model, re, angle_deg, params, and beta/force, force, torque or factor.",
      "",
      "fluidbed closure eval --family drag --model sanjeevi_padding_mp --shape spherocylinder:0.003:0.012 "
      "--rho-f 1.2 --mu-f 1.568e-5 --slip 0,0,1 --axis 1,0,1 --fluid-fraction 0.6",
      "0 success, 1 the model returned an error or a non-finite value, 2 bad input"};
  const Args args(spec, tokens);
  const Family family = required_family(args, cmd);
  const std::string name = args.required("--model");
  const fluidbed_shape shape = parse_shape(args.required("--shape"), "fluidbed closure eval --shape");
  const double rho = positive(args, "--rho-f", cmd, "kg/m^3");
  const double mu = positive(args, "--mu-f", cmd, "Pa s");
  const Vec3 slip = args.vec3("--slip");
  if (!finite(slip)) throw InputError("fluidbed closure eval --slip: must be finite, got " + *args.value("--slip"));
  Vec3 axis{0, 0, 1};
  if (args.has("--axis") || shape.kind == FLUIDBED_SHAPE_SPHEROCYLINDER) {
    axis = args.vec3("--axis");
    const double n = norm(axis);
    if (!finite(axis) || !(n > 0))
      throw InputError("fluidbed closure eval --axis: must be a finite non-zero vector, got " + *args.value("--axis"));
    // The ABI passes a unit axis. One that is unit to round-off is passed as given: rescaling it by
    // 1 +- 1e-16 moves u x w and u . w by an ulp, a relative change of 1e-16 / sin(phi) (or cos) in
    // lift and torque near 0 and 90 deg (docs/closures.md §6; the standard models are scale-invariant in u).
    if (std::fabs(n - 1.0) > 1e-12) axis /= n;
  }
  const double eps = args.number("--fluid-fraction");
  if (!(eps > 0 && eps <= 1))
    throw InputError("fluidbed closure eval --fluid-fraction: must be in (0, 1], got " +
                     *args.value("--fluid-fraction"));
  if (args.has("--re") && family != Family::voidage)
    throw InputError("fluidbed closure eval --re: only for --family voidage (other families compute Re themselves)");

  // --param key=value: the value is JSON when it parses, else a string (as --set).
  nlohmann::json given = nlohmann::json::object();
  for (const auto& p : args.values("--param")) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("fluidbed closure eval --param: expected key=value, got '" + p + "'");
    const std::string key = p.substr(0, eq);
    if (given.contains(key)) throw InputError("fluidbed closure eval --param: '" + key + "' is given twice");
    given[key] = parse_value_text(p.substr(eq + 1));
  }

  const ModelRegistry& registry = plugin_registry();
  const std::string where = "fluidbed closure eval";
  const ModelInfo& info = registry.require(family, name, where + " --model");

  const double w[3] = {slip.x, slip.y, slip.z};
  const double u[3] = {axis.x, axis.y, axis.z};
  const double dv = volume_equivalent_diameter(shape);
  const double speed = norm(slip);
  fluidbed_batch batch{1, rho, mu, w, 3, u, 3, &eps, 1, nullptr, 0};

  nlohmann::json out{{"family", to_string(family)}, {"model", name}};
  const double angle =
      shape.kind == FLUIDBED_SHAPE_SPHEROCYLINDER || args.has("--axis") ? incidence_angle_deg(u, w) : 0.0;

  ErrorList errors;
  const nlohmann::json params = registry.resolve_params(
      info, given, [&](const std::string& key) { return where + " --param " + key; }, errors);
  errors.throw_if_any();

  if (family == Family::drag) {
    const DragModel drag(registry, name, params, shape, where);
    double beta = 0, re = std::nan("");
    drag.evaluate(batch, &beta, 1, &re, 1);
    require_finite(&beta, 1, info, "beta");
    const double force[3] = {beta * w[0], beta * w[1], beta * w[2]};
    out["re"] = re;
    out["angle_deg"] = angle;
    out["beta"] = beta;
    out["force"] = vector_json(force);
    out["voidage"] = drag.voidage() ? nlohmann::json(drag.voidage()->info().name) : nlohmann::json(nullptr);
    out["params"] = drag.params();
  } else {
    const auto instance = registry.create(info, params, shape, where);
    // Re as the model defines it: its "reynolds" basis when it has one (superficial: eps_f |w|).
    const bool superficial = !params.contains("reynolds") || params["reynolds"] == "superficial";
    double re = rho * dv * (superficial ? eps : 1.0) * speed / mu;
    if (family == Family::voidage) {
      if (args.has("--re")) {
        re = args.number("--re");
        if (!(re >= 0) || !std::isfinite(re))
          throw InputError("fluidbed closure eval --re: must be >= 0, got " + *args.value("--re"));
      }
      batch.reynolds = &re;
      batch.reynolds_stride = 1;
      double factor = 0;
      fluidbed_result r{&factor, 1, nullptr, 0, 0};
      instance->evaluate(batch, r);
      require_finite(&factor, 1, info, "factor");
      out["re"] = re;
      out["angle_deg"] = angle;
      out["factor"] = factor;
    } else {
      double vec[3] = {0, 0, 0};
      double plugin_re = std::nan("");  // a plugin may report the Re it used
      fluidbed_result r{vec, 3, &plugin_re, 1, 0};
      instance->evaluate(batch, r);
      require_finite(vec, 3, info, family == Family::lift ? "force" : "torque");
      out["re"] = std::isfinite(plugin_re) ? plugin_re : re;
      out["angle_deg"] = angle;
      out[family == Family::lift ? "force" : "torque"] = vector_json(vec);
    }
    out["params"] = params;
  }
  std::cout << out.dump() << "\n";
  return 0;
}

// --- closure bench ---------------------------------------------------------------------------------

namespace {

constexpr fluidbed_shape kAr4{FLUIDBED_SHAPE_SPHEROCYLINDER, 3e-3, 12e-3};
constexpr fluidbed_shape kAr1{FLUIDBED_SHAPE_SPHERE, 5.3e-3, 5.3e-3};
constexpr double kRho = 1.2, kMu = 1.568e-5;  // the study's gas (paper Table 5)

std::string shape_text(const fluidbed_shape& s) {
  return s.kind == FLUIDBED_SHAPE_SPHERE ? "sphere:0.0053" : "spherocylinder:0.003:0.012";
}

//! Random but reproducible particle states: Re = rho d_v |w| / mu log-uniform over the study's
//! range 1 .. 5000, random slip directions and axes, eps_f uniform in [0.4, 1].
struct States {
  std::vector<double> slip, axis, eps, re;
  States(std::size_t n, double dv) : slip(3 * n), axis(3 * n), eps(n), re(n) {
    std::mt19937_64 rng(20200801);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    auto unit = [&](double* v) {
      double len = 0;
      do {
        for (int k = 0; k < 3; ++k) v[k] = normal(rng);
        len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      } while (len < 1e-6);
      for (int k = 0; k < 3; ++k) v[k] /= len;
    };
    for (std::size_t i = 0; i < n; ++i) {
      re[i] = std::exp(std::log(1.0) + uniform(rng) * (std::log(5000.0) - std::log(1.0)));
      const double speed = re[i] * kMu / (kRho * dv);
      unit(&slip[3 * i]);
      for (int k = 0; k < 3; ++k) slip[3 * i + k] *= speed;
      unit(&axis[3 * i]);
      eps[i] = 0.4 + 0.6 * uniform(rng);
    }
  }
  fluidbed_batch batch(std::size_t begin, std::size_t count) const {
    return {count, kRho, kMu, &slip[3 * begin], 3, &axis[3 * begin], 3, &eps[begin], 1, &re[begin], 1};
  }
};

//! One benchmarked item: a model (drag composed with its default voidage model) or a set of models.
struct Item {
  std::string family, name, label, shape;
  std::optional<DragModel> drag;
  std::unique_ptr<ModelInstance> other;         // lift, torque or voidage
  std::unique_ptr<ModelInstance> lift, torque;  // sets
};

struct Buffers {
  std::vector<double> beta, re, vec, vec2;
  explicit Buffers(std::size_t n) : beta(n), re(n), vec(3 * n), vec2(3 * n) {}
};

void evaluate_item(const Item& item, const fluidbed_batch& b, Buffers& out, std::size_t begin) {
  if (item.drag) item.drag->evaluate(b, &out.beta[begin], 1, &out.re[begin], 1);
  if (item.other) {
    const bool scalar = item.other->info().family == Family::voidage;
    fluidbed_result r{scalar ? &out.beta[begin] : &out.vec[3 * begin], scalar ? 1u : 3u, nullptr, 0, 0};
    item.other->evaluate(b, r);
  }
  if (item.lift) {
    fluidbed_result r{&out.vec[3 * begin], 3, nullptr, 0, 0};
    item.lift->evaluate(b, r);
  }
  if (item.torque) {
    fluidbed_result r{&out.vec2[3 * begin], 3, nullptr, 0, 0};
    item.torque->evaluate(b, r);
  }
}

//! ns per particle: the batch split in `threads` contiguous chunks, one per thread; the fastest of
//! three rounds, each of enough repetitions to last about `round_seconds`.
double time_item(const Item& item, const States& states, std::size_t n, int threads, double round_seconds) {
  Buffers out(n);
  auto run_once = [&] {
    std::exception_ptr failure;
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      const std::size_t begin = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
      const std::size_t end = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
      try {
        if (end > begin) evaluate_item(item, states.batch(begin, end - begin), out, begin);
      } catch (...) {
#pragma omp critical
        failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
  };
  using clock = std::chrono::steady_clock;
  run_once();  // warm-up (page faults, caches)
  auto t0 = clock::now();
  run_once();
  const double once = std::chrono::duration<double>(clock::now() - t0).count();
  const long reps = std::max(1L, static_cast<long>(round_seconds / std::max(once, 1e-9)));
  double best = HUGE_VAL;
  for (int round = 0; round < 3; ++round) {
    t0 = clock::now();
    for (long r = 0; r < reps; ++r) run_once();
    best = std::min(best, std::chrono::duration<double>(clock::now() - t0).count() / static_cast<double>(reps));
  }
  return best / static_cast<double>(n) * 1e9;
}

//! The model on the AR-4 rod, or on the AR-1 sphere when it refuses rods; nullopt if it refuses both.
std::optional<Item> make_item(const ModelRegistry& registry, const ModelInfo& m) {
  for (const fluidbed_shape& shape : {kAr4, kAr1}) {
    try {
      Item item;
      item.family = to_string(m.family);
      item.name = m.name;
      item.shape = shape_text(shape);
      if (m.family == Family::drag) {
        item.drag.emplace(registry, m.name, nlohmann::json::object(), shape, "closure bench " + m.name);
        item.label = item.drag->describe();
      } else {
        ErrorList errors;
        item.other = registry.create(m, registry.resolve_params(m, nlohmann::json::object(), m.name, errors), shape);
        item.label = m.name;
      }
      return item;
    } catch (const InputError& e) {
      spdlog::debug("closure bench: {} on {}: {}", m.label(), shape_text(shape), e.what());
    }
  }
  spdlog::warn("closure bench: {} refuses both the AR-4 and the AR-1 shape with default parameters; skipped",
               m.label());
  return std::nullopt;
}

//! The study's combinations (paper Table 1): SP = H&S x Di Felice + Zastawny lift and torque,
//! MP = Sanjeevi & Padding drag, lift and torque; both on the AR-4 rod.
std::optional<Item> make_set(const ModelRegistry& registry, const std::string& name) {
  const bool mp = name == "mp_set";
  const std::string drag = mp ? "sanjeevi_padding_mp" : "hoelzer_sommerfeld";
  const std::string lt = mp ? "sanjeevi_padding_mp" : "zastawny";
  try {
    Item item;
    item.family = "set";
    item.name = name;
    item.shape = shape_text(kAr4);
    nlohmann::json params = nlohmann::json::object();
    if (!mp) params["voidage"] = "di_felice";
    item.drag.emplace(registry, drag, params, kAr4, "closure bench " + name);
    ErrorList errors;
    const ModelInfo& lift = registry.require(Family::lift, lt, name);
    const ModelInfo& torque = registry.require(Family::torque, lt, name);
    item.lift = registry.create(lift, registry.resolve_params(lift, nlohmann::json::object(), name, errors), kAr4);
    item.torque =
        registry.create(torque, registry.resolve_params(torque, nlohmann::json::object(), name, errors), kAr4);
    item.label = name + ": " + item.drag->describe() + " + " + lt + " lift, torque";
    return item;
  } catch (const InputError& e) {
    spdlog::warn("closure bench: {} skipped: {}", name, e.what());
    return std::nullopt;
  }
}

}  // namespace

int cmd_closure_bench(const Tokens& tokens) {
  const std::string cmd = "closure bench";
  const ArgSpec spec{cmd,
                     {{"--family", "F", "only the models of this family"},
                      {"--model", "NAME|mp_set|sp_set", "one model, or the MP / SP closure set (drag, lift, torque)"},
                      {"--n", "N", "particles per batch (default 1000 and 1000000)"},
                      {"--threads", "T", "threads (default 1 and 2)"},
                      {"--seconds", "S", "wall time per measurement round [s] (default 0.1)"},
                      {"--json", "", "the timings as JSON on stdout"}},
                     0,
                     0,
                     "fluidbed closure bench [--family F] [--model NAME|mp_set|sp_set] [--n N] [--threads T] "
                     "[--seconds S] [--json]",
                     "Times the registered closure models in ns per particle (closures/README.md).",
                     "",
                     "fluidbed closure bench --family drag --n 100000 --threads 1"};
  const Args args(spec, tokens);
  std::optional<Family> family;
  if (args.has("--family")) family = required_family(args, cmd);
  const std::optional<std::string> model = args.value("--model");
  std::vector<std::size_t> sizes{1000, 1000000};
  if (args.has("--n")) {
    const long n = args.integer("--n", 0);
    if (n < 1 || n > 100000000)
      throw InputError("fluidbed closure bench --n: must be an integer in [1, 1e8], got " + *args.value("--n"));
    sizes = {static_cast<std::size_t>(n)};
  }
  std::vector<int> thread_counts{1, 2};
  if (args.has("--threads")) {
    const long t = args.integer("--threads", 0);
    if (t < 1 || t > 1024)
      throw InputError("fluidbed closure bench --threads: must be an integer in [1, 1024], got " +
                       *args.value("--threads"));
    thread_counts = {static_cast<int>(t)};
  }
  const double round_seconds = args.has("--seconds") ? args.number("--seconds") : 0.1;
  if (!(round_seconds > 0) || round_seconds > 60)
    throw InputError("fluidbed closure bench --seconds: must be in (0, 60], got " + *args.value("--seconds"));

  const ModelRegistry& registry = plugin_registry();
  std::vector<Item> items;
  const bool set_selected = model && (*model == "mp_set" || *model == "sp_set");
  if (!set_selected) {
    for (const ModelInfo* m : registry.models()) {
      if ((family && m->family != *family) || (model && m->name != *model)) continue;
      if (auto item = make_item(registry, *m)) items.push_back(std::move(*item));
    }
  }
  if ((!family && !model) || set_selected) {
    for (const char* name : {"sp_set", "mp_set"})
      if (!model || *model == name)
        if (auto item = make_set(registry, name)) items.push_back(std::move(*item));
  }
  if (items.empty()) {
    std::vector<std::string> valid;
    for (const ModelInfo* m : registry.models())
      if (!family || m->family == *family) valid.push_back(m->name);
    std::sort(valid.begin(), valid.end());
    valid.erase(std::unique(valid.begin(), valid.end()), valid.end());
    if (!family) {
      valid.emplace_back("mp_set");
      valid.emplace_back("sp_set");
    }
    throw InputError(
        "fluidbed closure bench: nothing to run for" + std::string(family ? " --family " + to_string(*family) : "") +
        (model ? " --model " + *model : "") + "; valid models: " + (valid.empty() ? "none registered" : join(valid)));
  }

  const std::size_t max_n = *std::max_element(sizes.begin(), sizes.end());
  const States rod(max_n, volume_equivalent_diameter(kAr4)), sphere(max_n, volume_equivalent_diameter(kAr1));
  nlohmann::json results = nlohmann::json::array();
  for (const Item& item : items) {
    nlohmann::json timings = nlohmann::json::array();
    for (const std::size_t n : sizes)
      for (const int t : thread_counts) {
        const States& states = item.shape == shape_text(kAr1) ? sphere : rod;
        const double ns = time_item(item, states, n, t, round_seconds);
        timings.push_back({{"n", n}, {"threads", t}, {"ns_per_particle", ns}});
        spdlog::debug("closure bench: {} n={} threads={}: {:.1f} ns/particle", item.label, n, t, ns);
      }
    results.push_back({{"family", item.family},
                       {"model", item.name},
                       {"label", item.label},
                       {"shape", item.shape},
                       {"timings", timings}});
  }

  std::string command = "fluidbed closure bench";
  for (const auto& t : tokens) command += " " + t;
  if (args.flag("--json")) {
    const nlohmann::json out{
        {"command", command},
        {"version", build_info::version},
        {"states",
         "Re = rho_f d_v |w| / mu_f log-uniform in [1, 5000], random slip directions and axes, eps_f uniform in "
         "[0.4, 1], rho_f = 1.2 kg/m^3, mu_f = 1.568e-5 Pa s; seed 20200801"},
        {"method", "batch split in one contiguous chunk per thread; fastest of 3 rounds of repeated evaluations"},
        {"results", results}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("%s\nns per particle (fastest of 3 rounds); states: Re 1-5000 log-uniform, random axes, eps_f 0.4-1\n",
              command.c_str());
  int width = 5;
  for (const auto& r : results)
    width = std::max(
        width, static_cast<int>(r["label"].get<std::string>().size()) + 2 +
                   (r["shape"] != shape_text(kAr4) ? 3 + static_cast<int>(r["shape"].get<std::string>().size()) : 0));
  std::printf("%-8s %-*s", "family", width, "model");
  for (const std::size_t n : sizes)
    for (const int t : thread_counts)
      std::printf(" %14s", ("n=" + std::to_string(n) + " T=" + std::to_string(t)).c_str());
  std::printf("\n");
  for (const auto& r : results) {
    std::string label = r["label"].get<std::string>();
    if (r["shape"] != shape_text(kAr4)) label += " [" + r["shape"].get<std::string>() + "]";
    std::printf("%-8s %-*s", r["family"].get<std::string>().c_str(), width, label.c_str());
    for (const auto& t : r["timings"]) std::printf(" %14.1f", t["ns_per_particle"].get<double>());
    std::printf("\n");
  }
  std::printf("shape: spherocylinder d = 3 mm, L = 12 mm (AR-4) unless marked\n");
  return 0;
}

}  // namespace fluidbed::cli
