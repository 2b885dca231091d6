#pragma once
// A small RAII layer over the HDF5 C API (1.10): files, groups, attributes and datasets of
// double / int64 / int32 / uint8, fixed or extendible along their first dimension (T x N x 3,
// T x N, T), with append, flush and read back. Every dataset this layer creates carries a `units`
// attribute (UDUNITS spelling; "1" for dimensionless), so h5py users always find one.
//
// Errors: opening or reading something that is not there (a missing file, a file that is not
// HDF5, a missing group, dataset or attribute, a wrong element type or shape) throws InputError,
// because such files come from the user; failures while creating or writing throw RunError.
// Messages name the file and the object: "results.h5:/particles/position: ...".
//
// Crash safety: a file that must never be seen half-written is written with write_atomically()
// (temporary name, fsync, rename). HDF5 1.10 cannot make an in-place flush atomic (a process killed
// during H5Fflush can leave chunk addresses beyond the recorded end of file), so results files that
// grow are made of atomically written pieces (docs/outputs.md) rather than one file flushed in place.
#include <hdf5.h>

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/vec3.hpp"

namespace fluidbed::h5 {

//! The element types a dataset of this layer holds.
template <class T>
concept Element = std::same_as<T, double> || std::same_as<T, std::int64_t> || std::same_as<T, std::int32_t> ||
    std::same_as<T, std::uint8_t>;

using Dims = std::vector<hsize_t>;

//! Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) noexcept : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const noexcept { return id_; }
  bool valid() const noexcept { return id_ >= 0; }
  void reset() noexcept;
  //! Gives up ownership without closing.
  hid_t release() noexcept {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

//! A file, group or dataset: something with a name and attributes.
class Object {
 public:
  hid_t id() const noexcept { return handle_.get(); }
  //! "file.h5:/group/name", for messages.
  const std::string& where() const noexcept { return where_; }

  bool has_attribute(const std::string& name) const;
  std::vector<std::string> attribute_names() const;  //!< sorted

  // Writing replaces an attribute of the same name. Strings are variable-length UTF-8 (h5py reads str).
  void set_attribute(const std::string& name, std::string_view value);
  void set_attribute(const std::string& name, const char* value) { set_attribute(name, std::string_view(value)); }
  void set_attribute(const std::string& name, const std::string& value) {
    set_attribute(name, std::string_view(value));
  }
  void set_attribute(const std::string& name, double value);
  void set_attribute(const std::string& name, std::int64_t value);
  void set_attribute(const std::string& name, const std::vector<double>& values);
  void set_attribute(const std::string& name, const std::vector<std::int64_t>& values);

  std::string string_attribute(const std::string& name) const;  //!< fixed- or variable-length strings
  double double_attribute(const std::string& name) const;
  std::int64_t int_attribute(const std::string& name) const;
  std::vector<double> doubles_attribute(const std::string& name) const;
  std::vector<std::int64_t> ints_attribute(const std::string& name) const;

 protected:
  Object() = default;
  Object(Handle handle, std::string where) : handle_(std::move(handle)), where_(std::move(where)) {}

  Handle handle_;
  std::string where_;
};

class Dataset : public Object {
 public:
  Dims shape() const;
  std::size_t rank() const { return shape().size(); }
  //! Extent of the first dimension (T of a T x N x 3 dataset); 1 for a scalar dataset.
  hsize_t rows() const;
  //! Number of elements in one row: the product of the dimensions after the first.
  std::size_t row_size() const;
  //! True if the first dimension is unlimited (the dataset grows with append()).
  bool extendible() const;
  //! The `units` attribute.
  std::string units() const { return string_attribute("units"); }
  //! "double", "int64", "int32", "uint8" or "other" (the stored type, by class, sign and size).
  std::string element_name() const;

  //! Writes the whole dataset; data.size() must equal the number of elements.
  template <Element T>
  void write(std::span<const T> data);
  //! Appends data.size() / row_size() rows at the end of an extendible dataset.
  template <Element T>
  void append(std::span<const T> data);
  //! Sets the number of rows of an extendible dataset (shrinking drops the last rows).
  void set_rows(hsize_t rows);

  //! Reads the whole dataset, converting to T (HDF5 conversion; an integer dataset read as double
  //! is exact below 2^53). Throws InputError if the stored element is not a number.
  template <Element T>
  std::vector<T> read() const;
  //! Reads rows [first, first + count).
  template <Element T>
  std::vector<T> read_rows(hsize_t first, hsize_t count) const;

 private:
  friend class Group;
  using Object::Object;
};

class Group : public Object {
 public:
  //! True if `name` (a relative path, may contain '/') names an existing object.
  bool contains(const std::string& name) const;
  bool has_group(const std::string& name) const;
  bool has_dataset(const std::string& name) const;
  //! Names of the direct children, sorted.
  std::vector<std::string> children() const;

  Group create_group(const std::string& name);
  Group open_group(const std::string& name) const;
  //! Opens the group, creating it (and its parents) if it does not exist.
  Group require_group(const std::string& name);

  //! A dataset of fixed shape (empty shape: a scalar).
  template <Element T>
  Dataset create_dataset(const std::string& name, const Dims& shape, std::string_view units);
  //! An extendible dataset of shape 0 x row_shape (row_shape empty: a 1-D series), chunked by
  //! `chunk_rows` rows, without compression.
  template <Element T>
  Dataset create_extendible(const std::string& name, const Dims& row_shape, std::string_view units,
                            hsize_t chunk_rows = 1);
  Dataset open_dataset(const std::string& name) const;

  //! A virtual dataset (HDF5 VDS) that stacks whole datasets of other files: shape
  //! files.size() x row_shape, row t being dataset `source` of files[t]. Relative file names are
  //! resolved by HDF5 against the folder of this file. Rows whose file is missing read as `fill`.
  //! With no files it is an ordinary empty dataset of shape 0 x row_shape.
  template <Element T>
  Dataset create_stacked(const std::string& name, const Dims& row_shape, const std::vector<std::string>& files,
                         const std::string& source, std::string_view units, T fill);
  //! True if the dataset at `name` is virtual.
  bool is_virtual(const std::string& name) const;

  //! Creates a fixed dataset and writes it in one call.
  template <Element T>
  Dataset write_dataset(const std::string& name, const Dims& shape, std::span<const T> data, std::string_view units);
  //! write_dataset() stored with the HDF5 shuffle and deflate filters at `deflate_level` (1..9; 0:
  //! uncompressed, as write_dataset), lossless. One chunk holds the whole dataset, cut along the first
  //! dimension where it would pass 16 MiB. RunError where the deflate filter is not available.
  template <Element T>
  Dataset write_compressed(const std::string& name, const Dims& shape, std::span<const T> data, std::string_view units,
                           int deflate_level);
  //! A dataset of which every element is `value`, stored as its fill value: no data is written or
  //! allocated (a few hundred bytes for any shape); every reader sees `value` everywhere.
  template <Element T>
  Dataset create_constant(const std::string& name, const Dims& shape, T value, std::string_view units);
  //! Reads a whole dataset; `shape` (if given) receives its dimensions.
  template <Element T>
  std::vector<T> read_dataset(const std::string& name, Dims* shape = nullptr) const;

 protected:
  friend class File;
  using Object::Object;
};

enum class Access { read_only, read_write };

class File : public Group {
 public:
  File() = default;
  //! Creates (truncates) a file for writing. Throws RunError.
  static File create(const std::filesystem::path& path);
  //! Opens an existing file. Throws InputError if it is missing or not HDF5.
  static File open(const std::filesystem::path& path, Access access = Access::read_only);

  const std::filesystem::path& path() const noexcept { return path_; }
  bool is_open() const noexcept { return handle_.valid(); }
  //! Writes every buffered change to the file. Throws RunError.
  void flush();
  //! Closes now, reporting failures (the destructor closes silently).
  void close();

 private:
  File(Handle handle, std::filesystem::path path);
  std::filesystem::path path_;
};

//! Writes a whole HDF5 file atomically: `fill` writes into "<path>.tmp", which is then closed,
//! fsynced and renamed onto `path`. A writer killed at any moment leaves the old file intact (and
//! at most a stale .tmp that the next write replaces); on an exception the .tmp is removed.
void write_atomically(const std::filesystem::path& path, const std::function<void(File&)>& fill);

//! True if `path` is a readable HDF5 file.
bool is_hdf5(const std::filesystem::path& path);

//! A std::vector<Vec3> seen as 3 n doubles (x0 y0 z0 x1 ...), the layout of an N x 3 dataset.
inline std::span<const double> as_doubles(const std::vector<Vec3>& v) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  return {reinterpret_cast<const double*>(v.data()), 3 * v.size()};
}
//! The inverse of as_doubles: 3 n doubles to n vectors. Throws InputError if the size is not a multiple of 3.
std::vector<Vec3> to_vec3(std::span<const double> xyz, const std::string& where);

}  // namespace fluidbed::h5
