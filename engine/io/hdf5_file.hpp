#pragma once
// A thin RAII wrapper over the HDF5 C API for beds, checkpoints and time series.
// Object names are paths ("beds/particles/positions"); intermediate groups are
// created on write. Every failure throws Hdf5Error naming file, object and cause.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/error.hpp"

namespace dem::io {

// An HDF5 failure (I/O): the file cannot be created, opened, read or written as asked.
class Hdf5Error : public wheelsoil::Error {
 public:
  explicit Hdf5Error(const std::string& what) : wheelsoil::Error(wheelsoil::ErrorCategory::kIo, what) {}
};

// The element types a dataset may hold. Mapped to HDF5 native types in one
// place (hdf5_file.cpp); reads check the stored type exactly, never convert.
enum class ElementType { f64, f32, i32, i64, u8 };

// clang-format off
template <class T> struct ElementTypeOf;  // undefined: only the types below are storable
template <> struct ElementTypeOf<double> { static constexpr auto value = ElementType::f64; };
template <> struct ElementTypeOf<float> { static constexpr auto value = ElementType::f32; };
template <> struct ElementTypeOf<std::int32_t> { static constexpr auto value = ElementType::i32; };
template <> struct ElementTypeOf<std::int64_t> { static constexpr auto value = ElementType::i64; };
template <> struct ElementTypeOf<std::uint8_t> { static constexpr auto value = ElementType::u8; };
// clang-format on

template <class T>
concept Hdf5Element = requires {
  ElementTypeOf<T>::value;
};

[[nodiscard]] const char* element_type_name(ElementType type);

// Attribute types: these are what read_attribute<T> returns.
template <class T>
concept AttributeValue =
    std::same_as<T, std::string> || std::same_as<T, double> || std::same_as<T, std::int64_t>;
// Integers other than int64 that fit in one, so write_attribute(o, k, 3) is not ambiguous.
template <class I>
concept NarrowerInteger =
    std::integral<I> && !std::same_as<I, bool> && !std::same_as<I, std::int64_t> &&
    (std::is_signed_v<I> || sizeof(I) < sizeof(std::int64_t));

// Chunked storage with deflate. Off by default: small datasets only grow from it.
struct Compression {
  int deflate_level = 0;       // 0 = contiguous, uncompressed; 1..9 = gzip level
  std::size_t chunk_rows = 0;  // rows per chunk; 0 = a default
};

// A row-major 2-D array as read back from a file.
template <Hdf5Element T>
struct Matrix {
  std::vector<T> data;
  std::size_t rows = 0;
  std::size_t cols = 0;
};

namespace detail {
// Called when closing an identifier failed (hdf5_file.cpp says why it is remembered).
void note_close_failure();

// Owns one HDF5 identifier (hid_t is int64_t since HDF5 1.10) and its close function.
class Hid {
 public:
  using Closer = int (*)(std::int64_t);
  Hid() = default;
  Hid(std::int64_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(Hid&& other) noexcept : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
  Hid& operator=(Hid&& other) noexcept {
    if (this != &other) {
      Hid old(std::move(*this));  // closes what this held
      id_ = std::exchange(other.id_, -1);
      closer_ = other.closer_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() {
    if (close() < 0) note_close_failure();  // a destructor cannot report it otherwise
  }
  [[nodiscard]] std::int64_t get() const { return id_; }
  // Closes now and returns the close function's status (negative: it failed), leaving
  // this empty: a writer must see a failed close, where HDF5 writes what it still holds.
  [[nodiscard]] int close() {
    const std::int64_t id = std::exchange(id_, -1);
    const int status = id >= 0 && closer_ != nullptr ? closer_(id) : 0;
    if (status < 0) note_close_failure();
    return status;
  }

 private:
  std::int64_t id_ = -1;
  Closer closer_ = nullptr;
};

// Extends `dataset` by count / width rows and writes them; returns the new row count.
std::size_t append_rows(const Hid& dataset, const std::string& file, const std::string& name,
                        ElementType type, const void* values, std::size_t count, std::size_t rows,
                        std::size_t width);
}  // namespace detail

// A dataset extendible along its first dimension, appended to row by row.
// Rank 1 (width 1, one value per row) or rank 2 (width = columns per row).
template <Hdf5Element T>
class AppendableDataset {
 public:
  // Appends values.size() / width() rows; values.size() must be a multiple of width().
  void append_rows(std::span<const T> values) { append_raw(values.data(), values.size()); }
  void append_row(std::span<const T> row) {
    if (row.size() != width_) {
      throw Hdf5Error(file_ + ": '" + name_ + "': row of " + std::to_string(row.size()) +
                      " values appended to rows of width " + std::to_string(width_));
    }
    append_raw(row.data(), row.size());
  }
  void append(T value) { append_row(std::span<const T>(&value, 1)); }
  [[nodiscard]] std::size_t rows() const { return rows_; }
  [[nodiscard]] std::size_t width() const { return width_; }

 private:
  friend class Hdf5File;
  AppendableDataset(detail::Hid dataset, std::string file, std::string name, std::size_t rows,
                    std::size_t width)
      : dataset_(std::move(dataset)),
        file_(std::move(file)),
        name_(std::move(name)),
        rows_(rows),
        width_(width) {}
  void append_raw(const T* values, std::size_t count) {
    rows_ = detail::append_rows(dataset_, file_, name_, ElementTypeOf<T>::value, values, count,
                                rows_, width_);
  }

  detail::Hid dataset_;
  std::string file_;
  std::string name_;
  std::size_t rows_;
  std::size_t width_;
};

class Hdf5File {
 public:
  // Truncates an existing file. Reserves the seal block (io/sealed_file.hpp) at its start.
  static Hdf5File create(const std::filesystem::path& path);
  static Hdf5File open_read(const std::filesystem::path& path);
  static Hdf5File open_rw(const std::filesystem::path& path);

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  void flush();
  // Flushes and closes the file, throwing Hdf5Error when either fails (a full disk, an
  // I/O error): a writer calls it before sealing, since the destructor cannot report.
  // Every dataset opened from this file must be closed first.
  void close();

  // 1-D datasets. Writing a name that already exists throws (HDF5 never reclaims
  // the space of a deleted dataset, so silent replacement would bloat files).
  template <Hdf5Element T>
  void write(std::string_view name, std::span<const T> data, const Compression& compression = {}) {
    write_raw(name, ElementTypeOf<T>::value, data.data(), data.size(), {data.size()}, compression);
  }
  template <Hdf5Element T>
  void write(std::string_view name, const std::vector<T>& data,
             const Compression& compression = {}) {
    write(name, std::span<const T>(data), compression);
  }
  template <Hdf5Element T>
  [[nodiscard]] std::vector<T> read(std::string_view name) const {
    std::vector<std::size_t> dims;
    const detail::Hid dataset = open_dataset(name, ElementTypeOf<T>::value, 1, dims);
    std::vector<T> data(dims[0]);
    read_into(dataset, name, ElementTypeOf<T>::value, data.data(), data.size());
    return data;
  }

  // 2-D row-major datasets: data.size() must equal rows * cols.
  template <Hdf5Element T>
  void write_matrix(std::string_view name, std::span<const T> data, std::size_t rows,
                    std::size_t cols, const Compression& compression = {}) {
    write_raw(name, ElementTypeOf<T>::value, data.data(), data.size(), {rows, cols}, compression);
  }
  template <Hdf5Element T>
  void write_matrix(std::string_view name, const std::vector<T>& data, std::size_t rows,
                    std::size_t cols, const Compression& compression = {}) {
    write_matrix(name, std::span<const T>(data), rows, cols, compression);
  }
  template <Hdf5Element T>
  [[nodiscard]] Matrix<T> read_matrix(std::string_view name) const {
    std::vector<std::size_t> dims;
    const detail::Hid dataset = open_dataset(name, ElementTypeOf<T>::value, 2, dims);
    Matrix<T> m{std::vector<T>(dims[0] * dims[1]), dims[0], dims[1]};
    read_into(dataset, name, ElementTypeOf<T>::value, m.data.data(), m.data.size());
    return m;
  }

  // Appendable datasets: width 0 makes a 1-D dataset, width n an (rows x n) one.
  template <Hdf5Element T>
  [[nodiscard]] AppendableDataset<T> create_appendable(std::string_view name, std::size_t width,
                                                       const Compression& compression = {}) {
    return {create_extendible(name, ElementTypeOf<T>::value, width, compression), path_.string(),
            std::string(name), 0, width == 0 ? 1 : width};
  }
  template <Hdf5Element T>
  [[nodiscard]] AppendableDataset<T> open_appendable(std::string_view name) {
    std::vector<std::size_t> dims;
    detail::Hid dataset = open_dataset(name, ElementTypeOf<T>::value, 0, dims);
    return {std::move(dataset), path_.string(), std::string(name), dims[0],
            dims.size() == 2 ? dims[1] : 1};
  }

  [[nodiscard]] bool has(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> children(std::string_view group = "/") const;

  // Attributes on "/" (the file), a group or a dataset; writing replaces.
  void write_attribute(std::string_view object, std::string_view key, std::string_view value);
  void write_attribute(std::string_view object, std::string_view key, const char* value) {
    write_attribute(object, key, std::string_view(value));
  }
  void write_attribute(std::string_view object, std::string_view key, double value);
  void write_attribute(std::string_view object, std::string_view key, std::int64_t value);
  template <NarrowerInteger I>
  void write_attribute(std::string_view object, std::string_view key, I value) {
    write_attribute(object, key, static_cast<std::int64_t>(value));
  }
  // The stored type must match T exactly.
  template <AttributeValue T>
  [[nodiscard]] T read_attribute(std::string_view object, std::string_view key) const {
    if constexpr (std::same_as<T, std::string>) {
      return read_string_attribute(object, key);
    } else {
      T value{};
      read_scalar_attribute(object, key, ElementTypeOf<T>::value, &value);
      return value;
    }
  }
  [[nodiscard]] bool has_attribute(std::string_view object, std::string_view key) const;

 private:
  Hdf5File(detail::Hid file, std::filesystem::path path)
      : file_(std::move(file)), path_(std::move(path)) {}
  // Checks count against dims (count values given for a dims[0] x dims[1] matrix).
  void write_raw(std::string_view name, ElementType type, const void* data, std::size_t count,
                 std::vector<std::size_t> dims, const Compression& compression);
  // Opens a dataset, checking its element type and rank (0 = rank 1 or 2, extendible);
  // stores its dimensions in dims.
  [[nodiscard]] detail::Hid open_dataset(std::string_view name, ElementType type, int rank,
                                         std::vector<std::size_t>& dims) const;
  void read_into(const detail::Hid& dataset, std::string_view name, ElementType type, void* out,
                 std::size_t count) const;
  [[nodiscard]] detail::Hid create_extendible(std::string_view name, ElementType type,
                                              std::size_t width, const Compression& compression);
  void write_scalar_attribute(std::string_view object, std::string_view key, ElementType type,
                              const void* value);
  // Opens an attribute that must exist; stores its type in stored_type.
  [[nodiscard]] detail::Hid open_attribute(std::string_view object, std::string_view key,
                                           detail::Hid& stored_type) const;
  [[nodiscard]] std::string read_string_attribute(std::string_view object,
                                                  std::string_view key) const;
  void read_scalar_attribute(std::string_view object, std::string_view key, ElementType type,
                             void* value) const;

  detail::Hid file_;
  std::filesystem::path path_;
};

}  // namespace dem::io
