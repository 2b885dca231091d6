#include "run/initial_bed.hpp"

#include <cmath>

#include "common/errors.hpp"
#include "common/log.hpp"
#include "common/text.hpp"
#include "dem/bed_generator.hpp"
#include "dem/state_io.hpp"
#include "io/sha256.hpp"
#include "io/state_file.hpp"
#include "particles/case_reader.hpp"
#include "run/checkpoint.hpp"

namespace fluidbed::run {
namespace {

bool same(double a, double b) { return std::fabs(a - b) <= 1e-12 * std::max(std::fabs(a), std::fabs(b)); }

// A bed file must be the bed the case describes.
void check_matches(const ParticleBlock& block, const ParticleStore& s, const std::string& where,
                   const std::filesystem::path& file) {
  ErrorList errors;
  const std::string hint = "; the case and the bed file disagree (delete " + file.string() +
                           " to regenerate it, or point /particles/initial/file elsewhere)";
  if (s.size() != block.count)
    errors.add(where + ": " + file.string() + " holds " + std::to_string(s.size()) +
               " particles, /particles/count is " + std::to_string(block.count) + hint);
  if (s.shape.kind != block.shape.kind)
    errors.add(where + ": " + file.string() + " holds " + io::shape_name(s.shape.kind) + "s, /particles/shape is " +
               io::shape_name(block.shape.kind) + hint);
  else if (!same(s.shape.diameter, block.shape.diameter) || !same(s.shape.length, block.shape.length))
    errors.add(where + ": " + file.string() + " holds " + s.shape.describe() + ", the case " + block.shape.describe() +
               hint);
  if (!same(s.density, block.density))
    errors.add(where + ": " + file.string() + " has density " + std::to_string(s.density) +
               " kg/m^3, /particles/density is " + std::to_string(block.density) + hint);
  errors.throw_if_any();
}

}  // namespace

std::vector<std::string> specification_differences(const nlohmann::json& stored, const nlohmann::json& wanted) {
  // A specification stored before a key existed is read with that key's default (the same rule as
  // resuming a run of an earlier build), so a new key that keeps the old behaviour by default does
  // not make every bed stale.
  nlohmann::json completed = nlohmann::json::object();
  if (stored.is_object()) {
    for (const auto& [pointer, value] : stored.items()) {
      try {
        completed[nlohmann::json::json_pointer(pointer)] = value;
      } catch (const nlohmann::json::exception&) {  // a damaged or foreign file: that key stays apart
      }
    }
  }
  add_defaults_of_new_keys(completed);
  std::vector<std::string> out;
  for (const auto& [pointer, value] : wanted.items()) {
    const nlohmann::json::json_pointer at(pointer);
    const nlohmann::json bed = stored.contains(pointer) ? stored.at(pointer)
                               : completed.contains(at) ? completed.at(at)
                                                        : nlohmann::json("(absent)");
    if (bed != value) out.push_back(pointer + " (bed file: " + bed.dump() + ", case: " + value.dump() + ")");
  }
  return out;
}

namespace {

// Runs the generator of dem/bed_generator.hpp with the case's contact law. The settled histories are
// kept when the bed settled with the run's own friction; a bed settled with another one starts the
// run without histories (its tangential springs would carry the settling law's limits).
InitialBed generate(const Case& c, int threads) {
  const ParticleBlock block = read_particle_block(c);
  InitialBed bed;
  bed.particles = make_store(block.shape, block.density, block.count);
  dem::Parameters params = dem::Parameters::from_case(c);
  params.threads = threads;
  const dem::BedSpec spec = dem::BedSpec::from_case(c);
  spdlog::info("bed: generating {} x {} ({} method)", block.count, block.shape.describe(), spec.method);
  dem::ContactState contacts;
  const dem::BedReport report = dem::generate_bed(params, spec, bed.particles, &contacts);
  contacts.step = 0;
  const auto& k = params.contact;
  const bool same_law = report.settle_friction == k.friction && report.settle_friction == k.wall_friction &&
                        report.settle_rolling_friction == k.rolling_friction &&
                        report.settle_rolling_friction == k.wall_rolling_friction;
  if (same_law)
    bed.contacts = std::move(contacts);
  else
    spdlog::info(
        "bed: settled with mu = {:g}, mu_r = {:g}, the run uses mu = {:g} (walls {:g}), mu_r = {:g} (walls {:g}): "
        "contact histories cleared",
        report.settle_friction, report.settle_rolling_friction, k.friction, k.wall_friction, k.rolling_friction,
        k.wall_rolling_friction);
  bed.provenance = {{"source", "generated"},
                    {"info",
                     {{"generator", "fluidbed run"},
                      {"spec", spec.to_json()},
                      {"specification", bed_specification(c)},
                      {"bed", report.to_json()}}}};
  return bed;
}

}  // namespace

nlohmann::json bed_specification(const Case& c) {
  std::vector<std::string> keys = {"/particles/count",  "/particles/shape",   "/particles/diameter",
                                   "/particles/length", "/particles/density", "/time/dem_step",
                                   "/gravity",          "/domain/size"};
  for (const auto& [key, value] : c.at("/contact").items())
    if (key != "skin" && key != "max_overlap" && key != "wall")  // neither the skin nor the monitor changes physics
      keys.push_back("/contact/" + key);
  for (const auto& [key, value] : c.at("/contact/wall").items()) keys.push_back("/contact/wall/" + key);
  if (c.has("/particles/initial/generate")) {
    for (const auto& [key, value] : c.at("/particles/initial/generate").items())
      keys.push_back("/particles/initial/generate/" + key);
    keys.push_back("/seed");
  }
  nlohmann::json spec = nlohmann::json::object();
  for (const auto& key : keys) spec[key] = c.at(key);
  return spec;
}

namespace {
//! The stored specification of a bed file, if it is readable and has one.
std::optional<nlohmann::json> stored_specification(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  try {
    const nlohmann::json info = io::read_particle_state_info(file);
    if (info.contains("specification")) return info.at("specification");
  } catch (const Error&) {
  }
  return std::nullopt;
}

std::filesystem::path spec_variant(const std::filesystem::path& file, const nlohmann::json& spec) {
  const std::string digest = io::sha256_hex(spec.dump()).substr(0, 8);
  return file.parent_path() / (file.stem().string() + ".spec-" + digest + file.extension().string());
}
}  // namespace

std::filesystem::path bed_location(const Case& c) {
  if (!c.has("/particles/initial/file")) return {};
  const std::filesystem::path file = bed_file(c);
  if (!c.has("/particles/initial/generate")) return file;
  const auto stored = stored_specification(file);
  if (!stored || specification_differences(*stored, bed_specification(c)).empty()) return file;
  return spec_variant(file, bed_specification(c));
}

bool bed_file_is_current(const Case& c) {
  if (!c.has("/particles/initial/file")) return false;
  try {
    const auto stored = stored_specification(bed_location(c));
    return stored && specification_differences(*stored, bed_specification(c)).empty();
  } catch (const Error&) {
    return false;
  }
}

InitialBed initial_bed(const Case& c, int threads) {
  const ParticleBlock block = read_particle_block(c);
  if (block.count == 0 && !c.has("/particles/initial")) {  // an empty column (fluid verification)
    InitialBed bed;
    bed.particles = make_store(block.shape, block.density, 0);
    bed.provenance = {{"source", "none"}};
    return bed;
  }
  if (c.has("/particles/initial/list")) {
    InitialBed bed;
    bed.particles = store_from_case(c);
    bed.provenance = {{"source", "list"}};
    return bed;
  }
  const bool generate_block = c.has("/particles/initial/generate");
  if (c.has("/particles/initial/file")) {
    const std::filesystem::path named = bed_file(c), file = generate_block ? bed_location(c) : named;
    if (file != named)
      spdlog::info("bed: {} was made for another case ({}): this case's bed is {}", named.string(),
                   join(specification_differences(*stored_specification(named), bed_specification(c)), ", "),
                   file.filename().string());
    std::error_code ec;
    std::optional<io::ParticleState> stored;
    if (std::filesystem::exists(file, ec)) {
      stored = io::read_particle_state(file);
      // A bed fluidbed generated carries its specification: one made for other particles, another
      // contact law, other generator settings or another seed is not this case's bed.
      const nlohmann::json wanted = bed_specification(c);
      if (stored->info.contains("specification")) {
        const auto differences = specification_differences(stored->info.at("specification"), wanted);
        if (!differences.empty() && !generate_block)
          throw InputError(c.where("/particles/initial/file") + ": " + file.string() +
                           " was made for another case: " + join(differences, ", ") +
                           "; add /particles/initial/generate to make the bed again, or point to another file");
        if (!differences.empty()) {
          spdlog::info("bed: {} was made for another case ({}): generating it again", file.string(),
                       join(differences, ", "));
          stored.reset();
        }
      } else if (generate_block) {
        spdlog::info("bed: {} stores no bed specification (an older or a foreign file): generating it again",
                     file.string());
        stored.reset();
      }
    }
    if (stored) {
      InitialBed bed;
      io::ParticleState state = std::move(*stored);
      check_matches(block, state.particles, c.where("/particles/initial/file"), file);
      bed.particles = std::move(state.particles);
      const h5::File f = h5::File::open(file);
      if (f.has_group("dem")) {
        bed.contacts = dem::read_contact_state(f.open_group("dem"));
        bed.contacts->step = 0;
      }
      bed.provenance = {{"source", "file"},
                        {"file", std::filesystem::absolute(file).string()},
                        {"sha256", io::sha256_file(file)},
                        {"contact_histories", bed.contacts.has_value()},
                        {"info", state.info}};
      spdlog::info("bed: {} particles from {}{}", bed.particles.size(), file.string(),
                   bed.contacts ? " (with contact histories)" : "");
      return bed;
    }
    if (!generate_block)
      throw InputError(c.where("/particles/initial/file") + ": " + file.string() +
                       " does not exist; add /particles/initial/generate to create it");
    InitialBed bed = generate(c, threads);
    const nlohmann::json info = bed.provenance["info"];
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
    h5::write_atomically(file, [&](h5::File& f) {
      f.set_attribute("format", io::particle_state_format);
      f.set_attribute("format_version", io::particle_state_version);
      f.set_attribute("info", info.dump());
      h5::Group g = f.create_group("particles");
      io::write_particles(g, bed.particles);
      if (bed.contacts) {
        h5::Group d = f.create_group("dem");
        dem::write_contact_state(d, *bed.contacts);
      }
    });
    bed.provenance["file"] = std::filesystem::absolute(file).string();
    bed.provenance["sha256"] = io::sha256_file(file);
    spdlog::info("bed: saved to {} (later runs load it)", file.string());
    return bed;
  }
  if (generate_block) return generate(c, threads);
  throw InputError(c.where("/particles/initial") + ": give a file, a generate block or a list of particles");
}

}  // namespace fluidbed::run
