#include "io/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/build_info.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/text.hpp"
#include "io/state_file.hpp"

namespace fluidbed::io {

// ---------------------------------------------------------------- Series

void Series::add_column(const std::string& name, const std::string& units, std::size_t width, const std::string& note) {
  if (rows() > 0 || open_) throw RunError("series: column '" + name + "' declared after the first sample");
  if (name == "time" || has_column(name)) throw RunError("series: column '" + name + "' declared twice");
  if (width != 1 && width != 3) throw RunError("series: column '" + name + "' must have width 1 or 3");
  columns_.push_back({name, units, note, width, {}});
}

bool Series::has_column(const std::string& name) const {
  return std::any_of(columns_.begin(), columns_.end(), [&](const Column& c) { return c.name == name; });
}

Series::Column& Series::column(const std::string& name) {
  for (auto& c : columns_)
    if (c.name == name) return c;
  throw RunError("series: no column '" + name + "'");
}

const std::vector<double>& Series::values(const std::string& name) const {
  for (const auto& c : columns_)
    if (c.name == name) return c.values;
  throw RunError("series: no column '" + name + "'");
}

void Series::begin(double time) {
  if (open_) throw RunError("series: sample at t = " + std::to_string(time) + " begun before the last was committed");
  open_ = true;
  time_.push_back(time);
  staged_.assign(columns_.size(), false);
  for (auto& c : columns_) c.values.resize(c.values.size() + c.width, std::numeric_limits<double>::quiet_NaN());
}

void Series::set(const std::string& name, double value) {
  if (!open_) throw RunError("series: set('" + name + "') outside a sample");
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    if (columns_[k].name != name) continue;
    if (columns_[k].width != 1) throw RunError("series: column '" + name + "' takes 3 values");
    columns_[k].values.back() = value;
    staged_[k] = true;
    return;
  }
  throw RunError("series: no column '" + name + "'");
}

void Series::set(const std::string& name, const Vec3& value) {
  if (!open_) throw RunError("series: set('" + name + "') outside a sample");
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    if (columns_[k].name != name) continue;
    if (columns_[k].width != 3) throw RunError("series: column '" + name + "' takes 1 value");
    auto& v = columns_[k].values;
    v[v.size() - 3] = value.x;
    v[v.size() - 2] = value.y;
    v[v.size() - 1] = value.z;
    staged_[k] = true;
    return;
  }
  throw RunError("series: no column '" + name + "'");
}

void Series::commit() {
  if (!open_) throw RunError("series: commit() without begin()");
  for (std::size_t k = 0; k < columns_.size(); ++k)
    if (!staged_[k])
      throw RunError("series: column '" + columns_[k].name + "' not set at t = " + std::to_string(time_.back()));
  open_ = false;
}

void Series::truncate(std::size_t n) {
  if (open_) throw RunError("series: truncate() during a sample");
  if (n >= rows()) return;
  time_.resize(n);
  for (auto& c : columns_) c.values.resize(n * c.width);
}

std::vector<std::string> Series::assign_rows(const Series& other) {
  if (open_) throw RunError("series: assign_rows() during a sample");
  for (const auto& o : other.columns_)
    if (!has_column(o.name)) throw InputError("series: unexpected column '" + o.name + "'");
  std::vector<std::string> missing;
  for (auto& c : columns_) {
    const auto it =
        std::find_if(other.columns_.begin(), other.columns_.end(), [&](const Column& o) { return o.name == c.name; });
    if (it == other.columns_.end()) {  // a column added after the checkpoint's build: unknown before
      c.values.assign(other.rows() * c.width, std::numeric_limits<double>::quiet_NaN());
      missing.push_back(c.name);
      continue;
    }
    if (it->width != c.width || it->units != c.units)
      throw InputError("series: column '" + c.name + "' has width " + std::to_string(it->width) + " and units '" +
                       it->units + "', expected " + std::to_string(c.width) + " and '" + c.units + "'");
    c.values = it->values;
  }
  time_ = other.time_;
  return missing;
}

void Series::write(h5::Group& group) const {
  if (open_) throw RunError("series: written during a sample");
  group.write_dataset<double>("time", {rows()}, time_, "s");
  for (const auto& c : columns_) {
    const h5::Dims dims = c.width == 1 ? h5::Dims{rows()} : h5::Dims{rows(), c.width};
    h5::Dataset ds = group.write_dataset<double>(c.name, dims, c.values, c.units);
    if (!c.note.empty()) ds.set_attribute("note", c.note);
  }
}

Series Series::read(const h5::Group& group) {
  Series s;
  s.time_ = group.read_dataset<double>("time");
  for (const std::string& name : group.children()) {
    if (name == "time" || !group.has_dataset(name)) continue;
    h5::Dataset ds = group.open_dataset(name);
    const h5::Dims dims = ds.shape();
    if (dims.empty() || dims[0] != s.time_.size() || (dims.size() == 2 && dims[1] != 3) || dims.size() > 2)
      throw InputError(ds.where() + ": expected " + std::to_string(s.time_.size()) + " rows of 1 or 3 values");
    Column c{name, ds.units(), ds.has_attribute("note") ? ds.string_attribute("note") : "", dims.size() == 2 ? 3u : 1u,
             ds.read<double>()};
    s.columns_.push_back(std::move(c));
  }
  return s;
}

// ---------------------------------------------------------------- ResultsFolder

namespace {

std::string indexed_name(const char* stem, std::size_t index) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s/%s_%06zu.h5", names::snapshots, stem, index);
  return buf;
}

void set_json_attribute(h5::Object& obj, const std::string& key, const nlohmann::json& v) {
  if (v.is_number_integer()) {
    obj.set_attribute(key, v.get<std::int64_t>());
  } else if (v.is_number()) {
    obj.set_attribute(key, v.get<double>());
  } else if (v.is_string()) {
    obj.set_attribute(key, v.get<std::string>());
  } else if (v.is_array() && !v.empty() &&
             std::all_of(v.begin(), v.end(), [](const auto& x) { return x.is_number_integer(); })) {
    obj.set_attribute(key, v.get<std::vector<std::int64_t>>());
  } else if (v.is_array() && !v.empty() &&
             std::all_of(v.begin(), v.end(), [](const auto& x) { return x.is_number(); })) {
    obj.set_attribute(key, v.get<std::vector<double>>());
  } else {
    obj.set_attribute(key, v.dump());
  }
}

}  // namespace

std::string ResultsFolder::particle_snapshot_name(std::size_t index) { return indexed_name("particles", index); }
std::string ResultsFolder::fluid_snapshot_name(std::size_t index) { return indexed_name("fluid", index); }

void ResultsFolder::prepare_new(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw InputError(dir.string() + ": exists and is not a folder; choose another --out");
    const nlohmann::json summary = read_summary(dir);
    if (summary.is_object() && summary.value("status", "") == "finished")
      throw InputError(dir.string() + ": holds a finished run; choose another --out or remove the folder");
    if (fs::exists(dir / names::checkpoint, ec))
      throw InputError(dir.string() + ": holds an unfinished run; continue it with `fluidbed run --resume " +
                       dir.string() + "` or remove the folder");
    // A folder with nothing but an empty snapshots/ (a run that never started) is reused.
    bool empty = true;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      empty = empty && entry.path().filename() == names::snapshots && fs::is_directory(entry.path(), ec) &&
              fs::is_empty(entry.path(), ec);
    if (!empty) throw InputError(dir.string() + ": exists and is not empty; choose another --out or remove the folder");
  }
  fs::create_directories(dir / names::snapshots, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the results folder: " + ec.message());
}

ResultsFolder::ResultsFolder(std::filesystem::path dir, ResultsHeader header)
    : dir_(std::move(dir)), header_(std::move(header)) {}

void ResultsFolder::set_snapshot_deflate_level(int level) {
  if (level < 0 || level > 9) throw RunError("results: deflate level " + std::to_string(level) + " is not in 0..9");
  deflate_level_ = level;
}

void ResultsFolder::write_particle_snapshot(double time, const ParticleStore& store) {
  const std::size_t n = store.size();
  if (n != header_.particle_count)
    throw RunError("results: snapshot with " + std::to_string(n) + " particles in a run of " +
                   std::to_string(header_.particle_count));
  // Output is always in id order (the engine re-sorts the store by cell).
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return store.id[a] < store.id[b]; });
  auto gather3 = [&](const std::vector<Vec3>& v) {
    std::vector<Vec3> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = v[order[k]];
    return out;
  };
  std::vector<std::int64_t> id(n);
  std::vector<std::uint8_t> colour(n);
  for (std::size_t k = 0; k < n; ++k) {
    id[k] = store.id[order[k]];
    colour[k] = store.colour[order[k]];
  }
  const std::size_t index = particle_times_.size();
  h5::write_atomically(dir_ / particle_snapshot_name(index), [&](h5::File& f) {
    f.set_attribute("format", "fluidbed particle snapshot");
    f.set_attribute("time", time);
    f.set_attribute("index", static_cast<std::int64_t>(index));
    const int z = deflate_level_;
    f.write_compressed<std::int64_t>("id", {n}, id, "1", z);
    f.write_compressed<std::uint8_t>("colour", {n}, colour, "1", z);
    f.write_compressed<double>("position", {n, 3}, h5::as_doubles(gather3(store.position)), "m", z);
    f.write_compressed<double>("velocity", {n, 3}, h5::as_doubles(gather3(store.velocity)), "m/s", z);
    if (store.omega.size() == n)
      f.write_compressed<double>("omega", {n, 3}, h5::as_doubles(gather3(store.omega)), "rad/s", z);
    if (header_.shape.is_rod()) f.write_compressed<double>("axis", {n, 3}, h5::as_doubles(gather3(store.axis)), "1", z);
  });
  particle_times_.push_back(time);
}

void ResultsFolder::write_fluid_snapshot(double time, const FluidSnapshot& fluid) {
  if (!header_.fluid) throw RunError("results: fluid snapshot in a run without fluid");
  const FluidGrid& g = *header_.fluid;
  const std::size_t cells = g.cell_count();
  if (fluid.grid.cells != g.cells || fluid.fluid_fraction.size() != cells || fluid.pressure.size() != cells ||
      fluid.velocity.size() != cells)
    throw RunError("results: fluid snapshot does not match the grid " + std::to_string(g.cells[0]) + " x " +
                   std::to_string(g.cells[1]) + " x " + std::to_string(g.cells[2]));
  const h5::Dims dims{static_cast<hsize_t>(g.cells[2]), static_cast<hsize_t>(g.cells[1]),
                      static_cast<hsize_t>(g.cells[0])};
  if (fluid.averages)
    for (const CellField& field : fluid.averages->fields)
      if ((field.width != 1 && field.width != 3) || field.values.size() != field.width * cells)
        throw RunError("results: average '" + field.name + "' does not match the grid");
  const std::size_t index = fluid_times_.size();
  h5::write_atomically(dir_ / fluid_snapshot_name(index), [&](h5::File& f) {
    f.set_attribute("format", "fluidbed fluid snapshot");
    f.set_attribute("time", time);
    f.set_attribute("index", static_cast<std::int64_t>(index));
    const int z = deflate_level_;
    f.write_compressed<double>("fluid_fraction", dims, fluid.fluid_fraction, "1", z);
    f.write_compressed<double>("pressure", dims, fluid.pressure, "Pa", z);
    f.write_compressed<double>("velocity", {dims[0], dims[1], dims[2], 3}, h5::as_doubles(fluid.velocity), "m/s", z);
    if (fluid.averages) {
      const FluidAverages& a = *fluid.averages;
      h5::Group g = f.create_group("averages");
      g.set_attribute("start", a.start);
      g.set_attribute("interval", a.interval);
      const std::int64_t samples = a.samples;
      g.write_dataset<std::int64_t>("samples", {}, std::span<const std::int64_t>(&samples, 1), "1");
      for (const CellField& field : a.fields) {
        h5::Dims d = dims;
        if (field.width == 3) d.push_back(3);
        h5::Dataset ds = g.write_compressed<double>(field.name, d, field.values, field.units, z);
        if (!field.note.empty()) ds.set_attribute("note", field.note);
      }
    }
  });
  if (fluid.averages) {
    FluidAverages layout = *fluid.averages;
    for (CellField& field : layout.fields) field.values.clear();
    averages_layout_ = std::move(layout);
  }
  fluid_times_.push_back(time);
}

void ResultsFolder::publish() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = header_.particle_count;
  h5::write_atomically(dir_ / names::results, [&](h5::File& f) {
    f.set_attribute("format", results_format);
    f.set_attribute("format_version", results_version);
    f.set_attribute("fluidbed_version", build_info::version);
    f.set_attribute("case", header_.case_json.dump());

    h5::Group p = f.create_group("particles");
    p.set_attribute("shape", shape_name(header_.shape.kind));
    p.set_attribute("diameter", header_.shape.diameter);
    p.set_attribute("length", header_.shape.length);
    p.set_attribute("density", header_.density);
    p.set_attribute("mass", header_.particle_mass);
    p.set_attribute("count", static_cast<std::int64_t>(n));
    p.set_attribute("domain_size", std::vector<double>{header_.domain.x, header_.domain.y, header_.domain.z});
    p.write_dataset<double>("time", {particle_times_.size()}, particle_times_, "s");
    std::vector<std::string> files;
    for (std::size_t t = 0; t < particle_times_.size(); ++t) files.push_back(particle_snapshot_name(t));
    p.create_stacked<std::int64_t>("id", {n}, files, "id", "1", -1);
    p.create_stacked<std::uint8_t>("colour", {n}, files, "colour", "1", 255);
    p.create_stacked<double>("position", {n, 3}, files, "position", "m", nan);
    p.create_stacked<double>("velocity", {n, 3}, files, "velocity", "m/s", nan);
    p.create_stacked<double>("omega", {n, 3}, files, "omega", "rad/s", nan);
    if (header_.shape.is_rod()) p.create_stacked<double>("axis", {n, 3}, files, "axis", "1", nan);
    write_constants(p);

    if (header_.fluid) {
      const FluidGrid& g = *header_.fluid;
      h5::Group fl = f.create_group("fluid");
      fl.set_attribute("cells", std::vector<std::int64_t>{g.cells[0], g.cells[1], g.cells[2]});
      fl.set_attribute("origin", std::vector<double>{g.origin.x, g.origin.y, g.origin.z});
      fl.set_attribute("cell_size", std::vector<double>{g.cell_size.x, g.cell_size.y, g.cell_size.z});
      fl.write_dataset<double>("time", {fluid_times_.size()}, fluid_times_, "s");
      std::vector<std::string> ffiles;
      for (std::size_t t = 0; t < fluid_times_.size(); ++t) ffiles.push_back(fluid_snapshot_name(t));
      const h5::Dims dims{static_cast<hsize_t>(g.cells[2]), static_cast<hsize_t>(g.cells[1]),
                          static_cast<hsize_t>(g.cells[0])};
      fl.create_stacked<double>("fluid_fraction", dims, ffiles, "fluid_fraction", "1", nan);
      fl.create_stacked<double>("pressure", dims, ffiles, "pressure", "Pa", nan);
      fl.create_stacked<double>("velocity", {dims[0], dims[1], dims[2], 3}, ffiles, "velocity", "m/s", nan);
      if (averages_layout_) {
        // The running means at the fluid snapshot times (/output/averaging).
        const FluidAverages& a = *averages_layout_;
        h5::Group av = f.create_group("averages");
        av.set_attribute("start", a.start);
        av.set_attribute("interval", a.interval);
        av.write_dataset<double>("time", {fluid_times_.size()}, fluid_times_, "s");
        av.create_stacked<std::int64_t>("samples", {}, ffiles, "averages/samples", "1", -1);
        for (const CellField& field : a.fields) {
          h5::Dims d = dims;
          if (field.width == 3) d.push_back(3);
          h5::Dataset ds = av.create_stacked<double>(field.name, d, ffiles, "averages/" + field.name, field.units, nan);
          if (!field.note.empty()) ds.set_attribute("note", field.note);
        }
      }
    }

    h5::Group s = f.create_group("series");
    series_.write(s);

    h5::Group a = f.create_group("analysis");
    for (const auto& [key, value] : analysis_info_.items()) set_json_attribute(a, key, value);
  });
  write_xdmf();
}

void ResultsFolder::write_constants(h5::Group& particles) const {
  // The per-particle constants of the monodisperse store, one dataset each that every time step of
  // particles.xdmf points at (docs/outputs.md, ParaView): the vertex list of the Polyvertex
  // topology, so that ParaView makes one vertex cell per particle, and the glyph sizes. diameter
  // and length are stored as fill values (no data in the file).
  const std::size_t n = header_.particle_count;
  const Shape& shape = header_.shape;
  h5::Group c = particles.create_group("constant");
  std::vector<std::int64_t> vertex(n);
  for (std::size_t k = 0; k < n; ++k) vertex[k] = static_cast<std::int64_t>(k);
  c.write_compressed<std::int64_t>("vertex", {n}, vertex, "1", io::snapshot_deflate_level);
  c.create_constant<double>("diameter", {n}, shape.diameter, "m");
  if (!shape.is_rod()) return;
  c.create_constant<double>("length", {n}, shape.length, "m");
  std::vector<double> scale(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    scale[3 * k] = shape.length;
    scale[3 * k + 1] = shape.diameter;
    scale[3 * k + 2] = shape.diameter;
  }
  h5::Dataset ds = c.write_compressed<double>("glyph_scale", {n, 3}, scale, "m", io::snapshot_deflate_level);
  ds.set_attribute("note", "(length, diameter, diameter) of each rod: ParaView Glyph scale array, scale by components");
}

void ResultsFolder::write_xdmf() const {
  const std::size_t n = header_.particle_count;
  auto item = [](const std::string& dims, const char* type, int precision, const std::string& ref) {
    return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" +
           std::to_string(precision) + "\" Format=\"HDF\">" + ref + "</DataItem>";
  };
  {
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const std::string ns = std::to_string(n), n3 = ns + " 3";
    // The constants of /particles/constant in results.h5, the same datasets at every time step.
    const std::string constants = std::string(names::results) + ":/particles/constant/";
    std::string constant_attributes = "    <Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">" +
                                      item(ns, "Float", 8, constants + "diameter") + "</Attribute>\n";
    if (header_.shape.is_rod())
      constant_attributes += "    <Attribute Name=\"length\" AttributeType=\"Scalar\" Center=\"Node\">" +
                             item(ns, "Float", 8, constants + "length") + "</Attribute>\n" +
                             "    <Attribute Name=\"glyph_scale\" AttributeType=\"Vector\" Center=\"Node\">" +
                             item(n3, "Float", 8, constants + "glyph_scale") + "</Attribute>\n";
    for (std::size_t t = 0; t < particle_times_.size(); ++t) {
      const std::string file = particle_snapshot_name(t);
      x << "   <Grid Name=\"particles_" << t << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << json_number_text(particle_times_[t]) << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">"
        << item(ns, "Int", 8, constants + "vertex") << "</Topology>\n"
        << "    <Geometry GeometryType=\"XYZ\">" << item(n3, "Float", 8, file + ":/position") << "</Geometry>\n"
        << constant_attributes << "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">"
        << item(ns, "Int", 8, file + ":/id") << "</Attribute>\n"
        << "    <Attribute Name=\"colour\" AttributeType=\"Scalar\" Center=\"Node\">"
        << item(ns, "UChar", 1, file + ":/colour") << "</Attribute>\n"
        << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
        << item(n3, "Float", 8, file + ":/velocity") << "</Attribute>\n"
        << "    <Attribute Name=\"omega\" AttributeType=\"Vector\" Center=\"Node\">"
        << item(n3, "Float", 8, file + ":/omega") << "</Attribute>\n";
      if (header_.shape.is_rod())
        x << "    <Attribute Name=\"axis\" AttributeType=\"Vector\" Center=\"Node\">"
          << item(n3, "Float", 8, file + ":/axis") << "</Attribute>\n";
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    write_file_atomically(dir_ / names::particles_xdmf, x.str());
  }
  if (!header_.fluid) return;
  const FluidGrid& g = *header_.fluid;
  std::ostringstream x;
  const std::string cells =
      std::to_string(g.cells[2]) + " " + std::to_string(g.cells[1]) + " " + std::to_string(g.cells[0]);
  const std::string nodes =
      std::to_string(g.cells[2] + 1) + " " + std::to_string(g.cells[1] + 1) + " " + std::to_string(g.cells[0] + 1);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t t = 0; t < fluid_times_.size(); ++t) {
    const std::string file = fluid_snapshot_name(t);
    // CoRectMesh values are listed slowest axis first: z, y, x.
    x << "   <Grid Name=\"fluid_" << t << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << json_number_text(fluid_times_[t]) << "\"/>\n"
      << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nodes << "\"/>\n"
      << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">"
      << json_number_text(g.origin.z) << " " << json_number_text(g.origin.y) << " " << json_number_text(g.origin.x)
      << "</DataItem>\n"
      << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">"
      << json_number_text(g.cell_size.z) << " " << json_number_text(g.cell_size.y) << " "
      << json_number_text(g.cell_size.x) << "</DataItem>\n    </Geometry>\n"
      << "    <Attribute Name=\"fluid_fraction\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << item(cells, "Float", 8, file + ":/fluid_fraction") << "</Attribute>\n"
      << "    <Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << item(cells, "Float", 8, file + ":/pressure") << "</Attribute>\n"
      << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">"
      << item(cells + " 3", "Float", 8, file + ":/velocity") << "</Attribute>\n";
    if (averages_layout_)
      for (const CellField& field : averages_layout_->fields)
        x << "    <Attribute Name=\"mean_" << field.name << "\" AttributeType=\""
          << (field.width == 3 ? "Vector" : "Scalar") << "\" Center=\"Cell\">"
          << item(field.width == 3 ? cells + " 3" : cells, "Float", 8, file + ":/averages/" + field.name)
          << "</Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_file_atomically(dir_ / names::fluid_xdmf, x.str());
}

void ResultsFolder::write_json(const char* name, const nlohmann::json& value) const {
  write_file_atomically(dir_ / name, value.dump(2) + "\n");
}

void ResultsFolder::restore(std::vector<double> particle_times, std::vector<double> fluid_times, Series series) {
  namespace fs = std::filesystem;
  particle_times_ = std::move(particle_times);
  fluid_times_ = std::move(fluid_times);
  series_ = std::move(series);
  // Snapshots after the checkpoint (and temporaries of a killed writer) are written again.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir_, ec))
    if (entry.path().extension() == ".tmp") fs::remove(entry.path(), ec);
  for (const auto& entry : fs::directory_iterator(dir_ / names::snapshots, ec)) {
    const std::string name = entry.path().filename().string();
    std::size_t index = 0;
    char stem[16] = {};
    const bool is_tmp = name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0;
    if (std::sscanf(name.c_str(), "%15[a-z]_%zu.h5", stem, &index) != 2) continue;
    const std::string s = stem;
    const bool stale = is_tmp || (s == "particles" && index >= particle_times_.size()) ||
                       (s == "fluid" && index >= fluid_times_.size());
    if (stale) fs::remove(entry.path(), ec);
  }
  // The averages' layout, from the last fluid snapshot kept.
  averages_layout_.reset();
  if (!fluid_times_.empty()) {
    const fs::path last = dir_ / fluid_snapshot_name(fluid_times_.size() - 1);
    if (h5::is_hdf5(last)) {
      h5::File f = h5::File::open(last);
      if (f.has_group("averages")) {
        const h5::Group g = f.open_group("averages");
        FluidAverages a;
        a.start = g.double_attribute("start");
        a.interval = g.double_attribute("interval");
        for (const std::string& name : g.children()) {
          if (name == "samples" || !g.has_dataset(name)) continue;
          const h5::Dataset ds = g.open_dataset(name);
          a.fields.push_back({name,
                              ds.units(),
                              ds.has_attribute("note") ? ds.string_attribute("note") : "",
                              ds.rank() == 4 ? 3u : 1u,
                              {}});
        }
        averages_layout_ = std::move(a);
      }
    }
  }
}

nlohmann::json read_summary(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(dir / names::summary, ec)) return nullptr;
  try {
    return nlohmann::json::parse(read_text_file(dir / names::summary));
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace fluidbed::io
