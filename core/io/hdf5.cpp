#include "io/hdf5.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <mutex>

#include "common/errors.hpp"

namespace fluidbed::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; we report one line instead.
void quiet_hdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

// The most specific message on the HDF5 error stack (walked from the innermost call outwards).
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
        auto* out = static_cast<std::string*>(data);
        if (n == 0 && err->desc) *out = err->desc;
        return 0;
      },
      &reason);
  return reason.empty() ? std::string("HDF5 call failed") : reason;
}

[[noreturn]] void fail_write(const std::string& where, const std::string& what) {
  throw RunError(where + ": " + what + " (" + hdf5_reason() + ")");
}
[[noreturn]] void fail_read(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what + " (" + hdf5_reason() + ")");
}

template <Element T>
hid_t native_type() {
  if constexpr (std::same_as<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::same_as<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::same_as<T, std::int32_t>) return H5T_NATIVE_INT32;
  if constexpr (std::same_as<T, std::uint8_t>) return H5T_NATIVE_UINT8;
}

// Little-endian storage types, so files are the same on every machine.
template <Element T>
hid_t file_type() {
  if constexpr (std::same_as<T, double>) return H5T_IEEE_F64LE;
  if constexpr (std::same_as<T, std::int64_t>) return H5T_STD_I64LE;
  if constexpr (std::same_as<T, std::int32_t>) return H5T_STD_I32LE;
  if constexpr (std::same_as<T, std::uint8_t>) return H5T_STD_U8LE;
}

std::string child_name(const std::string& parent, const std::string& name) {
  if (parent.empty() || parent.back() == '/') return parent + name;
  return parent + "/" + name;
}

std::string file_label(const std::string& where) { return where.substr(0, where.rfind(':')); }
std::string object_name(const std::string& where) { return where.substr(where.rfind(':') + 1); }

Handle vlen_string_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

hsize_t element_count(const Dims& dims) {
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

std::string dims_text(const Dims& dims) {
  std::string s;
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return dims.empty() ? std::string("scalar") : s;
}

Dims space_dims(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  Dims dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

Handle open_attribute(const Object& obj, const std::string& name) {
  Handle attr(H5Aopen(obj.id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) throw InputError(obj.where() + ": no attribute '" + name + "'");
  return attr;
}

template <class T>
std::vector<T> read_numeric_attribute(const Object& obj, const std::string& name, hid_t mem_type) {
  Handle attr = open_attribute(obj, name);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    throw InputError(obj.where() + ": attribute '" + name + "' is not a number");
  Handle space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<T> out(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (!out.empty() && H5Aread(attr.get(), mem_type, out.data()) < 0)
    fail_read(obj.where(), "cannot read attribute '" + name + "'");
  return out;
}

template <class T>
void write_numeric_attribute(Object& obj, const std::string& name, const T* data, hsize_t n, bool scalar,
                             hid_t mem_type, hid_t stored_type) {
  if (H5Aexists(obj.id(), name.c_str()) > 0 && H5Adelete(obj.id(), name.c_str()) < 0)
    fail_write(obj.where(), "cannot replace attribute '" + name + "'");
  // An empty list is an attribute with a null dataspace: nothing to write, and it reads back empty.
  const bool empty = !scalar && n == 0;
  Handle space(scalar ? H5Screate(H5S_SCALAR) : (empty ? H5Screate(H5S_NULL) : H5Screate_simple(1, &n, nullptr)),
               H5Sclose);
  Handle attr(H5Acreate2(obj.id(), name.c_str(), stored_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || (!empty && H5Awrite(attr.get(), mem_type, data) < 0))
    fail_write(obj.where(), "cannot write attribute '" + name + "'");
}

// File access: strong close degree, so that closing the file closes every object in it and a
// rename after close() is safe.
// Files are created in the HDF5 1.10 format (which virtual datasets need anyway): a dataset stored
// as one compressed chunk then has the single-chunk index instead of a B-tree of a few KiB, which
// would make a compressed snapshot of a small bed larger than an uncompressed one.
Handle file_access(bool create = false) {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  if (create) H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110);
  return fapl;
}

}  // namespace

// ---------------------------------------------------------------- Handle

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    closer_ = other.closer_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::reset() noexcept {
  if (id_ >= 0 && closer_) closer_(id_);
  id_ = H5I_INVALID_HID;
}

// ---------------------------------------------------------------- Object attributes

bool Object::has_attribute(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

std::vector<std::string> Object::attribute_names() const {
  std::vector<std::string> names;
  H5Aiterate2(
      id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &names);
  std::sort(names.begin(), names.end());
  return names;
}

void Object::set_attribute(const std::string& name, std::string_view value) {
  if (H5Aexists(id(), name.c_str()) > 0 && H5Adelete(id(), name.c_str()) < 0)
    fail_write(where(), "cannot replace attribute '" + name + "'");
  Handle type = vlen_string_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const std::string text(value);
  const char* ptr = text.c_str();
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), &ptr) < 0)
    fail_write(where(), "cannot write attribute '" + name + "'");
}

void Object::set_attribute(const std::string& name, double value) {
  write_numeric_attribute(*this, name, &value, 1, true, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
}
void Object::set_attribute(const std::string& name, std::int64_t value) {
  write_numeric_attribute(*this, name, &value, 1, true, H5T_NATIVE_INT64, H5T_STD_I64LE);
}
void Object::set_attribute(const std::string& name, const std::vector<double>& values) {
  write_numeric_attribute(*this, name, values.data(), values.size(), false, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
}
void Object::set_attribute(const std::string& name, const std::vector<std::int64_t>& values) {
  write_numeric_attribute(*this, name, values.data(), values.size(), false, H5T_NATIVE_INT64, H5T_STD_I64LE);
}

std::string Object::string_attribute(const std::string& name) const {
  Handle attr = open_attribute(*this, name);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) throw InputError(where() + ": attribute '" + name + "' is not a string");
  Handle space(H5Aget_space(attr.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    throw InputError(where() + ": attribute '" + name + "' is not a single string");
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    char* ptr = nullptr;
    if (H5Aread(attr.get(), mem.get(), &ptr) < 0) fail_read(where(), "cannot read attribute '" + name + "'");
    std::string out = ptr ? ptr : "";
    H5free_memory(ptr);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string buffer(size + 1, '\0');
  Handle mem(H5Tcopy(type.get()), H5Tclose);
  if (H5Aread(attr.get(), mem.get(), buffer.data()) < 0) fail_read(where(), "cannot read attribute '" + name + "'");
  buffer.resize(std::min(buffer.find('\0'), size));
  return buffer;
}

double Object::double_attribute(const std::string& name) const {
  const auto v = read_numeric_attribute<double>(*this, name, H5T_NATIVE_DOUBLE);
  if (v.size() != 1) throw InputError(where() + ": attribute '" + name + "' is not a single number");
  return v[0];
}

std::int64_t Object::int_attribute(const std::string& name) const {
  Handle attr = open_attribute(*this, name);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER)
    throw InputError(where() + ": attribute '" + name + "' is not an integer");
  const auto v = read_numeric_attribute<std::int64_t>(*this, name, H5T_NATIVE_INT64);
  if (v.size() != 1) throw InputError(where() + ": attribute '" + name + "' is not a single integer");
  return v[0];
}

std::vector<double> Object::doubles_attribute(const std::string& name) const {
  return read_numeric_attribute<double>(*this, name, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> Object::ints_attribute(const std::string& name) const {
  return read_numeric_attribute<std::int64_t>(*this, name, H5T_NATIVE_INT64);
}

// ---------------------------------------------------------------- Dataset

Dims Dataset::shape() const {
  Handle space(H5Dget_space(id()), H5Sclose);
  return space_dims(space.get());
}

hsize_t Dataset::rows() const {
  const Dims d = shape();
  return d.empty() ? 1 : d[0];
}

std::size_t Dataset::row_size() const {
  const Dims d = shape();
  if (d.empty()) return 1;
  return static_cast<std::size_t>(element_count(Dims(d.begin() + 1, d.end())));
}

bool Dataset::extendible() const {
  Handle space(H5Dget_space(id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank <= 0) return false;
  Dims dims(static_cast<std::size_t>(rank)), maxdims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), maxdims.data());
  return maxdims[0] == H5S_UNLIMITED;
}

std::string Dataset::element_name() const {
  Handle type(H5Dget_type(id()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  if (cls == H5T_FLOAT && size == 8) return "double";
  if (cls == H5T_INTEGER) {
    const bool is_signed = H5Tget_sign(type.get()) == H5T_SGN_2;
    if (is_signed && size == 8) return "int64";
    if (is_signed && size == 4) return "int32";
    if (!is_signed && size == 1) return "uint8";
  }
  return "other";
}

template <Element T>
void Dataset::write(std::span<const T> data) {
  const Dims dims = shape();
  if (data.size() != element_count(dims))
    throw RunError(where() + ": writing " + std::to_string(data.size()) + " values into a dataset of shape " +
                   dims_text(dims));
  if (data.empty()) return;
  if (H5Dwrite(id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail_write(where(), "write failed");
}

template <Element T>
void Dataset::append(std::span<const T> data) {
  Dims dims = shape();
  if (!extendible()) throw RunError(where() + ": append to a dataset that is not extendible");
  const std::size_t row = row_size();
  if (row == 0 || data.size() % row != 0)
    throw RunError(where() + ": appending " + std::to_string(data.size()) + " values to rows of " +
                   std::to_string(row));
  const hsize_t count = data.size() / row;
  if (count == 0) return;
  const hsize_t first = dims[0];
  dims[0] += count;
  if (H5Dset_extent(id(), dims.data()) < 0) fail_write(where(), "cannot extend");
  Handle file_space(H5Dget_space(id()), H5Sclose);
  Dims start(dims.size(), 0), block = dims;
  start[0] = first;
  block[0] = count;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr);
  const hsize_t n = data.size();
  Handle mem_space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (H5Dwrite(id(), native_type<T>(), mem_space.get(), file_space.get(), H5P_DEFAULT, data.data()) < 0)
    fail_write(where(), "append failed");
}

void Dataset::set_rows(hsize_t rows) {
  Dims dims = shape();
  if (!extendible()) throw RunError(where() + ": cannot resize a dataset that is not extendible");
  dims[0] = rows;
  if (H5Dset_extent(id(), dims.data()) < 0) fail_write(where(), "cannot resize to " + std::to_string(rows) + " rows");
}

template <Element T>
std::vector<T> Dataset::read() const {
  Handle type(H5Dget_type(id()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) throw InputError(where() + ": not a numeric dataset");
  std::vector<T> out(static_cast<std::size_t>(element_count(shape())));
  if (!out.empty() && H5Dread(id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail_read(where(), "read failed");
  return out;
}

template <Element T>
std::vector<T> Dataset::read_rows(hsize_t first, hsize_t count) const {
  Dims dims = shape();
  if (dims.empty()) throw InputError(where() + ": a scalar dataset has no rows");
  if (first + count > dims[0])
    throw InputError(where() + ": rows " + std::to_string(first) + ".." + std::to_string(first + count) +
                     " requested, the dataset has " + std::to_string(dims[0]));
  Handle type(H5Dget_type(id()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) throw InputError(where() + ": not a numeric dataset");
  Dims start(dims.size(), 0), block = dims;
  start[0] = first;
  block[0] = count;
  std::vector<T> out(static_cast<std::size_t>(element_count(block)));
  if (out.empty()) return out;
  Handle file_space(H5Dget_space(id()), H5Sclose);
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr);
  const hsize_t n = out.size();
  Handle mem_space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (H5Dread(id(), native_type<T>(), mem_space.get(), file_space.get(), H5P_DEFAULT, out.data()) < 0)
    fail_read(where(), "read failed");
  return out;
}

// ---------------------------------------------------------------- Group

bool Group::contains(const std::string& name) const {
  // Check each path component, as H5Lexists requires the parents to exist.
  std::string path;
  std::size_t pos = 0;
  while (pos <= name.size()) {
    const std::size_t next = name.find('/', pos);
    const std::string part = name.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
    if (!part.empty()) {
      path = path.empty() ? part : path + "/" + part;
      if (H5Lexists(id(), path.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return !path.empty();
}

static H5O_type_t object_type(hid_t loc, const std::string& name) {
  H5O_info_t info;
  if (H5Oget_info_by_name(loc, name.c_str(), &info, H5P_DEFAULT) < 0) return H5O_TYPE_UNKNOWN;
  return info.type;
}

bool Group::has_group(const std::string& name) const {
  return contains(name) && object_type(id(), name) == H5O_TYPE_GROUP;
}
bool Group::has_dataset(const std::string& name) const {
  return contains(name) && object_type(id(), name) == H5O_TYPE_DATASET;
}

std::vector<std::string> Group::children() const {
  std::vector<std::string> names;
  H5Literate(
      id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &names);
  std::sort(names.begin(), names.end());
  return names;
}

Group Group::create_group(const std::string& name) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle g(H5Gcreate2(id(), name.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  if (!g.valid()) fail_write(w, "cannot create group");
  return Group(std::move(g), w);
}

Group Group::open_group(const std::string& name) const {
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  if (!has_group(name)) throw InputError(w + ": no such group");
  Handle g(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail_read(w, "cannot open group");
  return Group(std::move(g), w);
}

Group Group::require_group(const std::string& name) { return has_group(name) ? open_group(name) : create_group(name); }

template <Element T>
Dataset Group::create_dataset(const std::string& name, const Dims& shape, std::string_view units) {
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  Handle space(
      shape.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
      H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), file_type<T>(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail_write(w, "cannot create dataset");
  Dataset ds(std::move(d), w);
  ds.set_attribute("units", units);
  return ds;
}

template <Element T>
Dataset Group::create_extendible(const std::string& name, const Dims& row_shape, std::string_view units,
                                 hsize_t chunk_rows) {
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  Dims dims{0}, maxdims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (hsize_t d : row_shape) {
    dims.push_back(d);
    maxdims.push_back(d == 0 ? H5S_UNLIMITED : d);  // a chunk dimension must be >= 1
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), file_type<T>(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail_write(w, "cannot create extendible dataset");
  Dataset ds(std::move(d), w);
  ds.set_attribute("units", units);
  return ds;
}

template <Element T>
Dataset Group::create_stacked(const std::string& name, const Dims& row_shape, const std::vector<std::string>& files,
                              const std::string& source, std::string_view units, T fill) {
  if (files.empty())
    return create_dataset<T>(
        name,
        [&] {
          Dims d{0};
          d.insert(d.end(), row_shape.begin(), row_shape.end());
          return d;
        }(),
        units);
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  Dims dims{files.size()};
  dims.insert(dims.end(), row_shape.begin(), row_shape.end());
  Handle vspace(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle src_space(row_shape.empty() ? H5Screate(H5S_SCALAR)
                                     : H5Screate_simple(static_cast<int>(row_shape.size()), row_shape.data(), nullptr),
                   H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_fill_value(dcpl.get(), native_type<T>(), &fill);
  Dims start(dims.size(), 0), count = dims;
  count[0] = 1;
  for (std::size_t t = 0; t < files.size(); ++t) {
    start[0] = t;
    H5Sselect_hyperslab(vspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    if (H5Pset_virtual(dcpl.get(), vspace.get(), files[t].c_str(), source.c_str(), src_space.get()) < 0)
      fail_write(w, "cannot map row " + std::to_string(t) + " to " + files[t] + ":" + source);
  }
  H5Sselect_all(vspace.get());
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), file_type<T>(), vspace.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail_write(w, "cannot create virtual dataset");
  Dataset ds(std::move(d), w);
  ds.set_attribute("units", units);
  return ds;
}

bool Group::is_virtual(const std::string& name) const {
  Dataset ds = open_dataset(name);
  Handle dcpl(H5Dget_create_plist(ds.id()), H5Pclose);
  return H5Pget_layout(dcpl.get()) == H5D_VIRTUAL;
}

Dataset Group::open_dataset(const std::string& name) const {
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  if (!has_dataset(name)) throw InputError(w + ": no such dataset");
  Handle d(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail_read(w, "cannot open dataset");
  return Dataset(std::move(d), w);
}

template <Element T>
Dataset Group::write_dataset(const std::string& name, const Dims& shape, std::span<const T> data,
                             std::string_view units) {
  Dataset ds = create_dataset<T>(name, shape, units);
  ds.write(data);
  return ds;
}

template <Element T>
Dataset Group::write_compressed(const std::string& name, const Dims& shape, std::span<const T> data,
                                std::string_view units, int deflate_level) {
  if (deflate_level <= 0 || shape.empty() || element_count(shape) == 0)
    return write_dataset<T>(name, shape, data, units);
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  if (deflate_level > 9) throw RunError(w + ": deflate level " + std::to_string(deflate_level) + " is not in 0..9");
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0 || H5Zfilter_avail(H5Z_FILTER_SHUFFLE) <= 0)
    throw RunError(w + ": this HDF5 library has no deflate (zlib) or shuffle filter");
  if (data.size() != element_count(shape))
    throw RunError(w + ": writing " + std::to_string(data.size()) + " values into a dataset of shape " +
                   dims_text(shape));
  // One chunk for the whole dataset (a snapshot is read whole), cut along the first dimension
  // where it would pass 16 MiB.
  Dims chunk = shape;
  const hsize_t row_bytes = element_count(Dims(shape.begin() + 1, shape.end())) * sizeof(T);
  chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(shape[0], (hsize_t{16} << 20) / std::max<hsize_t>(row_bytes, 1)));
  Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0 || H5Pset_shuffle(dcpl.get()) < 0 ||
      H5Pset_deflate(dcpl.get(), static_cast<unsigned>(deflate_level)) < 0)
    fail_write(w, "cannot set the shuffle and deflate filters");
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), file_type<T>(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail_write(w, "cannot create compressed dataset");
  Dataset ds(std::move(d), w);
  ds.set_attribute("units", units);
  ds.write(data);
  return ds;
}

template <Element T>
Dataset Group::create_constant(const std::string& name, const Dims& shape, T value, std::string_view units) {
  const std::string w = file_label(where()) + ":" + child_name(object_name(where()), name);
  Handle space(
      shape.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
      H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // Allocated late and never written: the file holds no data, a read returns the fill value.
  if (H5Pset_fill_value(dcpl.get(), native_type<T>(), &value) < 0 ||
      H5Pset_alloc_time(dcpl.get(), H5D_ALLOC_TIME_LATE) < 0 || H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_IFSET) < 0)
    fail_write(w, "cannot set the fill value");
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(id(), name.c_str(), file_type<T>(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail_write(w, "cannot create constant dataset");
  Dataset ds(std::move(d), w);
  ds.set_attribute("units", units);
  return ds;
}

template <Element T>
std::vector<T> Group::read_dataset(const std::string& name, Dims* shape) const {
  Dataset ds = open_dataset(name);
  if (shape) *shape = ds.shape();
  return ds.read<T>();
}

// ---------------------------------------------------------------- File

File::File(Handle handle, std::filesystem::path path) : path_(std::move(path)) {
  handle_ = std::move(handle);
  where_ = path_.string() + ":/";
}

File File::create(const std::filesystem::path& path) {
  quiet_hdf5();
  Handle fapl = file_access(true);
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!f.valid()) fail_write(path.string(), "cannot create HDF5 file");
  return File(std::move(f), path);
}

File File::open(const std::filesystem::path& path, Access access) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path.string() + ": no such file");
  if (!is_hdf5(path)) throw InputError(path.string() + ": not an HDF5 file");
  Handle fapl = file_access();
  const unsigned flags = access == Access::read_write ? H5F_ACC_RDWR : H5F_ACC_RDONLY;
  Handle f(H5Fopen(path.c_str(), flags, fapl.get()), H5Fclose);
  if (!f.valid()) fail_read(path.string(), "cannot open HDF5 file");
  return File(std::move(f), path);
}

void File::flush() {
  if (H5Fflush(id(), H5F_SCOPE_GLOBAL) < 0) fail_write(path_.string(), "flush failed");
}

void File::close() {
  if (!handle_.valid()) return;
  if (H5Fclose(handle_.release()) < 0) fail_write(path_.string(), "close failed");
}

void write_atomically(const std::filesystem::path& path, const std::function<void(File&)>& fill) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  try {
    File file = File::create(tmp);
    fill(file);
    file.close();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  // The data must be on disk before the rename makes it the file of record.
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    throw RunError(tmp.string() + ": cannot flush to disk");
  }
  ::close(fd);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RunError(path.string() + ": cannot rename from " + tmp.string() + ": " + ec.message());
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY); dfd >= 0) {
    ::fsync(dfd);  // best effort: makes the rename itself durable
    ::close(dfd);
  }
}

bool is_hdf5(const std::filesystem::path& path) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  return H5Fis_hdf5(path.c_str()) > 0;
}

std::vector<Vec3> to_vec3(std::span<const double> xyz, const std::string& where) {
  if (xyz.size() % 3 != 0)
    throw InputError(where + ": expected a multiple of 3 values, got " + std::to_string(xyz.size()));
  std::vector<Vec3> out(xyz.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  return out;
}

// ---------------------------------------------------------------- explicit instantiations

#define FLUIDBED_H5_INSTANTIATE(T)                                                                                   \
  template void Dataset::write<T>(std::span<const T>);                                                               \
  template void Dataset::append<T>(std::span<const T>);                                                              \
  template std::vector<T> Dataset::read<T>() const;                                                                  \
  template std::vector<T> Dataset::read_rows<T>(hsize_t, hsize_t) const;                                             \
  template Dataset Group::create_dataset<T>(const std::string&, const Dims&, std::string_view);                      \
  template Dataset Group::create_extendible<T>(const std::string&, const Dims&, std::string_view, hsize_t);          \
  template Dataset Group::write_dataset<T>(const std::string&, const Dims&, std::span<const T>, std::string_view);   \
  template Dataset Group::write_compressed<T>(const std::string&, const Dims&, std::span<const T>, std::string_view, \
                                              int);                                                                  \
  template Dataset Group::create_constant<T>(const std::string&, const Dims&, T, std::string_view);                  \
  template std::vector<T> Group::read_dataset<T>(const std::string&, Dims*) const;                                   \
  template Dataset Group::create_stacked<T>(const std::string&, const Dims&, const std::vector<std::string>&,        \
                                            const std::string&, std::string_view, T);

FLUIDBED_H5_INSTANTIATE(double)
FLUIDBED_H5_INSTANTIATE(std::int64_t)
FLUIDBED_H5_INSTANTIATE(std::int32_t)
FLUIDBED_H5_INSTANTIATE(std::uint8_t)
#undef FLUIDBED_H5_INSTANTIATE

}  // namespace fluidbed::h5
