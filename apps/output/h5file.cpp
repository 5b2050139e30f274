// The project's only user of HDF5's C API; see h5file.hpp for the layout and the guarantees.
#include "apps/output/h5file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <utility>

namespace bearingsim::output {

namespace detail {

// Something that buffers data for the file: H5File::flush()/close() must reach it.
struct Writer {
  virtual ~Writer() = default;
  virtual void write_buffer() = 0;     // hand the buffer to HDF5 (no file flush)
  virtual void detach() noexcept = 0;  // release the HDF5 ids; later use throws
};

struct FileState {
  hid_t id = H5I_INVALID_HID;
  std::filesystem::path path;
  std::string name;  // the path as text, for error messages
  bool writable = false;
  std::vector<Writer*> writers;  // live writers, registered by their stable Impl address

  void remove(Writer* w) { std::erase(writers, w); }
};

}  // namespace detail

namespace {

using detail::FileState;

// Chunks beyond this size no longer fit HDF5's default 1 MiB chunk cache, so a reader of one
// frame would decompress far more than it needs.
constexpr std::size_t kTargetChunkBytes = std::size_t{1} << 20;
// Each chunk costs an entry in the dataset's chunk index, and with metadata evictions off
// (see H5File's constructor) the index stays in memory for the whole run: small frames are
// therefore stored in chunks of at least this size, whatever the write batch.
constexpr std::size_t kMinChunkBytes = std::size_t{64} << 10;

// Frames per HDF5 chunk for frames of `frame_bytes`, written in batches of `batch` frames.
std::size_t chunk_frames_for(std::size_t frame_bytes, std::size_t batch) {
  if (batch * frame_bytes < kMinChunkBytes) {
    // A whole number of batches, so that a batch never straddles two chunks.
    const std::size_t frames = (kMinChunkBytes + frame_bytes - 1) / frame_bytes;
    return (frames + batch - 1) / batch * batch;
  }
  return std::clamp<std::size_t>(kTargetChunkBytes / frame_bytes, 1, batch);
}

// HDF5 prints its error stack to stderr on every failed call by default; we report failures
// through exceptions instead. The setting is per thread in a thread-safe HDF5 build.
void silence_hdf5_errors() {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  auto& messages = *static_cast<std::vector<std::string>*>(data);
  if (err->desc != nullptr && err->desc[0] != '\0') messages.emplace_back(err->desc);
  return 0;
}

// The outermost entry of HDF5's error stack says what the API call was doing, the innermost
// one why it failed (often with the errno text); both help the user.
std::string take_hdf5_error() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &messages);
  H5Eclear2(H5E_DEFAULT);
  if (messages.empty()) return {};
  if (messages.size() == 1) return messages.front();
  return messages.front() + ": " + messages.back();
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  const std::string detail = take_hdf5_error();
  throw std::runtime_error("HDF5 file '" + file + "': " + what +
                           (detail.empty() ? "" : " (" + detail + ")"));
}

hid_t check_id(hid_t id, const std::string& file, const std::string& what) {
  if (id < 0) fail(file, what);
  return id;
}

void check(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0) fail(file, what);
}

bool check_tri(htri_t status, const std::string& file, const std::string& what) {
  if (status < 0) fail(file, what);
  return status > 0;
}

// Owns one HDF5 id and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  void reset() noexcept {
    // A failing close leaves nothing to recover; the error stack must not leak into the
    // report of a later, unrelated failure.
    if (id_ >= 0 && closer_ != nullptr && closer_(id_) < 0) H5Eclear2(H5E_DEFAULT);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

Handle make_plist(hid_t cls, const std::string& file) {
  return {check_id(H5Pcreate(cls), file, "cannot create a property list"), H5Pclose};
}

// --- paths --------------------------------------------------------------------------------

// "/a//b/" and "a/b" both become "/a/b"; the root is "/".
std::string normalize(std::string_view path) {
  std::string out;
  std::size_t pos = 0;
  while (pos <= path.size()) {
    const std::size_t end = std::min(path.find('/', pos), path.size());
    const std::string_view part = path.substr(pos, end - pos);
    if (part == "." || part == "..") {
      throw std::invalid_argument("HDF5 path '" + std::string(path) +
                                  "': '.' and '..' are not supported");
    }
    if (!part.empty()) {
      out += '/';
      out += part;
    }
    pos = end + 1;
  }
  return out.empty() ? "/" : out;
}

// "/a/b/c" -> {"/a", "/a/b", "/a/b/c"}; the root has none.
std::vector<std::string> prefixes(const std::string& normalized) {
  std::vector<std::string> out;
  for (std::size_t pos = 1; pos <= normalized.size(); ++pos) {
    if (pos == normalized.size() || normalized[pos] == '/')
      out.push_back(normalized.substr(0, pos));
  }
  if (normalized == "/") out.clear();
  return out;
}

std::string parent_of(const std::string& normalized) {
  const std::size_t slash = normalized.rfind('/');
  return slash == 0 ? "/" : normalized.substr(0, slash);
}

std::string join(const std::string& group, std::string_view leaf) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) about `"/" + std::string` at -O3.
  std::string out = group == "/" ? std::string() : group;
  out += '/';
  out.append(leaf);
  return out;
}

enum class Kind { missing, group, dataset, other };

// Checks the components one by one: H5Lexists fails (rather than answering false) when an
// intermediate group is missing, and a dataset cannot have children.
Kind kind_of(const FileState& s, const std::string& normalized) {
  if (normalized == "/") return Kind::group;
  const std::vector<std::string> parts = prefixes(normalized);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (!check_tri(H5Lexists(s.id, p.c_str(), H5P_DEFAULT), s.name, "cannot look up '" + p + "'"))
      return Kind::missing;
    // A dangling soft or external link exists as a link but not as an object.
    if (!check_tri(H5Oexists_by_name(s.id, p.c_str(), H5P_DEFAULT), s.name,
                   "cannot look up '" + p + "'"))
      return Kind::missing;
    Handle obj(check_id(H5Oopen(s.id, p.c_str(), H5P_DEFAULT), s.name, "cannot open '" + p + "'"),
               H5Oclose);
    const H5I_type_t type = H5Iget_type(obj.get());
    const bool last = i + 1 == parts.size();
    if (type == H5I_GROUP) {
      if (last) return Kind::group;
    } else if (!last) {
      return Kind::missing;
    } else {
      return type == H5I_DATASET ? Kind::dataset : Kind::other;
    }
  }
  return Kind::missing;  // not reached
}

void make_groups(const FileState& s, const std::string& normalized) {
  for (const std::string& p : prefixes(normalized)) {
    switch (kind_of(s, p)) {
      case Kind::group:
        break;
      case Kind::missing: {
        Handle g(check_id(H5Gcreate2(s.id, p.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                          s.name, "cannot create group '" + p + "'"),
                 H5Gclose);
        break;
      }
      default:
        throw std::runtime_error("HDF5 file '" + s.name + "': cannot create group '" + normalized +
                                 "': '" + p + "' exists and is not a group");
    }
  }
}

void require_free(const FileState& s, const std::string& normalized) {
  if (kind_of(s, normalized) != Kind::missing) {
    throw std::runtime_error("HDF5 file '" + s.name + "': cannot create '" + normalized +
                             "': it already exists");
  }
}

Handle open_object(const FileState& s, const std::string& normalized) {
  return {check_id(H5Oopen(s.id, normalized.c_str(), H5P_DEFAULT), s.name,
                   "cannot open '" + normalized + "'"),
          H5Oclose};
}

Handle open_dataset(const FileState& s, const std::string& normalized) {
  return {check_id(H5Dopen2(s.id, normalized.c_str(), H5P_DEFAULT), s.name,
                   "cannot open dataset '" + normalized + "'"),
          H5Dclose};
}

// --- types ---------------------------------------------------------------------------------

hid_t file_type(DType t) {
  return t == DType::float64 ? H5T_IEEE_F64LE : H5T_STD_I64LE;
}
hid_t memory_type(DType t) {
  return t == DType::float64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
}
const char* dtype_name(DType t) {
  return t == DType::float64 ? "float64" : "int64";
}

Handle utf8_string_type(const std::string& file) {
  Handle t(check_id(H5Tcopy(H5T_C_S1), file, "cannot create a string type"), H5Tclose);
  check(H5Tset_size(t.get(), H5T_VARIABLE), file, "cannot create a string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), file, "cannot create a string type");
  return t;
}

void check_gzip(int level) {
  if (level < 0 || level > 9) {
    throw std::invalid_argument("gzip level must be 0 (off) to 9, got " + std::to_string(level));
  }
}

// Chunking with optional deflate. Shuffle goes first: it groups the bytes of equal
// significance of neighbouring doubles, which is what lets deflate find repetition.
void set_chunking(const FileState& s, hid_t dcpl, const std::vector<hsize_t>& chunk, int gzip) {
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), s.name,
        "cannot set the chunk shape");
  if (gzip > 0) {
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) {
      throw std::runtime_error("HDF5 file '" + s.name +
                               "': this HDF5 library has no deflate (gzip) filter");
    }
    check(H5Pset_shuffle(dcpl), s.name, "cannot enable the shuffle filter");
    check(H5Pset_deflate(dcpl, static_cast<unsigned>(gzip)), s.name,
          "cannot enable the deflate filter");
  }
}

std::size_t checked_product(const Shape& shape, const std::string& what) {
  std::size_t n = 1;
  for (std::size_t d : shape) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d) {
      throw std::invalid_argument(what + ": shape too large");
    }
    n *= d;
  }
  return n;
}

std::string shape_text(const Shape& shape) {
  std::string out = "{";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    out += (i ? ", " : "") + std::to_string(shape[i]);
  }
  return out + "}";
}

void write_static(const FileState& s, std::string_view path, const void* data, std::size_t count,
                  const Shape& shape, DType dtype, const DatasetOptions& options) {
  const std::string p = normalize(path);
  check_gzip(options.gzip_level);
  if (checked_product(shape, "dataset '" + p + "'") != count) {
    throw std::invalid_argument("dataset '" + p + "': shape " + shape_text(shape) + " needs " +
                                std::to_string(checked_product(shape, p)) + " values, got " +
                                std::to_string(count));
  }
  make_groups(s, parent_of(p));
  require_free(s, p);

  const std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(check_id(shape.empty()
                            ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                        s.name, "cannot create the dataspace of '" + p + "'"),
               H5Sclose);
  Handle dcpl = make_plist(H5P_DATASET_CREATE, s.name);
  // Filters need chunks, and a scalar cannot be chunked (nor is it worth compressing).
  if (options.gzip_level > 0 && !shape.empty()) {
    std::vector<hsize_t> chunk(dims.size());
    std::size_t bytes = sizeof(double);
    for (std::size_t i = 0; i < dims.size(); ++i) {
      chunk[i] = std::max<hsize_t>(dims[i], 1);
      bytes *= chunk[i];
    }
    // Halve the leading dimensions first: rows stay whole, as a reader slices them.
    for (std::size_t i = 0; i < chunk.size() && bytes > kTargetChunkBytes; ++i) {
      while (chunk[i] > 1 && bytes > kTargetChunkBytes) {
        bytes = bytes / chunk[i] * ((chunk[i] + 1) / 2);
        chunk[i] = (chunk[i] + 1) / 2;
      }
    }
    set_chunking(s, dcpl.get(), chunk, options.gzip_level);
  }
  Handle ds(check_id(H5Dcreate2(s.id, p.c_str(), file_type(dtype), space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     s.name, "cannot create dataset '" + p + "'"),
            H5Dclose);
  if (count > 0) {
    check(H5Dwrite(ds.get(), memory_type(dtype), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), s.name,
          "cannot write dataset '" + p + "'");
  }
}

template <class T>
Array<T> read_array(const FileState& s, const std::string& p, H5T_class_t want,
                    const char* want_text) {
  Handle ds = open_dataset(s, p);
  Handle type(check_id(H5Dget_type(ds.get()), s.name, "cannot read the type of '" + p + "'"),
              H5Tclose);
  if (H5Tget_class(type.get()) != want) {
    throw std::runtime_error("HDF5 file '" + s.name + "': dataset '" + p + "' is not " + want_text);
  }
  Handle space(check_id(H5Dget_space(ds.get()), s.name, "cannot read the shape of '" + p + "'"),
               H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail(s.name, "cannot read the shape of '" + p + "'");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) {
    check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), s.name,
          "cannot read the shape of '" + p + "'");
  }
  const hssize_t points = H5Sget_simple_extent_npoints(space.get());
  if (points < 0) fail(s.name, "cannot read the shape of '" + p + "'");

  Array<T> out;
  out.shape.assign(dims.begin(), dims.end());
  out.values.resize(static_cast<std::size_t>(points));
  if (points > 0) {
    const hid_t mem = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    check(H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()), s.name,
          "cannot read dataset '" + p + "'");
  }
  return out;
}

// A 1-D or N-D dataset that starts empty and grows along its first dimension.
Handle create_extendible(const FileState& s, const std::string& p, DType dtype,
                         const Shape& row_shape, std::size_t chunk_rows, int gzip) {
  std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_rows};
  for (std::size_t d : row_shape) {
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(d);
  }
  Handle space(
      check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()),
               s.name, "cannot create the dataspace of '" + p + "'"),
      H5Sclose);
  Handle dcpl = make_plist(H5P_DATASET_CREATE, s.name);
  set_chunking(s, dcpl.get(), chunk, gzip);
  // Appends only ever touch the last chunk or two; HDF5's default 1 MiB cache per dataset
  // would mostly hold finished chunks, times the hundreds of datasets of a run.
  std::size_t chunk_bytes = sizeof(double);
  for (hsize_t c : chunk) chunk_bytes *= c;
  Handle dapl = make_plist(H5P_DATASET_ACCESS, s.name);
  check(H5Pset_chunk_cache(dapl.get(), H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 2 * chunk_bytes,
                           H5D_CHUNK_CACHE_W0_DEFAULT),
        s.name, "cannot set the chunk cache of '" + p + "'");
  return {check_id(H5Dcreate2(s.id, p.c_str(), file_type(dtype), space.get(), H5P_DEFAULT,
                              dcpl.get(), dapl.get()),
                   s.name, "cannot create dataset '" + p + "'"),
          H5Dclose};
}

// Grows `ds` from `old_rows` by `rows` rows of shape `row_shape` and writes them.
void append_rows(const FileState& s, const Handle& ds, const std::string& p, std::size_t old_rows,
                 std::size_t rows, const Shape& row_shape, DType dtype, const void* data) {
  silence_hdf5_errors();  // a writer may be used on another thread than its file was
  std::vector<hsize_t> dims{old_rows + rows}, start{old_rows}, count{rows};
  for (std::size_t d : row_shape) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  check(H5Dset_extent(ds.get(), dims.data()), s.name, "cannot extend dataset '" + p + "'");
  Handle file_space(check_id(H5Dget_space(ds.get()), s.name, "cannot extend '" + p + "'"),
                    H5Sclose);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        s.name, "cannot select the rows to append to '" + p + "'");
  Handle mem_space(check_id(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                            s.name, "cannot append to '" + p + "'"),
                   H5Sclose);
  check(
      H5Dwrite(ds.get(), memory_type(dtype), mem_space.get(), file_space.get(), H5P_DEFAULT, data),
      s.name, "cannot append to dataset '" + p + "'");
}

void flush_file(const FileState& s) {
  silence_hdf5_errors();
  check(H5Fflush(s.id, H5F_SCOPE_LOCAL), s.name, "cannot flush");
  // HDF5 gives back a freed block at the end of the file by shrinking the file, so the next
  // allocation would overwrite it. The last block of a flush is still referenced by the
  // flushed metadata (often an incomplete compressed chunk, rewritten elsewhere soon after):
  // a byte of padding keeps it from ever being the end of the file.
  check(H5Fincrement_filesize(s.id, 1), s.name, "cannot pad the file after a flush");
}

void report_destructor_error(const std::string& what, const std::exception& e) {
  std::cerr << "bearingsim: " << what << ": " << e.what() << '\n';
}

// --- attributes ----------------------------------------------------------------------------

void write_attribute(const FileState& s, std::string_view object, std::string_view name, hid_t type,
                     hid_t space, hid_t mem_type, const void* data) {
  const std::string p = normalize(object);
  const std::string n(name);
  if (n.empty()) throw std::invalid_argument("attribute name must not be empty");
  Handle obj = open_object(s, p);
  const std::string what = "attribute '" + n + "' of '" + p + "'";
  // Replacing rather than rewriting in place: the new value may differ in type or length.
  if (check_tri(H5Aexists(obj.get(), n.c_str()), s.name, "cannot look up " + what)) {
    check(H5Adelete(obj.get(), n.c_str()), s.name, "cannot replace " + what);
  }
  Handle attr(check_id(H5Acreate2(obj.get(), n.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                       s.name, "cannot create " + what),
              H5Aclose);
  check(H5Awrite(attr.get(), mem_type, data), s.name, "cannot write " + what);
}

struct OpenAttribute {
  Handle attr, type, space;
  std::string what;
  H5T_class_t type_class = H5T_NO_CLASS;
  H5S_class_t space_class = H5S_NO_CLASS;
  int rank = 0;
};

OpenAttribute open_attribute(const FileState& s, std::string_view object, std::string_view name) {
  const std::string p = normalize(object);
  const std::string n(name);
  Handle obj = open_object(s, p);
  OpenAttribute a;
  a.what = "attribute '" + n + "' of '" + p + "'";
  if (!check_tri(H5Aexists(obj.get(), n.c_str()), s.name, "cannot look up " + a.what)) {
    throw std::runtime_error("HDF5 file '" + s.name + "': no " + a.what);
  }
  a.attr =
      Handle(check_id(H5Aopen(obj.get(), n.c_str(), H5P_DEFAULT), s.name, "cannot open " + a.what),
             H5Aclose);
  a.type = Handle(check_id(H5Aget_type(a.attr.get()), s.name, "cannot read " + a.what), H5Tclose);
  a.space = Handle(check_id(H5Aget_space(a.attr.get()), s.name, "cannot read " + a.what), H5Sclose);
  a.type_class = H5Tget_class(a.type.get());
  a.space_class = H5Sget_simple_extent_type(a.space.get());
  a.rank = H5Sget_simple_extent_ndims(a.space.get());
  return a;
}

AttributeType classify(const OpenAttribute& a) {
  const bool scalar = a.space_class == H5S_SCALAR;
  switch (a.type_class) {
    case H5T_STRING:
      return scalar ? AttributeType::string : AttributeType::other;
    case H5T_FLOAT:
      if (scalar) return AttributeType::float64;
      return a.space_class == H5S_SIMPLE && a.rank == 1 ? AttributeType::float64_vector
                                                        : AttributeType::other;
    case H5T_INTEGER:
      return scalar ? AttributeType::int64 : AttributeType::other;
    default:
      return AttributeType::other;
  }
}

void require_type(const FileState& s, const OpenAttribute& a, AttributeType want,
                  const char* want_text) {
  if (classify(a) != want) {
    throw std::runtime_error("HDF5 file '" + s.name + "': " + a.what + " is not " + want_text);
  }
}

herr_t collect_name(hid_t /*loc*/, const char* name, const void* /*info*/, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

herr_t collect_link(hid_t loc, const char* name, const H5L_info_t* info, void* data) {
  return collect_name(loc, name, info, data);
}

herr_t collect_attribute(hid_t loc, const char* name, const H5A_info_t* info, void* data) {
  return collect_name(loc, name, info, data);
}

}  // namespace

// ===== TimeSeries =============================================================================

struct TimeSeries::Impl final : detail::Writer {
  std::shared_ptr<FileState> file;
  std::string group;
  Shape frame_shape;
  std::size_t frame_size = 1;
  DType dtype = DType::float64;
  std::size_t chunk_frames = 64;
  Handle step_ds, time_ds, value_ds;
  bool attached = false;

  std::vector<std::int64_t> steps;  // the buffer: frames appended but not yet written
  std::vector<double> times;
  std::vector<double> dvalues;  // one of these two is used, as dtype says
  std::vector<std::int64_t> ivalues;
  std::size_t written = 0;
  std::optional<std::int64_t> last_step;

  ~Impl() override {
    if (attached) file->remove(this);
  }

  void require_attached() const {
    if (!attached) {
      throw std::runtime_error("HDF5 file '" + file->name + "': time series '" + group +
                               "' is closed");
    }
  }

  void append(std::int64_t step, double time, const void* frame, DType frame_type) {
    require_attached();
    if (frame_type != dtype) {
      throw std::logic_error("time series '" + group + "' holds " + dtype_name(dtype) +
                             ", a frame of " + dtype_name(frame_type) + " was appended");
    }
    if (last_step && step <= *last_step) {
      throw std::invalid_argument("time series '" + group + "': step " + std::to_string(step) +
                                  " after step " + std::to_string(*last_step) +
                                  "; steps must increase");
    }
    if (!std::isfinite(time)) {
      throw std::invalid_argument("time series '" + group + "': non-finite time at step " +
                                  std::to_string(step));
    }
    steps.push_back(step);
    times.push_back(time);
    if (dtype == DType::float64) {
      const auto* v = static_cast<const double*>(frame);
      dvalues.insert(dvalues.end(), v, v + frame_size);
    } else {
      const auto* v = static_cast<const std::int64_t*>(frame);
      ivalues.insert(ivalues.end(), v, v + frame_size);
    }
    last_step = step;
    // Writing at chunk boundaries (not every chunk_frames appends) keeps the chunks aligned
    // after a flush() that wrote a partial one.
    if ((written + steps.size()) % chunk_frames == 0) write_buffer();
  }

  void write_buffer() override {
    if (steps.empty()) return;
    require_attached();
    const FileState& s = *file;
    const std::size_t n = steps.size();
    const void* values = dtype == DType::float64 ? static_cast<const void*>(dvalues.data())
                                                 : static_cast<const void*>(ivalues.data());
    // `written` moves only once all three succeeded, so a retry after an error rewrites the
    // same rows instead of leaving a gap.
    append_rows(s, value_ds, group + "/value", written, n, frame_shape, dtype, values);
    append_rows(s, time_ds, group + "/time", written, n, {}, DType::float64, times.data());
    append_rows(s, step_ds, group + "/step", written, n, {}, DType::int64, steps.data());
    written += n;
    steps.clear();
    times.clear();
    dvalues.clear();
    ivalues.clear();
  }

  void flush() {
    require_attached();
    write_buffer();
    flush_file(*file);
  }

  void detach() noexcept override {
    step_ds.reset();
    time_ds.reset();
    value_ds.reset();
    attached = false;
  }
};

TimeSeries::TimeSeries(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TimeSeries::TimeSeries(TimeSeries&&) noexcept = default;

TimeSeries& TimeSeries::operator=(TimeSeries&& other) noexcept {
  if (this != &other) {
    TimeSeries old(std::move(*this));  // flushed by its destructor
    impl_ = std::move(other.impl_);
  }
  return *this;
}

TimeSeries::~TimeSeries() {
  if (!impl_ || !impl_->attached) return;
  try {
    impl_->flush();
  } catch (const std::exception& e) {
    report_destructor_error("time series '" + impl_->group + "' lost " +
                                std::to_string(impl_->steps.size()) + " frames",
                            e);
  }
}

namespace {
template <class Impl>
Impl& must(const std::unique_ptr<Impl>& impl, const char* what) {
  if (!impl) throw std::logic_error(std::string("use of a moved-from ") + what);
  return *impl;
}
}  // namespace

void TimeSeries::append(std::int64_t step, double time, const double* frame) {
  must(impl_, "TimeSeries").append(step, time, frame, DType::float64);
}

void TimeSeries::append(std::int64_t step, double time, const std::int64_t* frame) {
  must(impl_, "TimeSeries").append(step, time, frame, DType::int64);
}

void TimeSeries::append(std::int64_t step, double time, std::span<const double> frame) {
  Impl& impl = must(impl_, "TimeSeries");
  if (frame.size() != impl.frame_size) {
    throw std::invalid_argument("time series '" + impl.group + "': frame of " +
                                std::to_string(frame.size()) + " values, expected " +
                                std::to_string(impl.frame_size));
  }
  impl.append(step, time, frame.data(), DType::float64);
}

void TimeSeries::append(std::int64_t step, double time, std::span<const std::int64_t> frame) {
  Impl& impl = must(impl_, "TimeSeries");
  if (frame.size() != impl.frame_size) {
    throw std::invalid_argument("time series '" + impl.group + "': frame of " +
                                std::to_string(frame.size()) + " values, expected " +
                                std::to_string(impl.frame_size));
  }
  impl.append(step, time, frame.data(), DType::int64);
}

void TimeSeries::flush() {
  must(impl_, "TimeSeries").flush();
}

void TimeSeries::close() {
  Impl& impl = must(impl_, "TimeSeries");
  if (!impl.attached) return;
  impl.flush();
  impl.file->remove(&impl);
  impl.detach();
}

const std::string& TimeSeries::group() const {
  return must(impl_, "TimeSeries").group;
}
const Shape& TimeSeries::frame_shape() const {
  return must(impl_, "TimeSeries").frame_shape;
}
std::size_t TimeSeries::frame_size() const {
  return must(impl_, "TimeSeries").frame_size;
}
DType TimeSeries::dtype() const {
  return must(impl_, "TimeSeries").dtype;
}
std::size_t TimeSeries::written_frames() const {
  return must(impl_, "TimeSeries").written;
}
std::size_t TimeSeries::frames() const {
  const Impl& impl = must(impl_, "TimeSeries");
  return impl.written + impl.steps.size();
}

// ===== AppendableColumn =======================================================================

struct AppendableColumn::Impl final : detail::Writer {
  std::shared_ptr<FileState> file;
  std::string path;
  DType dtype = DType::float64;
  std::size_t chunk_rows = 4096;
  Handle ds;
  bool attached = false;
  std::vector<double> dvalues;  // the buffer; one of the two is used, as dtype says
  std::vector<std::int64_t> ivalues;
  std::size_t written = 0;

  ~Impl() override {
    if (attached) file->remove(this);
  }

  std::size_t buffered() const { return dtype == DType::float64 ? dvalues.size() : ivalues.size(); }

  void require_attached() const {
    if (!attached) {
      throw std::runtime_error("HDF5 file '" + file->name + "': column '" + path + "' is closed");
    }
  }

  // Writes the first `rows` buffered rows.
  template <class T>
  void write_rows(std::vector<T>& buffer, std::size_t rows) {
    if (rows == 0) return;
    append_rows(*file, ds, path, written, rows, {}, dtype, buffer.data());
    written += rows;
    buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(rows));
  }

  template <class T>
  void append(std::vector<T>& buffer, std::span<const T> rows, DType rows_type) {
    require_attached();
    if (rows_type != dtype) {
      throw std::logic_error("column '" + path + "' holds " + dtype_name(dtype) + ", " +
                             dtype_name(rows_type) + " rows were appended");
    }
    buffer.insert(buffer.end(), rows.begin(), rows.end());
    // Write whole chunks only, up to the last chunk boundary; the rest waits for more rows.
    const std::size_t boundary = (written + buffer.size()) / chunk_rows * chunk_rows;
    if (boundary > written) write_rows(buffer, boundary - written);
  }

  void write_buffer() override {
    if (buffered() == 0) return;
    require_attached();
    if (dtype == DType::float64) {
      write_rows(dvalues, dvalues.size());
    } else {
      write_rows(ivalues, ivalues.size());
    }
  }

  void flush() {
    require_attached();
    write_buffer();
    flush_file(*file);
  }

  void detach() noexcept override {
    ds.reset();
    attached = false;
  }
};

AppendableColumn::AppendableColumn(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AppendableColumn::AppendableColumn(AppendableColumn&&) noexcept = default;

AppendableColumn& AppendableColumn::operator=(AppendableColumn&& other) noexcept {
  if (this != &other) {
    AppendableColumn old(std::move(*this));
    impl_ = std::move(other.impl_);
  }
  return *this;
}

AppendableColumn::~AppendableColumn() {
  if (!impl_ || !impl_->attached) return;
  try {
    impl_->flush();
  } catch (const std::exception& e) {
    report_destructor_error(
        "column '" + impl_->path + "' lost " + std::to_string(impl_->buffered()) + " rows", e);
  }
}

void AppendableColumn::append(std::span<const double> rows) {
  Impl& impl = must(impl_, "AppendableColumn");
  impl.append(impl.dvalues, rows, DType::float64);
}

void AppendableColumn::append(std::span<const std::int64_t> rows) {
  Impl& impl = must(impl_, "AppendableColumn");
  impl.append(impl.ivalues, rows, DType::int64);
}

void AppendableColumn::flush() {
  must(impl_, "AppendableColumn").flush();
}

void AppendableColumn::close() {
  Impl& impl = must(impl_, "AppendableColumn");
  if (!impl.attached) return;
  impl.flush();
  impl.file->remove(&impl);
  impl.detach();
}

const std::string& AppendableColumn::path() const {
  return must(impl_, "AppendableColumn").path;
}
DType AppendableColumn::dtype() const {
  return must(impl_, "AppendableColumn").dtype;
}
std::size_t AppendableColumn::size() const {
  const Impl& impl = must(impl_, "AppendableColumn");
  return impl.written + impl.buffered();
}

// ===== FrameTable =============================================================================

FrameTable::FrameTable(std::vector<std::string> names, std::vector<AppendableColumn> columns,
                       TimeSeries index)
    : names_(std::move(names)), columns_(std::move(columns)), index_(std::move(index)) {}

AppendableColumn& FrameTable::column(std::string_view name) {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) {
    throw std::out_of_range("frame table has no column '" + std::string(name) + "'");
  }
  return columns_[static_cast<std::size_t>(it - names_.begin())];
}

void FrameTable::end_frame(std::int64_t step, double time) {
  if (columns_.empty()) throw std::logic_error("use of a moved-from FrameTable");
  const std::size_t end = columns_.front().size();
  for (std::size_t i = 1; i < columns_.size(); ++i) {
    if (columns_[i].size() != end) {
      throw std::logic_error("frame table '" + index_.group() + "': column '" + names_[i] +
                             "' has " + std::to_string(columns_[i].size()) + " rows, column '" +
                             names_.front() + "' has " + std::to_string(end));
    }
  }
  const std::int64_t frame[2] = {static_cast<std::int64_t>(rows_),
                                 static_cast<std::int64_t>(end - rows_)};
  index_.append(step, time, frame);
  rows_ = end;
}

void FrameTable::flush() {
  if (columns_.empty()) throw std::logic_error("use of a moved-from FrameTable");
  // One file flush for the whole table rather than one per column.
  for (AppendableColumn& c : columns_) {
    c.impl_->require_attached();
    c.impl_->write_buffer();
  }
  index_.impl_->flush();
}

void FrameTable::close() {
  flush();
  for (AppendableColumn& c : columns_) c.close();
  index_.close();
}

// ===== H5File =================================================================================

H5File::H5File(const std::filesystem::path& path, Mode mode) {
  silence_hdf5_errors();
  auto s = std::make_shared<FileState>();
  s->path = path;
  s->name = path.string();
  s->writable = mode == Mode::create_truncate;

  Handle fapl = make_plist(H5P_FILE_ACCESS, s->name);
  // Strong close: closing the file really closes it (and drops its lock), even if an id
  // leaked somewhere; our writers release theirs first anyway.
  check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), s->name, "cannot set up file access");
  if (s->writable) {
    // By default HDF5's metadata cache evicts (writes) dirty entries whenever it needs room,
    // so a process killed between two flushes can leave metadata that mixes two states.
    // With evictions off, metadata reaches the disk only in H5Fflush/H5Fclose, and what is on
    // disk is always the last flushed, consistent state. The price is that the cache holds
    // all metadata touched since opening: a few kB per dataset and chunk index node.
    H5AC_cache_config_t mdc{};
    mdc.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    check(H5Pget_mdc_config(fapl.get(), &mdc), s->name, "cannot set up the metadata cache");
    mdc.evictions_enabled = false;
    mdc.incr_mode = H5C_incr__off;  // HDF5 requires adaptive resizing off without evictions
    mdc.flash_incr_mode = H5C_flash_incr__off;
    mdc.decr_mode = H5C_decr__off;
    check(H5Pset_mdc_config(fapl.get(), &mdc), s->name, "cannot set up the metadata cache");
    // Freed file space must never be handed out again before the next flush: the flushed
    // metadata may still point at it. It happens to a compressed chunk that flush() wrote
    // incomplete and a later append rewrote, larger, elsewhere (the crash test shows the loss).
    // Without free-space managers or aggregators HDF5 only leaks freed space, except for a
    // block at the very end of the file, which flush_file() guards against.
    Handle fcpl = make_plist(H5P_FILE_CREATE, s->name);
    check(H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, false, 1), s->name,
          "cannot set the file space strategy");
    // No newer library format bound on purpose: superblock version 3 records "open for
    // writing", and a file whose writer was killed would then refuse to open until h5clear.
    // (The space strategy above needs superblock version 2, readable by HDF5 >= 1.10.1.)
    s->id = check_id(H5Fcreate(s->name.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), s->name,
                     "cannot create the file");
  } else {
    s->id = check_id(H5Fopen(s->name.c_str(), H5F_ACC_RDONLY, fapl.get()), s->name,
                     "cannot open the file for reading");
  }
  state_ = std::move(s);
}

H5File::H5File(H5File&& other) noexcept : state_(std::move(other.state_)) {}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    H5File old(std::move(*this));  // closed by its destructor
    state_ = std::move(other.state_);
  }
  return *this;
}

H5File::~H5File() {
  if (!state_) return;
  try {
    close();
  } catch (const std::exception& e) {
    report_destructor_error("closing the HDF5 output", e);
  }
}

bool H5File::is_writable() const {
  return state_ && state_->writable;
}
const std::filesystem::path& H5File::path() const {
  return state().path;
}

detail::FileState& H5File::state() const {
  if (!state_) throw std::logic_error("HDF5 file is not open");
  silence_hdf5_errors();
  return *state_;
}

detail::FileState& H5File::writable_state() const {
  FileState& s = state();
  if (!s.writable) throw std::logic_error("HDF5 file '" + s.name + "' is open read-only");
  return s;
}

void H5File::flush() {
  FileState& s = state();
  if (!s.writable) return;
  for (detail::Writer* w : s.writers) w->write_buffer();
  flush_file(s);
}

void H5File::close() {
  if (!state_) return;
  silence_hdf5_errors();
  std::shared_ptr<FileState> s = std::move(state_);  // closed even if something below throws
  std::exception_ptr first_error;
  for (detail::Writer* w : s->writers) {
    try {
      w->write_buffer();
    } catch (...) {
      if (!first_error) first_error = std::current_exception();
    }
  }
  for (detail::Writer* w : s->writers) w->detach();
  s->writers.clear();
  const herr_t status = H5Fclose(s->id);
  s->id = H5I_INVALID_HID;
  if (first_error) std::rethrow_exception(first_error);
  check(status, s->name, "cannot close the file");
}

void H5File::create_group(std::string_view path) {
  const FileState& s = writable_state();
  make_groups(s, normalize(path));
}

bool H5File::exists(std::string_view path) const {
  return kind_of(state(), normalize(path)) != Kind::missing;
}

bool H5File::is_group(std::string_view path) const {
  return kind_of(state(), normalize(path)) == Kind::group;
}

bool H5File::is_dataset(std::string_view path) const {
  return kind_of(state(), normalize(path)) == Kind::dataset;
}

std::vector<std::string> H5File::children(std::string_view group) const {
  const FileState& s = state();
  const std::string p = normalize(group);
  if (kind_of(s, p) != Kind::group) {
    throw std::runtime_error("HDF5 file '" + s.name + "': '" + p + "' is not a group");
  }
  std::vector<std::string> names;
  hsize_t index = 0;
  check(H5Literate_by_name(s.id, p.c_str(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_link,
                           &names, H5P_DEFAULT),
        s.name, "cannot list group '" + p + "'");
  std::sort(names.begin(), names.end());
  return names;
}

// --- attributes ------------------------------------------------------------------------------

void H5File::set_attribute(std::string_view object, std::string_view name, std::string_view value) {
  const FileState& s = writable_state();
  // Variable-length strings are NUL-terminated: an embedded NUL would silently cut the value.
  if (value.find('\0') != std::string_view::npos) {
    throw std::invalid_argument("attribute '" + std::string(name) + "': string contains NUL");
  }
  Handle type = utf8_string_type(s.name);
  Handle space(check_id(H5Screate(H5S_SCALAR), s.name, "cannot create a dataspace"), H5Sclose);
  const std::string text(value);
  const char* data = text.c_str();
  write_attribute(s, object, name, type.get(), space.get(), type.get(), &data);
}

void H5File::set_attribute(std::string_view object, std::string_view name, double value) {
  const FileState& s = writable_state();
  Handle space(check_id(H5Screate(H5S_SCALAR), s.name, "cannot create a dataspace"), H5Sclose);
  write_attribute(s, object, name, H5T_IEEE_F64LE, space.get(), H5T_NATIVE_DOUBLE, &value);
}

void H5File::set_attribute(std::string_view object, std::string_view name, std::int64_t value) {
  const FileState& s = writable_state();
  Handle space(check_id(H5Screate(H5S_SCALAR), s.name, "cannot create a dataspace"), H5Sclose);
  write_attribute(s, object, name, H5T_STD_I64LE, space.get(), H5T_NATIVE_INT64, &value);
}

void H5File::set_attribute(std::string_view object, std::string_view name,
                           const std::vector<double>& value) {
  const FileState& s = writable_state();
  const hsize_t n = value.size();
  Handle space(check_id(H5Screate_simple(1, &n, nullptr), s.name, "cannot create a dataspace"),
               H5Sclose);
  // HDF5 wants a valid buffer pointer even for zero elements.
  const double dummy = 0.0;
  write_attribute(s, object, name, H5T_IEEE_F64LE, space.get(), H5T_NATIVE_DOUBLE,
                  value.empty() ? &dummy : value.data());
}

bool H5File::has_attribute(std::string_view object, std::string_view name) const {
  const FileState& s = state();
  const std::string p = normalize(object);
  Handle obj = open_object(s, p);
  if (name.empty()) return false;  // HDF5 reports an error rather than "no"
  return check_tri(H5Aexists(obj.get(), std::string(name).c_str()), s.name,
                   "cannot look up attribute '" + std::string(name) + "' of '" + p + "'");
}

std::vector<std::string> H5File::attribute_names(std::string_view object) const {
  const FileState& s = state();
  const std::string p = normalize(object);
  Handle obj = open_object(s, p);
  std::vector<std::string> names;
  hsize_t index = 0;
  check(H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute, &names),
        s.name, "cannot list the attributes of '" + p + "'");
  std::sort(names.begin(), names.end());
  return names;
}

AttributeType H5File::attribute_type(std::string_view object, std::string_view name) const {
  return classify(open_attribute(state(), object, name));
}

std::string H5File::string_attribute(std::string_view object, std::string_view name) const {
  const FileState& s = state();
  OpenAttribute a = open_attribute(s, object, name);
  require_type(s, a, AttributeType::string, "a string");
  const htri_t variable = H5Tis_variable_str(a.type.get());
  if (variable < 0) fail(s.name, "cannot read " + a.what);
  Handle mem(check_id(H5Tcopy(a.type.get()), s.name, "cannot read " + a.what), H5Tclose);
  if (variable > 0) {
    char* text = nullptr;
    check(H5Aread(a.attr.get(), mem.get(), &text), s.name, "cannot read " + a.what);
    std::string out = text != nullptr ? text : "";
    H5free_memory(text);
    return out;
  }
  // Fixed-length strings (as other tools write them) may be padded with NULs or spaces.
  const std::size_t size = H5Tget_size(a.type.get());
  std::string out(size, '\0');
  check(H5Aread(a.attr.get(), mem.get(), out.data()), s.name, "cannot read " + a.what);
  if (const std::size_t nul = out.find('\0'); nul != std::string::npos) out.resize(nul);
  if (H5Tget_strpad(a.type.get()) == H5T_STR_SPACEPAD) {
    out.erase(out.find_last_not_of(' ') + 1);
  }
  return out;
}

double H5File::double_attribute(std::string_view object, std::string_view name) const {
  const FileState& s = state();
  OpenAttribute a = open_attribute(s, object, name);
  require_type(s, a, AttributeType::float64, "a floating-point scalar");
  double value = 0.0;
  check(H5Aread(a.attr.get(), H5T_NATIVE_DOUBLE, &value), s.name, "cannot read " + a.what);
  return value;
}

std::int64_t H5File::int64_attribute(std::string_view object, std::string_view name) const {
  const FileState& s = state();
  OpenAttribute a = open_attribute(s, object, name);
  require_type(s, a, AttributeType::int64, "an integer scalar");
  std::int64_t value = 0;
  check(H5Aread(a.attr.get(), H5T_NATIVE_INT64, &value), s.name, "cannot read " + a.what);
  return value;
}

std::vector<double> H5File::double_vector_attribute(std::string_view object,
                                                    std::string_view name) const {
  const FileState& s = state();
  OpenAttribute a = open_attribute(s, object, name);
  require_type(s, a, AttributeType::float64_vector, "a 1-D floating-point array");
  const hssize_t n = H5Sget_simple_extent_npoints(a.space.get());
  if (n < 0) fail(s.name, "cannot read " + a.what);
  std::vector<double> out(static_cast<std::size_t>(n));
  if (n > 0) {
    check(H5Aread(a.attr.get(), H5T_NATIVE_DOUBLE, out.data()), s.name, "cannot read " + a.what);
  }
  return out;
}

// --- datasets --------------------------------------------------------------------------------

void H5File::write_dataset(std::string_view path, std::span<const double> values,
                           const Shape& shape, const DatasetOptions& options) {
  write_static(writable_state(), path, values.data(), values.size(), shape, DType::float64,
               options);
}

void H5File::write_dataset(std::string_view path, std::span<const std::int64_t> values,
                           const Shape& shape, const DatasetOptions& options) {
  write_static(writable_state(), path, values.data(), values.size(), shape, DType::int64, options);
}

Shape H5File::dataset_shape(std::string_view path) const {
  const FileState& s = state();
  const std::string p = normalize(path);
  Handle ds = open_dataset(s, p);
  Handle space(check_id(H5Dget_space(ds.get()), s.name, "cannot read the shape of '" + p + "'"),
               H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail(s.name, "cannot read the shape of '" + p + "'");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) {
    check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), s.name,
          "cannot read the shape of '" + p + "'");
  }
  return Shape(dims.begin(), dims.end());
}

std::optional<DType> H5File::dataset_dtype(std::string_view path) const {
  const FileState& s = state();
  const std::string p = normalize(path);
  Handle ds = open_dataset(s, p);
  Handle type(check_id(H5Dget_type(ds.get()), s.name, "cannot read the type of '" + p + "'"),
              H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  if (cls == H5T_FLOAT && size == 8) return DType::float64;
  if (cls == H5T_INTEGER && size == 8 && H5Tget_sign(type.get()) == H5T_SGN_2) {
    return DType::int64;
  }
  return std::nullopt;
}

Array<double> H5File::read_double_dataset(std::string_view path) const {
  return read_array<double>(state(), normalize(path), H5T_FLOAT, "floating point");
}

Array<std::int64_t> H5File::read_int64_dataset(std::string_view path) const {
  return read_array<std::int64_t>(state(), normalize(path), H5T_INTEGER, "integer");
}

namespace {
template <class T>
Series<T> read_series(const FileState& s, std::string_view group, H5T_class_t value_class,
                      const char* value_text) {
  const std::string g = normalize(group);
  Series<T> out;
  Array<std::int64_t> step = read_array<std::int64_t>(s, join(g, "step"), H5T_INTEGER, "integer");
  Array<double> time = read_array<double>(s, join(g, "time"), H5T_FLOAT, "floating point");
  out.value = read_array<T>(s, join(g, "value"), value_class, value_text);
  if (step.shape.size() != 1 || time.shape.size() != 1 || out.value.shape.empty()) {
    throw std::runtime_error("HDF5 file '" + s.name + "': '" + g + "' is not a time series");
  }
  const std::size_t frames =
      std::min({step.values.size(), time.values.size(), out.value.shape.front()});
  out.step = std::move(step.values);
  out.step.resize(frames);
  out.time = std::move(time.values);
  out.time.resize(frames);
  const std::size_t per_frame =
      out.value.shape.front() == 0 ? 0 : out.value.values.size() / out.value.shape.front();
  out.value.values.resize(frames * per_frame);
  out.value.shape.front() = frames;
  return out;
}
}  // namespace

Series<double> H5File::read_double_series(std::string_view group) const {
  return read_series<double>(state(), group, H5T_FLOAT, "floating point");
}

Series<std::int64_t> H5File::read_int64_series(std::string_view group) const {
  return read_series<std::int64_t>(state(), group, H5T_INTEGER, "integer");
}

// --- appendable data -------------------------------------------------------------------------

TimeSeries H5File::create_time_series(std::string_view group, const Shape& frame_shape, DType dtype,
                                      const SeriesOptions& options) {
  const std::shared_ptr<FileState> file = state_;
  const FileState& s = writable_state();
  const std::string g = normalize(group);
  check_gzip(options.gzip_level);
  if (options.chunk_frames == 0) throw std::invalid_argument("chunk_frames must be positive");
  // A zero extent cannot be chunked; a per-frame list that may be empty is a FrameTable.
  if (std::find(frame_shape.begin(), frame_shape.end(), 0) != frame_shape.end()) {
    throw std::invalid_argument("time series '" + g + "': frame shape " + shape_text(frame_shape) +
                                " has a zero extent");
  }
  const std::size_t frame_size = checked_product(frame_shape, "time series '" + g + "'");
  make_groups(s, g);
  for (const char* leaf : {"step", "time", "value"}) require_free(s, join(g, leaf));

  auto impl = std::make_unique<TimeSeries::Impl>();
  impl->file = file;
  impl->group = g;
  impl->frame_shape = frame_shape;
  impl->frame_size = frame_size;
  impl->dtype = dtype;
  impl->chunk_frames = options.chunk_frames;
  // step and time are 8 bytes per frame, and both element types are 8 bytes wide.
  const std::size_t scalar_chunk = chunk_frames_for(sizeof(double), options.chunk_frames);
  const std::size_t value_chunk =
      chunk_frames_for(frame_size * sizeof(double), options.chunk_frames);
  impl->step_ds =
      create_extendible(s, join(g, "step"), DType::int64, {}, scalar_chunk, options.gzip_level);
  impl->time_ds =
      create_extendible(s, join(g, "time"), DType::float64, {}, scalar_chunk, options.gzip_level);
  impl->value_ds =
      create_extendible(s, join(g, "value"), dtype, frame_shape, value_chunk, options.gzip_level);
  impl->steps.reserve(options.chunk_frames);
  impl->times.reserve(options.chunk_frames);
  if (dtype == DType::float64) {
    impl->dvalues.reserve(options.chunk_frames * frame_size);
  } else {
    impl->ivalues.reserve(options.chunk_frames * frame_size);
  }
  impl->attached = true;
  file->writers.push_back(impl.get());
  return TimeSeries(std::move(impl));
}

AppendableColumn H5File::create_column(std::string_view path, DType dtype,
                                       const ColumnOptions& options) {
  const std::shared_ptr<FileState> file = state_;
  const FileState& s = writable_state();
  const std::string p = normalize(path);
  check_gzip(options.gzip_level);
  if (options.chunk_rows == 0) throw std::invalid_argument("chunk_rows must be positive");
  make_groups(s, parent_of(p));
  require_free(s, p);

  auto impl = std::make_unique<AppendableColumn::Impl>();
  impl->file = file;
  impl->path = p;
  impl->dtype = dtype;
  impl->chunk_rows = options.chunk_rows;
  impl->ds = create_extendible(s, p, dtype, {}, options.chunk_rows, options.gzip_level);
  impl->attached = true;
  file->writers.push_back(impl.get());
  return AppendableColumn(std::move(impl));
}

FrameTable H5File::create_frame_table(std::string_view group,
                                      const std::vector<ColumnSpec>& columns,
                                      const ColumnOptions& options) {
  const std::string g = normalize(group);
  if (columns.empty()) throw std::invalid_argument("frame table '" + g + "' needs a column");
  std::vector<std::string> names;
  for (const ColumnSpec& c : columns) {
    if (c.name.empty() || c.name.find('/') != std::string::npos || c.name == "frame_rows" ||
        std::find(names.begin(), names.end(), c.name) != names.end()) {
      throw std::invalid_argument("frame table '" + g + "': bad or repeated column name '" +
                                  c.name + "'");
    }
    names.push_back(c.name);
  }
  std::vector<AppendableColumn> made;
  made.reserve(columns.size());
  for (const ColumnSpec& c : columns)
    made.push_back(create_column(join(g, c.name), c.dtype, options));
  TimeSeries index = create_time_series(join(g, "frame_rows"), {2}, DType::int64,
                                        {.chunk_frames = 64, .gzip_level = options.gzip_level});
  return FrameTable(std::move(names), std::move(made), std::move(index));
}

}  // namespace bearingsim::output
