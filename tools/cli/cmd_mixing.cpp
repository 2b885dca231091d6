// `fluidbed mixing RESULTS [--grid NX,NY,NZ] [--csv FILE]`                    (docs/design.md §4)
// The mixing analysis of a finished (or running) run, offline from its results.h5: the same
// functions as the online analysis, so on the same grid the numbers agree exactly. Prints one
// JSON object on stdout; --csv also writes the per-snapshot table.
#include <cmath>
#include <iostream>
#include <sstream>

#include "analysis/mixing.hpp"
#include "args.hpp"
#include "commands.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "io/hdf5.hpp"
#include "io/results.hpp"

namespace fluidbed::cli {
namespace {

std::array<int, 3> parse_grid(const std::string& text) {
  const std::string error =
      "fluidbed mixing --grid: expected three whole numbers NX,NY,NZ from 1 to 10000, got '" + text + "'";
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) parts.push_back(item);
  if (parts.size() != 3 || text.back() == ',') throw InputError(error);
  std::array<int, 3> cells{};
  for (std::size_t a = 0; a < 3; ++a) {
    char* end = nullptr;
    const long v = std::strtol(parts[a].c_str(), &end, 10);
    if (parts[a].empty() || *end != '\0' || v < 1 || v > 10000) throw InputError(error);
    cells[a] = static_cast<int>(v);
  }
  return cells;
}

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

int cmd_mixing(const Tokens& tokens) {
  const ArgSpec spec{"mixing",
                     {{"--grid", "NX,NY,NZ", "the mixing grid (default the run's, else the paper's 5,5,35)"},
                      {"--csv", "FILE", "also write the per-snapshot table as CSV"}},
                     1,
                     1,
                     "fluidbed mixing RESULTS [--grid NX,NY,NZ] [--csv FILE]",
                     "Recomputes the mixing entropy, t95 and Lacey index from results.h5 at the snapshot times;\n"
                     "prints one JSON object (docs/outputs.md).",
                     "  RESULTS  a results folder or its results.h5\n",
                     "fluidbed mixing runs/ar4_mp --grid 5,5,35 --csv mixing.csv"};
  const Args args(spec, tokens);
  std::filesystem::path file = args.positional()[0];
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) file /= io::names::results;
  const h5::File f = h5::File::open(file);
  if (!f.has_attribute("format") || f.string_attribute("format") != io::results_format)
    throw InputError(file.string() + ": not a fluidbed results file (no attribute format = '" +
                     std::string(io::results_format) + "')");
  const h5::Group particles = f.open_group("particles");

  analysis::MixingGrid grid;
  const auto box = particles.doubles_attribute("domain_size");
  if (box.size() != 3) throw InputError(particles.where() + ": attribute domain_size must hold 3 numbers");
  grid.size = {box[0], box[1], box[2]};
  // Default: the grid and threshold the run used, else the paper's 5 x 5 x 35 and 0.95.
  double threshold = 0.95;
  const bool has_analysis = f.has_group("analysis");
  if (has_analysis && f.open_group("analysis").has_attribute("mixing_grid")) {
    const auto cells = f.open_group("analysis").ints_attribute("mixing_grid");
    if (cells.size() == 3)
      for (std::size_t a = 0; a < 3; ++a) grid.cells[a] = static_cast<int>(cells[a]);
  }
  if (has_analysis && f.open_group("analysis").has_attribute("mixing_threshold"))
    threshold = f.open_group("analysis").double_attribute("mixing_threshold");
  if (auto text = args.value("--grid")) grid.cells = parse_grid(*text);

  const std::vector<double> time = particles.read_dataset<double>("time");
  const h5::Dataset position = particles.open_dataset("position");
  const h5::Dataset colour = particles.open_dataset("colour");
  const std::size_t n = static_cast<std::size_t>(particles.int_attribute("count"));

  nlohmann::json entropy = nlohmann::json::array(), lacey = nlohmann::json::array(), ceiling = nlohmann::json::array(),
                 outside = nlohmann::json::array(), occupied = nlohmann::json::array();
  std::vector<double> values;
  std::ostringstream csv;
  csv << "time_s,mixing_entropy,lacey_index,random_mixture_entropy,particles_outside,occupied_cells\n";
  for (std::size_t t = 0; t < time.size(); ++t) {
    const auto xyz = position.read_rows<double>(t, 1);
    const auto col = colour.read_rows<std::uint8_t>(t, 1);
    const std::vector<Vec3> pos = h5::to_vec3(xyz, position.where());
    for (std::size_t i = 0; i < n; ++i)
      if (!isfinite(pos[i]) || col[i] > 1)
        throw InputError(file.string() + ": snapshot " + std::to_string(t) +
                         " is missing or damaged (its snapshot file under snapshots/ is absent or unreadable)");
    const auto m = analysis::mixing(pos, col, grid);
    values.push_back(m.entropy);
    entropy.push_back(m.entropy);
    lacey.push_back(optional_number(m.lacey));
    ceiling.push_back(m.random_mixture_entropy);
    outside.push_back(m.outside);
    occupied.push_back(m.occupied_cells);
    csv << nlohmann::json(time[t]).dump() << "," << nlohmann::json(m.entropy).dump() << ","
        << (m.lacey ? nlohmann::json(*m.lacey).dump() : std::string("")) << ","
        << nlohmann::json(m.random_mixture_entropy).dump() << "," << m.outside << "," << m.occupied_cells << "\n";
  }
  const auto crossing = analysis::threshold_crossing(time, values, threshold);
  nlohmann::json out;
  out["results"] = file.string();
  out["grid"] = grid.cells;
  out["box_size_m"] = {grid.size.x, grid.size.y, grid.size.z};
  out["threshold"] = threshold;
  out["snapshots"] = time.size();
  out["time_s"] = time;
  out["mixing_entropy"] = entropy;
  out["lacey_index"] = lacey;
  out["random_mixture_entropy"] = ceiling;
  out["particles_outside"] = outside;
  out["occupied_cells"] = occupied;
  out["mixing_entropy_final"] = values.empty() ? nlohmann::json(nullptr) : nlohmann::json(values.back());
  out["t95_s"] = optional_number(crossing.first);
  out["t95_last_up_crossing_s"] = optional_number(crossing.last_up_crossing);
  out["t95_stays_above"] = crossing.stays_above;
  if (auto path = args.value("--csv")) write_file_atomically(*path, csv.str());
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace fluidbed::cli
