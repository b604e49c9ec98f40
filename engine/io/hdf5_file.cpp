#include "io/hdf5_file.hpp"
#include "io/sealed_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <limits>
#include <optional>
#include <type_traits>

namespace dem::io {

static_assert(std::is_same_v<hid_t, std::int64_t>, "detail::Hid stores hid_t as int64_t");
static_assert(std::is_same_v<herr_t, int>, "detail::Hid::Closer returns herr_t as int");

namespace {

using detail::Hid;

// The one mapping from ElementType to HDF5: native memory type, and the
// (class, size, sign) a stored type must have to be read as that element type.
struct ElementInfo {
  hid_t native;
  H5T_class_t type_class;
  std::size_t size;
  H5T_sign_t sign;
  const char* name;
};

ElementInfo info(ElementType type) {
  switch (type) {
    case ElementType::f64: return {H5T_NATIVE_DOUBLE, H5T_FLOAT, 8, H5T_SGN_ERROR, "double"};
    case ElementType::f32: return {H5T_NATIVE_FLOAT, H5T_FLOAT, 4, H5T_SGN_ERROR, "float"};
    case ElementType::i32: return {H5T_NATIVE_INT32, H5T_INTEGER, 4, H5T_SGN_2, "int32"};
    case ElementType::i64: return {H5T_NATIVE_INT64, H5T_INTEGER, 8, H5T_SGN_2, "int64"};
    case ElementType::u8: return {H5T_NATIVE_UINT8, H5T_INTEGER, 1, H5T_SGN_NONE, "uint8"};
  }
  throw Hdf5Error("unknown dem::io::ElementType");
}

constexpr ElementType kAllElementTypes[] = {ElementType::f64, ElementType::f32, ElementType::i32,
                                            ElementType::i64, ElementType::u8};

std::optional<ElementType> stored_element_type(hid_t type) {
  const H5T_class_t type_class = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  const H5T_sign_t sign = type_class == H5T_INTEGER ? H5Tget_sign(type) : H5T_SGN_ERROR;
  for (const ElementType candidate : kAllElementTypes) {
    const ElementInfo wanted = info(candidate);
    if (wanted.type_class == type_class && wanted.size == size && wanted.sign == sign) {
      return candidate;
    }
  }
  return std::nullopt;
}

// Builds messages by appending: GCC 12's -Wrestrict misfires on "literal" + std::string.
template <class... Parts>
std::string concat(const Parts&... parts) {
  std::string text;
  (text.append(parts), ...);
  return text;
}

std::string describe_type(hid_t type) {
  if (const auto element = stored_element_type(type)) return info(*element).name;
  const H5T_class_t type_class = H5Tget_class(type);
  if (type_class == H5T_STRING) return "string";
  const bool is_unsigned = type_class == H5T_INTEGER && H5Tget_sign(type) == H5T_SGN_NONE;
  return concat(std::to_string(H5Tget_size(type)), "-byte ", is_unsigned ? "unsigned " : "",
                type_class == H5T_INTEGER ? "integer"
                : type_class == H5T_FLOAT ? "float"
                                          : concat("HDF5 class ", std::to_string(type_class)));
}

// HDF5 reports failures on its error stack; the innermost entry says most.
herr_t remember_innermost(unsigned /*depth*/, const H5E_error2_t* error, void* innermost) {
  *static_cast<std::string*>(innermost) = error->desc != nullptr ? error->desc : "";
  return 0;
}

std::string take_hdf5_error_stack() {
  std::string innermost;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, remember_innermost, &innermost);
  H5Eclear2(H5E_DEFAULT);
  return innermost;
}

std::string quote(std::string_view name) { return concat("'", name, "'"); }

// Where an operation happens, for messages "<file>: <subject>: <what> (HDF5: <cause>)".
// The subject is a quoted object name, an attribute, or empty for the file itself.
struct Where {
  std::string file;
  std::string subject;

  [[noreturn]] void fail(std::string_view what, bool from_hdf5 = false) const {
    std::string message =
        subject.empty() ? concat(file, ": ", what) : concat(file, ": ", subject, ": ", what);
    if (from_hdf5) {
      const std::string cause = take_hdf5_error_stack();
      if (!cause.empty()) message = concat(message, " (HDF5: ", cause, ")");
    }
    throw Hdf5Error(message);
  }
  // Wraps a freshly returned identifier; throws with HDF5's cause if it is invalid.
  [[nodiscard]] Hid checked(hid_t id, Hid::Closer closer, const char* what) const {
    if (id < 0) fail(what, true);
    return Hid(id, closer);
  }
  void check(herr_t status, const char* what) const {
    if (status < 0) fail(what, true);
  }
};

// A dataset's extent comes from its header, where a damaged or crafted file can declare
// 10^11 values in a few bytes; reading allocates that many. So the extent must fit the
// bytes the file holds for the dataset: all of them unfiltered, or zlib's largest ratio
// (1032:1) times them when compressed (our writers write every value they extend to).
void check_extent(const Where& at, hid_t dataset, hid_t stored_type, const std::vector<hsize_t>& shape) {
  constexpr hsize_t kMaxDeflateRatio = 1032;
  hsize_t bytes = H5Tget_size(stored_type);
  for (const hsize_t n : shape) {
    if (n != 0 && bytes > std::numeric_limits<hsize_t>::max() / n) at.fail("declares more values than can be counted");
    bytes *= n;
  }
  if (bytes == 0) return;
  const hsize_t stored = H5Dget_storage_size(dataset);
  const Hid plist = at.checked(H5Dget_create_plist(dataset), H5Pclose, "cannot read creation properties");
  const bool filtered = H5Pget_nfilters(plist.get()) > 0;
  const bool fits = filtered ? bytes / kMaxDeflateRatio <= stored : bytes <= stored;
  if (!fits)
    at.fail(concat("declares ", std::to_string(bytes), " bytes of values but the file holds ", std::to_string(stored),
                   filtered ? " compressed" : "", " bytes of them (a damaged or truncated dataset)"));
}

Where at_attribute(const std::string& file, std::string_view object, std::string_view key) {
  return {file, concat("attribute '", key, "' of ", quote(object))};
}

void silence_hdf5_error_printing() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// libhdf5 1.10.8 crashes (SIGSEGV in H5_term_library -> H5F__close_cb) when its exit-time
// cleanup meets a file whose close failed, as on a full disk: the process would die by a
// signal instead of exiting with its error. So the library's own exit handler is
// replaced by one that skips the cleanup once a close has failed.
std::atomic<bool> g_close_failed{false};

// Before the first HDF5 call, even a flag's (H5dont_atexit must precede the library's
// initialisation, and H5F_ACC_* call H5open).
void prepare_library() {
  static const bool prepared = [] {
    if (H5dont_atexit() >= 0)
      std::atexit([] {
        if (!g_close_failed.load()) H5close();
      });
    return true;
  }();
  (void)prepared;
  silence_hdf5_error_printing();
}


// Rows per chunk: as asked, or about 64 KiB worth.
hsize_t chunk_rows(const Compression& compression, ElementType type, std::size_t row_values) {
  if (compression.chunk_rows > 0) return compression.chunk_rows;
  constexpr std::size_t kTargetChunkBytes = 64 * 1024;
  return std::max<std::size_t>(
      1, kTargetChunkBytes / (std::max<std::size_t>(row_values, 1) * info(type).size));
}

// Creates a dataset (chunked if `chunk` is given), making missing groups on the way.
Hid create_dataset(hid_t file, const Where& at, std::string_view name, ElementType type,
                   const std::vector<hsize_t>& shape, const std::vector<hsize_t>& max_shape,
                   const std::vector<hsize_t>& chunk, int deflate_level) {
  const Hid dcpl = at.checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create plist");
  if (deflate_level < 0 || deflate_level > 9) {
    at.fail(concat("deflate level ", std::to_string(deflate_level), " is outside 0..9"));
  }
  if (!chunk.empty()) {
    at.check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()),
             "cannot set chunk size");
  }
  if (deflate_level > 0) {
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) at.fail("deflate filter not available");
    at.check(H5Pset_shuffle(dcpl.get()), "cannot enable shuffle filter");  // helps floats
    at.check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(deflate_level)),
             "cannot enable deflate");
  }
  const Hid lcpl = at.checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "cannot create plist");
  at.check(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot enable intermediate groups");
  const Hid space = at.checked(H5Screate_simple(static_cast<int>(shape.size()), shape.data(),
                                                max_shape.empty() ? nullptr : max_shape.data()),
                               H5Sclose, "cannot create dataspace");
  return at.checked(H5Dcreate2(file, std::string(name).c_str(), info(type).native, space.get(),
                               lcpl.get(), dcpl.get(), H5P_DEFAULT),
                    H5Dclose, "cannot create dataset");
}

}  // namespace

void detail::note_close_failure() { g_close_failed.store(true); }

const char* element_type_name(ElementType type) { return info(type).name; }

// --- files -------------------------------------------------------------------

namespace {
Hid open_file(const std::filesystem::path& path, unsigned flags, const char* what) {
  prepare_library();
  const Where at{path.string(), ""};
  if (flags == H5F_ACC_TRUNC) {
    const Hid fcpl = at.checked(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "cannot create plist");
    at.check(H5Pset_userblock(fcpl.get(), kSealBytes), "cannot reserve the seal block");
    return at.checked(H5Fcreate(at.file.c_str(), flags, fcpl.get(), H5P_DEFAULT), H5Fclose, what);
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) at.fail(concat(what, ": no such file"));
  return at.checked(H5Fopen(at.file.c_str(), flags, H5P_DEFAULT), H5Fclose, what);
}
}  // namespace

Hdf5File Hdf5File::create(const std::filesystem::path& path) {
  prepare_library();  // before the flag: HDF5's flag macros initialise the library
  return {open_file(path, H5F_ACC_TRUNC, "cannot create file"), path};
}

Hdf5File Hdf5File::open_read(const std::filesystem::path& path) {
  prepare_library();  // before the flag: HDF5's flag macros initialise the library
  return {open_file(path, H5F_ACC_RDONLY, "cannot open file for reading"), path};
}

Hdf5File Hdf5File::open_rw(const std::filesystem::path& path) {
  prepare_library();  // before the flag: HDF5's flag macros initialise the library
  return {open_file(path, H5F_ACC_RDWR, "cannot open file for writing"), path};
}

void Hdf5File::flush() {
  Where{path_.string(), ""}.check(H5Fflush(file_.get(), H5F_SCOPE_LOCAL), "cannot flush file");
}

void Hdf5File::close() {
  const Where at{path_.string(), ""};
  const herr_t flushed = H5Fflush(file_.get(), H5F_SCOPE_LOCAL);
  if (flushed < 0) g_close_failed.store(true);  // the close must write what the flush could not
  const herr_t closed = file_.close();
  at.check(flushed, "cannot flush file");
  at.check(closed, "cannot close file");
}

// --- names -------------------------------------------------------------------

bool Hdf5File::has(std::string_view name) const {
  // H5Lexists fails (rather than answering "no") when an intermediate group is
  // missing, so walk the path one link at a time.
  std::string prefix;
  for (std::size_t start = 0; start <= name.size();) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    if (end > start) {
      prefix.append("/").append(name.substr(start, end - start));
      if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    start = end + 1;
  }
  if (prefix.empty()) return true;  // the root group
  const htri_t exists = H5Oexists_by_name(file_.get(), prefix.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return exists > 0;  // false for a dangling soft link
}

std::vector<std::string> Hdf5File::children(std::string_view group) const {
  const Where at{path_.string(), quote(group)};
  if (!has(group)) at.fail("no such group");
  const Hid id = at.checked(H5Gopen2(file_.get(), std::string(group).c_str(), H5P_DEFAULT),
                            H5Gclose, "cannot open group");
  H5G_info_t group_info{};
  at.check(H5Gget_info(id.get(), &group_info), "cannot list group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < group_info.nlinks; ++i) {
    const auto name_into = [&](char* buffer, std::size_t size) {
      return H5Lget_name_by_idx(id.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, buffer, size,
                                H5P_DEFAULT);
    };
    const ssize_t length = name_into(nullptr, 0);
    if (length < 0) at.fail("cannot read child name", true);
    std::string child(static_cast<std::size_t>(length) + 1, '\0');
    name_into(child.data(), child.size());
    child.resize(static_cast<std::size_t>(length));
    names.push_back(std::move(child));
  }
  return names;
}

// --- datasets ----------------------------------------------------------------

void Hdf5File::write_raw(std::string_view name, ElementType type, const void* data,
                         std::size_t count, std::vector<std::size_t> dims,
                         const Compression& compression) {
  const Where at{path_.string(), quote(name)};
  if (dims.size() == 2 && count != dims[0] * dims[1]) {
    at.fail(concat(std::to_string(count), " values given for a ", std::to_string(dims[0]), "x",
                   std::to_string(dims[1]), " matrix"));
  }
  if (has(name)) at.fail("cannot write dataset: already exists");
  const std::vector<hsize_t> shape(dims.begin(), dims.end());
  // An empty dataset can be neither chunked (chunks may not exceed a fixed
  // extent) nor written (HDF5 rejects the null buffer of an empty vector).
  const bool empty = std::find(shape.begin(), shape.end(), 0) != shape.end();
  std::vector<hsize_t> chunk;
  if (compression.deflate_level > 0 && !empty) {
    chunk = shape;
    chunk[0] = std::min(shape[0], chunk_rows(compression, type, shape.size() == 2 ? shape[1] : 1));
  }
  Hid dataset = create_dataset(file_.get(), at, name, type, shape, {}, chunk,
                               chunk.empty() ? 0 : compression.deflate_level);
  if (!empty) {
    at.check(H5Dwrite(dataset.get(), info(type).native, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
             "cannot write dataset");
  }
  at.check(dataset.close(), "cannot write dataset (on closing it)");  // HDF5 may write the data only now
}

Hid Hdf5File::open_dataset(std::string_view name, ElementType type, int rank,
                           std::vector<std::size_t>& dims) const {
  const Where at{path_.string(), quote(name)};
  if (!has(name)) at.fail("no such dataset");
  Hid object = at.checked(H5Oopen(file_.get(), std::string(name).c_str(), H5P_DEFAULT), H5Oclose,
                          "cannot open object");
  if (H5Iget_type(object.get()) != H5I_DATASET) at.fail("is a group, not a dataset");
  const Hid stored = at.checked(H5Dget_type(object.get()), H5Tclose, "cannot read type");
  if (stored_element_type(stored.get()) != type) {
    at.fail(concat("dataset holds ", describe_type(stored.get()), ", read as ",
                   element_type_name(type)));
  }
  const Hid space = at.checked(H5Dget_space(object.get()), H5Sclose, "cannot read dataspace");
  const int stored_rank = H5Sget_simple_extent_ndims(space.get());
  if (rank == 0 ? (stored_rank != 1 && stored_rank != 2) : stored_rank != rank) {
    at.fail(concat("dataset has rank ", std::to_string(stored_rank), ", read as rank ",
                   rank == 0 ? std::string("1 or 2") : std::to_string(rank)));
  }
  std::vector<hsize_t> shape(static_cast<std::size_t>(stored_rank));
  std::vector<hsize_t> max_shape(shape.size());
  at.check(H5Sget_simple_extent_dims(space.get(), shape.data(), max_shape.data()),
           "cannot read dimensions");
  check_extent(at, object.get(), stored.get(), shape);
  if (rank == 0 && max_shape[0] != H5S_UNLIMITED) {
    at.fail("dataset is not appendable (fixed first dimension)");
  }
  dims.assign(shape.begin(), shape.end());
  return object;
}

void Hdf5File::read_into(const Hid& dataset, std::string_view name, ElementType type, void* out,
                         std::size_t count) const {
  if (count == 0) return;
  Where{path_.string(), quote(name)}.check(
      H5Dread(dataset.get(), info(type).native, H5S_ALL, H5S_ALL, H5P_DEFAULT, out),
      "cannot read dataset");
}

Hid Hdf5File::create_extendible(std::string_view name, ElementType type, std::size_t width,
                                const Compression& compression) {
  const Where at{path_.string(), quote(name)};
  if (has(name)) at.fail("cannot create appendable dataset: already exists");
  std::vector<hsize_t> shape{0};
  std::vector<hsize_t> max_shape{H5S_UNLIMITED};
  std::vector<hsize_t> chunk{chunk_rows(compression, type, width)};
  if (width > 0) {
    shape.push_back(width);
    max_shape.push_back(width);
    chunk.push_back(width);
  }
  return create_dataset(file_.get(), at, name, type, shape, max_shape, chunk,
                        compression.deflate_level);
}

std::size_t detail::append_rows(const Hid& dataset, const std::string& file,
                                const std::string& name, ElementType type, const void* values,
                                std::size_t count, std::size_t rows, std::size_t width) {
  const Where at{file, quote(name)};
  if (count % width != 0) {
    at.fail(concat(std::to_string(count), " values do not make whole rows of width ",
                   std::to_string(width)));
  }
  const hsize_t new_rows = count / width;
  if (new_rows == 0) return rows;
  const Hid old_space = at.checked(H5Dget_space(dataset.get()), H5Sclose, "cannot read dataspace");
  const auto rank = static_cast<std::size_t>(H5Sget_simple_extent_ndims(old_space.get()));
  // HDF5 reads only the first `rank` entries, so one layout serves rank 1 and 2.
  const std::array<hsize_t, 2> extent{rows + new_rows, width};
  const std::array<hsize_t, 2> start{rows, 0};
  const std::array<hsize_t, 2> block{new_rows, width};
  at.check(H5Dset_extent(dataset.get(), extent.data()), "cannot extend dataset");
  const Hid file_space = at.checked(H5Dget_space(dataset.get()), H5Sclose, "cannot read dataspace");
  at.check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                               block.data(), nullptr),
           "cannot select rows");
  const Hid memory_space =
      at.checked(H5Screate_simple(static_cast<int>(rank), block.data(), nullptr), H5Sclose,
                 "cannot create dataspace");
  at.check(H5Dwrite(dataset.get(), info(type).native, memory_space.get(), file_space.get(),
                    H5P_DEFAULT, values),
           "cannot append rows");
  return rows + new_rows;
}

// --- attributes --------------------------------------------------------------

bool Hdf5File::has_attribute(std::string_view object, std::string_view key) const {
  if (!has(object)) return false;
  const htri_t exists = H5Aexists_by_name(file_.get(), std::string(object).c_str(),
                                          std::string(key).c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return exists > 0;
}

namespace {
// Replaces (or creates) a scalar attribute of the given type and writes it.
void write_attribute_value(hid_t file, const Where& at, std::string_view object,
                           std::string_view key, hid_t type, const void* value, bool exists) {
  const std::string o(object);
  const std::string k(key);
  if (exists) {
    at.check(H5Adelete_by_name(file, o.c_str(), k.c_str(), H5P_DEFAULT),
             "cannot replace attribute");
  }
  const Hid space = at.checked(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace");
  const Hid attribute = at.checked(H5Acreate_by_name(file, o.c_str(), k.c_str(), type, space.get(),
                                                     H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                   H5Aclose, "cannot create attribute");
  at.check(H5Awrite(attribute.get(), type, value), "cannot write attribute");
}
}  // namespace

void Hdf5File::write_attribute(std::string_view object, std::string_view key,
                               std::string_view value) {
  const Where at = at_attribute(path_.string(), object, key);
  if (!has(object)) at.fail("no such object");
  // Fixed-length, null-padded: the stored size is the string's length (at least 1).
  const std::string buffer = value.empty() ? std::string(1, '\0') : std::string(value);
  const Hid type = at.checked(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type");
  at.check(H5Tset_size(type.get(), buffer.size()), "cannot size string type");
  at.check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "cannot pad string type");
  at.check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string encoding");
  write_attribute_value(file_.get(), at, object, key, type.get(), buffer.data(),
                        has_attribute(object, key));
}

void Hdf5File::write_scalar_attribute(std::string_view object, std::string_view key,
                                      ElementType type, const void* value) {
  const Where at = at_attribute(path_.string(), object, key);
  if (!has(object)) at.fail("no such object");
  write_attribute_value(file_.get(), at, object, key, info(type).native, value,
                        has_attribute(object, key));
}

void Hdf5File::write_attribute(std::string_view object, std::string_view key, double value) {
  write_scalar_attribute(object, key, ElementType::f64, &value);
}

void Hdf5File::write_attribute(std::string_view object, std::string_view key, std::int64_t value) {
  write_scalar_attribute(object, key, ElementType::i64, &value);
}

Hid Hdf5File::open_attribute(std::string_view object, std::string_view key,
                             Hid& stored_type) const {
  const Where at = at_attribute(path_.string(), object, key);
  if (!has(object)) at.fail("no such object");
  if (!has_attribute(object, key)) at.fail("no such attribute");
  Hid attribute = at.checked(H5Aopen_by_name(file_.get(), std::string(object).c_str(),
                                             std::string(key).c_str(), H5P_DEFAULT, H5P_DEFAULT),
                             H5Aclose, "cannot open attribute");
  stored_type = at.checked(H5Aget_type(attribute.get()), H5Tclose, "cannot read type");
  return attribute;
}

std::string Hdf5File::read_string_attribute(std::string_view object, std::string_view key) const {
  const Where at = at_attribute(path_.string(), object, key);
  Hid stored;
  const Hid attribute = open_attribute(object, key, stored);
  if (H5Tget_class(stored.get()) != H5T_STRING) {
    at.fail(concat("attribute holds ", describe_type(stored.get()), ", read as string"));
  }
  if (H5Tis_variable_str(stored.get()) > 0) {  // as written by h5py and most other tools
    const Hid memory = at.checked(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type");
    at.check(H5Tset_size(memory.get(), H5T_VARIABLE), "cannot size string type");
    char* text = nullptr;
    at.check(H5Aread(attribute.get(), memory.get(), &text), "cannot read attribute");
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  std::string value(H5Tget_size(stored.get()), '\0');
  at.check(H5Aread(attribute.get(), stored.get(), value.data()), "cannot read attribute");
  value.resize(std::min(value.find('\0'), value.size()));  // strip the padding
  return value;
}

void Hdf5File::read_scalar_attribute(std::string_view object, std::string_view key,
                                     ElementType type, void* value) const {
  const Where at = at_attribute(path_.string(), object, key);
  Hid stored;
  const Hid attribute = open_attribute(object, key, stored);
  if (stored_element_type(stored.get()) != type) {
    at.fail(concat("attribute holds ", describe_type(stored.get()), ", read as ",
                   element_type_name(type)));
  }
  const Hid space = at.checked(H5Aget_space(attribute.get()), H5Sclose, "cannot read dataspace");
  if (H5Sget_simple_extent_npoints(space.get()) != 1) at.fail("attribute is not a single value");
  at.check(H5Aread(attribute.get(), info(type).native, value), "cannot read attribute");
}

}  // namespace dem::io
