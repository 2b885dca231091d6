#pragma once
// The results folder of one run (docs/design.md §5; layout in docs/outputs.md):
//
//   case.json        the fully merged case            (atomic)
//   manifest.json    what produced the run            (atomic)
//   run.log          the log
//   summary.json     scalar results                   (atomic, rewritten at every publish)
//   results.h5       /particles, /fluid, /series      (atomic, rewritten at every publish)
//   particles.xdmf   ParaView sidecar (fluid.xdmf when there is a fluid)   (atomic)
//   snapshots/particles_NNNNNN.h5, snapshots/fluid_NNNNNN.h5   one file per snapshot (atomic)
//   checkpoint.h5    the last checkpoint (core/run)   (atomic)
//
// Crash safety without in-place HDF5 flushes (which are not atomic in HDF5 1.10): every file is
// written under a temporary name and renamed. results.h5 is small (the series and the snapshot
// index); its T x N x 3 snapshot datasets are HDF5 virtual datasets stacking the snapshot files,
// so h5py and the C API read /particles/position[t] as one ordinary array. A killed run leaves a
// consistent folder as of its last publish.
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/vec3.hpp"
#include "io/hdf5.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::io {

namespace names {
inline constexpr const char* case_json = "case.json";
inline constexpr const char* manifest = "manifest.json";
inline constexpr const char* log = "run.log";
inline constexpr const char* summary = "summary.json";
inline constexpr const char* results = "results.h5";
inline constexpr const char* particles_xdmf = "particles.xdmf";
inline constexpr const char* fluid_xdmf = "fluid.xdmf";
inline constexpr const char* snapshots = "snapshots";
inline constexpr const char* checkpoint = "checkpoint.h5";
}  // namespace names

inline constexpr const char* results_format = "fluidbed results";
inline constexpr std::int64_t results_version = 1;

//! Deflate level of the snapshot datasets (HDF5 shuffle + deflate, lossless; 0: uncompressed). Chosen
//! by size against write time (docs/outputs.md, "Compression"; tools/bench_io).
inline constexpr int snapshot_deflate_level = 1;

//! A uniform fluid grid.
struct FluidGrid {
  std::array<int, 3> cells{0, 0, 0};  //!< nx, ny, nz
  Vec3 origin;                        //!< lower corner of the grid [m]
  Vec3 cell_size;                     //!< dx, dy, dz [m]
  std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(cells[2]);
  }
};

//! A named cell field, `width` values per cell (1 or 3), in the cell order of FluidSnapshot.
struct CellField {
  std::string name, units, note;
  std::size_t width = 1;
  std::vector<double> values;  //!< cells x width
};

//! Running time averages of cell fields (/output/averaging), written with a fluid snapshot.
struct FluidAverages {
  double start = 0.0, interval = 0.0;  //!< [s], of the case
  std::int64_t samples = 0;            //!< samples in the means so far (0: every value NaN)
  std::vector<CellField> fields;       //!< the same names, units and widths at every snapshot
};

//! Cell-centred fluid fields, cell (i, j, k) at flat index i + nx (j + ny k), so that the arrays are
//! the C-order nz x ny x nx (x 3) arrays of results.h5.
struct FluidSnapshot {
  FluidGrid grid;
  std::vector<double> fluid_fraction;     //!< [-]
  std::vector<double> pressure;           //!< p', the pressure without the hydrostatic head of the gas [Pa]
  std::vector<Vec3> velocity;             //!< cell-centred interstitial gas velocity [m/s]
  std::optional<FluidAverages> averages;  //!< with /output/averaging: group /averages of the snapshot file
};

//! Time series: a time column and named columns of doubles, `width` values per sample (1 or 3).
//! Columns keep their declaration order. A sample must give every column.
class Series {
 public:
  struct Column {
    std::string name, units, note;
    std::size_t width = 1;
    std::vector<double> values;  //!< rows x width
  };

  //! Declares a column (before the first sample). `note` is stored as an attribute (e.g. "no fluid").
  void add_column(const std::string& name, const std::string& units, std::size_t width = 1,
                  const std::string& note = "");
  bool has_column(const std::string& name) const;

  //! Starts a sample at `time`; then set() every column once and commit().
  void begin(double time);
  void set(const std::string& name, double value);
  void set(const std::string& name, const Vec3& value);
  //! Ends the sample; RunError if a column was not set.
  void commit();

  std::size_t rows() const noexcept { return time_.size(); }
  const std::vector<double>& time() const noexcept { return time_; }
  const std::vector<Column>& columns() const noexcept { return columns_; }
  //! A column's values (rows x width); RunError if unknown.
  const std::vector<double>& values(const std::string& name) const;
  //! Drops rows from `rows` on.
  void truncate(std::size_t rows);
  //! Replaces the rows with those of `other` (any column order), e.g. the series of a checkpoint.
  //! A column `other` lacks (added by a later build) gets NaN rows and is returned; a column it has
  //! that this series lacks, or one of other units or width, is an InputError naming it.
  std::vector<std::string> assign_rows(const Series& other);

  //! Writes `time` (units s) and every column into `group`; each dataset gets its units and note.
  void write(h5::Group& group) const;
  //! Reads what write() wrote (columns in name order).
  static Series read(const h5::Group& group);

 private:
  Column& column(const std::string& name);
  std::vector<double> time_;
  std::vector<Column> columns_;
  std::vector<bool> staged_;
  bool open_ = false;
};

//! What results.h5 says about the run as a whole.
struct ResultsHeader {
  nlohmann::json case_json;  //!< the fully merged case, stored as the root attribute `case`
  Shape shape;
  double density = 0.0;        //!< [kg/m^3]
  double particle_mass = 0.0;  //!< [kg]
  std::size_t particle_count = 0;
  Vec3 domain{0.15, 0.15, 1.05};   //!< [m]
  std::optional<FluidGrid> fluid;  //!< none: a DEM-only case (no /fluid group, no fluid.xdmf)
};

class ResultsFolder {
 public:
  //! Checks that `dir` can take a new run and creates it with its snapshots/ folder: a folder that
  //! holds a finished run is refused, so is one with an unfinished run (resume it instead) and any
  //! other non-empty folder. Throws InputError.
  static void prepare_new(const std::filesystem::path& dir);

  //! Writes into `dir` (prepared, or an existing run being resumed). Touches no file yet.
  ResultsFolder(std::filesystem::path dir, ResultsHeader header);

  const std::filesystem::path& dir() const noexcept { return dir_; }
  std::filesystem::path path(const char* name) const { return dir_ / name; }
  const ResultsHeader& header() const noexcept { return header_; }

  //! Writes snapshot number particle_snapshot_count() of the particles, sorted by id (atomic).
  void write_particle_snapshot(double time, const ParticleStore& store);
  //! Writes snapshot number fluid_snapshot_count() of the fluid (atomic).
  void write_fluid_snapshot(double time, const FluidSnapshot& fluid);

  //! The deflate level of the snapshots written from now on (0..9; default snapshot_deflate_level),
  //! for measurements: the data read back is the same at every level.
  void set_snapshot_deflate_level(int level);
  int snapshot_deflate_level() const noexcept { return deflate_level_; }

  Series& series() noexcept { return series_; }
  const Series& series() const noexcept { return series_; }
  const std::vector<double>& particle_times() const noexcept { return particle_times_; }
  const std::vector<double>& fluid_times() const noexcept { return fluid_times_; }

  //! Attributes of the /analysis group of results.h5 (e.g. {"mixing_grid": [5, 5, 35]}): numbers,
  //! strings and arrays of numbers become attributes of that type, anything else JSON text.
  void set_analysis_info(nlohmann::json info) { analysis_info_ = std::move(info); }

  //! Rewrites results.h5 and the XDMF sidecars from everything written so far (atomic).
  void publish();

  //! Writes a JSON file of the folder atomically (pretty-printed, shortest round-trip doubles).
  void write_json(const char* name, const nlohmann::json& value) const;

  //! Resume: takes the bookkeeping of a checkpoint (the first snapshots and the series so far) and
  //! deletes the snapshot files written after it, which the resumed run writes again, and the
  //! temporaries (*.tmp) a killed writer left.
  void restore(std::vector<double> particle_times, std::vector<double> fluid_times, Series series);

  //! "snapshots/particles_000012.h5" (relative to the folder).
  static std::string particle_snapshot_name(std::size_t index);
  static std::string fluid_snapshot_name(std::size_t index);

 private:
  void write_xdmf() const;
  void write_constants(h5::Group& particles) const;

  std::filesystem::path dir_;
  ResultsHeader header_;
  Series series_;
  std::vector<double> particle_times_, fluid_times_;
  nlohmann::json analysis_info_ = nlohmann::json::object();
  //! The averages' layout (fields without values), from the fluid snapshots (or, on resume, the last kept one).
  std::optional<FluidAverages> averages_layout_;
  int deflate_level_ = io::snapshot_deflate_level;
};

//! Reads summary.json of a folder, or null if there is none (or it does not parse).
nlohmann::json read_summary(const std::filesystem::path& dir);

}  // namespace fluidbed::io
