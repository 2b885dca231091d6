// Every registered model against its independent reference table (tests/closures/data, written by
// tools/closure_reference.py), through the real plugin path: registry, schema resolution, drag x
// voidage composition by DragModel. Each row alone (count 1) and every group of rows with the same
// shape, parameters and fluid as one batch (so that SIMD lanes mix different states), and the
// plugins' batch path against the closures' scalar path on random states at 1e-12.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>

#include "closure_kernels.hpp"
#include "models_harness.hpp"
#include "reference_data.hpp"

using namespace fluidbed;
using namespace fluidbed::test;

namespace {

Particles particles_of(const std::vector<const json*>& rows) {
  Particles p;
  p.rho = rows.front()->at("rho_f").get<double>();
  p.mu = rows.front()->at("mu_f").get<double>();
  for (const json* r : rows) {
    double w[3], u[3] = {1, 0, 0};
    read_vector(r->at("slip"), w);
    if (!r->at("axis").is_null()) read_vector(r->at("axis"), u);
    p.add(w, u, r->at("fluid_fraction").get<double>());
  }
  return p;
}

void check_outputs(const ReferenceTable& t, const ModelInfo& m, const std::vector<const json*>& rows, const Outputs& o,
                   bool check_flags) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const json& e = rows[i]->at("expected");
    INFO(t.path.filename().string() << " row " << rows[i]->dump().substr(0, 300));
    if (m.family == Family::voidage) {
      CHECK(close(o.at(i), e.at("factor").get<double>(), t.rtol, t.atol));
    } else if (m.family == Family::drag) {
      CHECK(close(o.reynolds[i], e.at("re").get<double>(), t.rtol, t.atol));
      CHECK(close(o.at(i), e.at("beta").get<double>(), t.rtol, t.atol));
      if (e.contains("beta_isolated"))
        CHECK(close(o.beta_isolated[i], e.at("beta_isolated").get<double>(), t.rtol, t.atol));
    } else {
      CHECK(close(o.reynolds[i], e.at("re").get<double>(), t.rtol, t.atol));
      CHECK(close_vector(o.vec(i), e.at(m.family == Family::lift ? "force" : "torque"), t.rtol, t.atol));
    }
    if (check_flags && !e.at("outside_validity").is_null())
      CHECK(o.outside_validity == (e.at("outside_validity").get<bool>() ? 1u : 0u));
  }
}

Outputs run_rows(const ModelInfo& m, const std::vector<const json*>& rows) {
  const json& first = *rows.front();
  Particles p = particles_of(rows);
  if (m.family == Family::voidage) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      p.reynolds[i] = rows[i]->at("re").get<double>();
      p.fluid_fraction[i] = rows[i]->at("fluid_fraction").get<double>();
    }
    return run(m, first.at("params"), kSphere, p);
  }
  return run(m, first.at("params"), shape_from_json(first.at("shape")), p);
}

std::vector<const json*> voidage_rows_as_particles(const ReferenceTable& t, std::vector<json>& storage) {
  // voidage rows carry Re and eps_f only; give them the fields particles_of reads
  storage.clear();
  for (const json& r : t.rows) {
    json x = r;
    x["rho_f"] = 1.2, x["mu_f"] = 1.568e-5, x["slip"] = {0, 0, 0}, x["axis"] = nullptr;
    storage.push_back(x);
  }
  std::vector<const json*> out;
  for (const json& x : storage) out.push_back(&x);
  return out;
}

}  // namespace

TEST_CASE("models: every registered model has a reference table, and every table a model", "[models][reference]") {
  const auto& r = standard_registry();
  REQUIRE(r.models().size() >= 10);
  std::set<std::filesystem::path> expected;
  for (const ModelInfo* m : r.models()) {
    const auto path = reference_path(to_string(m->family), m->name);
    INFO("registered " << to_string(m->family) << " model '" << m->name << "' (" << m->origin
                       << ") has no reference table " << path << ": add it to tools/closure_reference.py");
    CHECK(std::filesystem::exists(path));
    expected.insert(path);
  }
  for (const auto& path : reference_files()) {
    INFO("reference table " << path << " belongs to no registered model");
    CHECK(expected.count(path) == 1);
  }
}

TEST_CASE("models: reference tables through the plugins, row by row and in batches", "[models][reference]") {
  const auto& r = standard_registry();
  for (const ModelInfo* m : r.models()) {
    const auto path = reference_path(to_string(m->family), m->name);
    if (!std::filesystem::exists(path)) continue;  // reported by the coverage test
    SECTION(to_string(m->family) + "/" + m->name) {
      const ReferenceTable t = load_reference_table(path);
      std::vector<json> storage;
      std::vector<const json*> rows;
      if (m->family == Family::voidage)
        rows = voidage_rows_as_particles(t, storage);
      else
        for (const json& row : t.rows) rows.push_back(&row);
      // each row alone, with its validity flag
      for (const json* row : rows) check_outputs(t, *m, {row}, run_rows(*m, {row}), true);
      // groups with the same shape, params and fluid as one batch
      std::map<std::string, std::vector<const json*>> groups;
      for (const json* row : rows) {
        const std::string key = row->at("params").dump() + (row->contains("shape") ? row->at("shape").dump() : "") +
                                row->at("rho_f").dump() + row->at("mu_f").dump();
        groups[key].push_back(row);
      }
      for (const auto& [key, g] : groups) check_outputs(t, *m, g, run_rows(*m, g), false);
    }
  }
}

TEST_CASE("models: the plugins' SIMD batch path equals the closures' scalar path to 1e-12", "[models][simd]") {
  const auto& r = standard_registry();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss;
  for (const ModelInfo* m : r.models()) {
    const auto path = reference_path(to_string(m->family), m->name);
    if (!std::filesystem::exists(path)) continue;
    SECTION(to_string(m->family) + "/" + m->name) {
      const ReferenceTable t = load_reference_table(path);
      // every distinct (shape, params) of the table, on 203 random states (not a multiple of the block)
      std::set<std::string> seen;
      for (const json& row : t.rows) {
        const json shape =
            m->family == Family::voidage ? json{{"kind", "sphere"}, {"diameter", 0.0053}} : row.at("shape");
        if (!seen.insert(row.at("params").dump() + shape.dump()).second) continue;
        const auto cshape = shape_of(shape);
        Particles p;
        for (int i = 0; i < 203; ++i) {
          const double re = std::pow(10.0, -4 + 9 * uni(rng));
          const double speed = re * p.mu / (p.rho * cshape.equivalent_diameter);
          double w[3] = {gauss(rng), gauss(rng), gauss(rng)}, u[3] = {gauss(rng), gauss(rng), gauss(rng)};
          const double nw = norm3(w), nu = norm3(u);
          for (int k = 0; k < 3; ++k) w[k] *= (i % 17 == 0 ? 0.0 : speed / nw), u[k] /= nu;
          p.add(w, u, i % 13 == 0 ? 1.0 : 0.3 + 0.7 * uni(rng), re);
        }
        const Outputs o = run(*m, row.at("params"), m->family == Family::voidage ? kSphere : shape_from_json(shape), p);
        for (std::size_t i = 0; i < p.size(); ++i) {
          INFO(m->name << " params " << row.at("params").dump() << " particle " << i);
          if (m->family == Family::voidage) {
            const auto k = voidage_kernel(m->name, p.reynolds[i], p.fluid_fraction[i]);
            REQUIRE(close(o.at(i), k.factor, 1e-12, 0));
            continue;
          }
          closures::ParticleState<double> s{{p.slip[3 * i], p.slip[3 * i + 1], p.slip[3 * i + 2]},
                                            {p.axis[3 * i], p.axis[3 * i + 1], p.axis[3 * i + 2]},
                                            p.fluid_fraction[i]};
          const auto k =
              model_kernel(to_string(m->family), m->name, resolve(*m, row.at("params")), cshape, {p.rho, p.mu}, s);
          if (m->family == Family::drag) {
            REQUIRE(close(o.at(i), k.beta, 1e-12, 0));
            REQUIRE(close(o.reynolds[i], k.re, 1e-12, 0));
          } else {
            const json kv = {k.vector.x, k.vector.y, k.vector.z};
            REQUIRE(close_vector(o.vec(i), kv, 1e-12, 0));
          }
        }
      }
    }
  }
}
