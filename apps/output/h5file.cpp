// The file itself: opening, flushing, closing, structure, attributes, static datasets and
// reading. The project's only users of HDF5's C API are apps/output/h5*.cpp; see h5file.hpp.
#include "apps/output/h5_detail.hpp"

namespace bearingsim::output {

using namespace detail;

namespace {

// DIR/.NAME + suffix. Built by appending: GCC 12 warns falsely (-Wrestrict) about
// `"." + std::string` at -O3.
std::filesystem::path hidden_sibling(const std::filesystem::path& path, const char* suffix) {
  std::string name(1, '.');
  name += path.filename().string();
  name += suffix;
  return path.parent_path() / name;
}

using Change = std::function<void(const FileState&)>;

// A structure change: made now, or, once the file streams (SWMR allows no new objects or
// attributes), at close on the finished copy.
void change_or_defer(FileState& s, Change change) {
  if (s.streaming) {
    s.deferred.push_back(std::move(change));
  } else {
    change(s);
  }
}

void check_static(const std::string& p, std::size_t count, const Shape& shape,
                  const DatasetOptions& options) {
  check_gzip(options.gzip_level);
  if (checked_product(shape, "dataset '" + p + "'") != count) {
    throw std::invalid_argument("dataset '" + p + "': shape " + shape_text(shape) + " needs " +
                                std::to_string(checked_product(shape, p)) + " values, got " +
                                std::to_string(count));
  }
}

void write_static(const FileState& s, std::string_view path, const void* data, std::size_t count,
                  const Shape& shape, DType dtype, const DatasetOptions& options) {
  const std::string p = normalize(path);
  check_static(p, count, shape, options);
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

// The extent of a dataspace, one entry a dimension (none for a scalar).
std::vector<hsize_t> extent_dims(const FileState& s, hid_t space, const std::string& p) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail(s.name, "cannot read the shape of '" + p + "'");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) {
    check(H5Sget_simple_extent_dims(space, dims.data(), nullptr), s.name,
          "cannot read the shape of '" + p + "'");
  }
  return dims;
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
  const std::vector<hsize_t> dims = extent_dims(s, space.get(), p);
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

// ===== H5File =================================================================================

H5File::H5File(const std::filesystem::path& path, Mode mode) {
  silence_hdf5_errors();
  auto s = std::make_shared<FileState>();
  s->path = path;
  s->name = path.string();
  s->writable = mode == Mode::create_truncate;

  if (s->writable) {
    Handle fapl = file_access(s->name, true);
    // Freed file space must never be handed out again before the next flush: the flushed
    // metadata may still point at it. It happens to a compressed chunk that flush() wrote
    // incomplete and a later append rewrote, larger, elsewhere (the crash test shows the loss).
    // Without free-space managers or aggregators HDF5 only leaks freed space, except for a
    // block at the very end of the file, which flush_file() guards against.
    Handle fcpl = make_plist(H5P_FILE_CREATE, s->name);
    check(H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, false, 1), s->name,
          "cannot set the file space strategy");
    // Set up under a hidden name: until streaming starts a killed writer leaves a file that
    // needs h5clear, and no reader should ever find it under the real name.
    s->partial = hidden_sibling(path, ".partial");
    s->id = check_id(H5Fcreate(s->partial.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), s->name,
                     "cannot create the file");
  } else {
    Handle fapl = file_access(s->name, false);
    s->id = H5Fopen(s->name.c_str(), H5F_ACC_RDONLY, fapl.get());
    if (s->id < 0) {
      // A file still being streamed, or whose writer died while streaming, opens only for
      // SWMR reading (its superblock says "open for SWMR writing").
      H5Eclear2(H5E_DEFAULT);
      s->id = check_id(H5Fopen(s->name.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.get()),
                       s->name, "cannot open the file for reading");
    }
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

void H5File::begin_streaming() {
  start_streaming(writable_state());
}

bool H5File::is_streaming() const {
  return state_ && state_->streaming;
}

namespace {

// Applies the structure changes made while streaming to a copy of the closed file and puts
// the copy in its place: readers see the streamed file or the final one, never a mix, and a
// writer killed meanwhile leaves the streamed file intact.
void apply_deferred(const FileState& s) {
  const std::filesystem::path copy = hidden_sibling(s.path, ".final.partial");
  std::error_code ec;
  std::filesystem::copy_file(s.path, copy, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) {
    throw std::runtime_error("HDF5 file '" + s.name +
                             "': cannot copy it to finish it: " + ec.message());
  }
  FileState final_state;
  final_state.path = s.path;
  final_state.name = s.name;
  final_state.writable = true;
  Handle fapl = file_access(s.name, true);
  final_state.id =
      check_id(H5Fopen(copy.c_str(), H5F_ACC_RDWR, fapl.get()), s.name, "cannot reopen to finish");
  try {
    for (const auto& change : s.deferred) change(final_state);
  } catch (...) {
    H5Fclose(final_state.id);
    std::filesystem::remove(copy, ec);
    throw;
  }
  check(H5Fclose(final_state.id), s.name, "cannot close the finished file");
  std::filesystem::rename(copy, s.path, ec);
  if (ec) {
    throw std::runtime_error("HDF5 file '" + s.name +
                             "': cannot move the finished file into place: " + ec.message());
  }
}

}  // namespace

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
  if (!s->writable) return;
  if (!s->streaming) {
    std::error_code ec;
    std::filesystem::rename(s->partial, s->path, ec);
    if (ec) {
      throw std::runtime_error("HDF5 file '" + s->name +
                               "': cannot move it into place: " + ec.message());
    }
  } else if (!s->deferred.empty()) {
    apply_deferred(*s);
  }
}

void H5File::create_group(std::string_view path) {
  change_or_defer(writable_state(),
                  [p = normalize(path)](const FileState& s) { make_groups(s, p); });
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
  // Variable-length strings are NUL-terminated: an embedded NUL would silently cut the value.
  if (value.find('\0') != std::string_view::npos) {
    throw std::invalid_argument("attribute '" + std::string(name) + "': string contains NUL");
  }
  change_or_defer(writable_state(), [object = std::string(object), name = std::string(name),
                                     text = std::string(value)](const FileState& s) {
    Handle type = utf8_string_type(s.name);
    Handle space(check_id(H5Screate(H5S_SCALAR), s.name, "cannot create a dataspace"), H5Sclose);
    const char* data = text.c_str();
    write_attribute(s, object, name, type.get(), space.get(), type.get(), &data);
  });
}

void H5File::set_attribute(std::string_view object, std::string_view name, double value) {
  change_or_defer(writable_state(), [object = std::string(object), name = std::string(name),
                                     value](const FileState& s) {
    Handle space(check_id(H5Screate(H5S_SCALAR), s.name, "cannot create a dataspace"), H5Sclose);
    write_attribute(s, object, name, H5T_IEEE_F64LE, space.get(), H5T_NATIVE_DOUBLE, &value);
  });
}

void H5File::set_attribute(std::string_view object, std::string_view name, std::int64_t value) {
  change_or_defer(writable_state(), [object = std::string(object), name = std::string(name),
                                     value](const FileState& s) {
    Handle space(check_id(H5Screate(H5S_SCALAR), s.name, "cannot create a dataspace"), H5Sclose);
    write_attribute(s, object, name, H5T_STD_I64LE, space.get(), H5T_NATIVE_INT64, &value);
  });
}

void H5File::set_attribute(std::string_view object, std::string_view name,
                           const std::vector<double>& value) {
  change_or_defer(writable_state(), [object = std::string(object), name = std::string(name),
                                     value](const FileState& s) {
    const hsize_t n = value.size();
    Handle space(check_id(H5Screate_simple(1, &n, nullptr), s.name, "cannot create a dataspace"),
                 H5Sclose);
    // HDF5 wants a valid buffer pointer even for zero elements.
    const double dummy = 0.0;
    write_attribute(s, object, name, H5T_IEEE_F64LE, space.get(), H5T_NATIVE_DOUBLE,
                    value.empty() ? &dummy : value.data());
  });
}

void H5File::set_attribute(std::string_view object, std::string_view name,
                           const std::vector<std::int64_t>& value) {
  change_or_defer(writable_state(), [object = std::string(object), name = std::string(name),
                                     value](const FileState& s) {
    const hsize_t n = value.size();
    Handle space(check_id(H5Screate_simple(1, &n, nullptr), s.name, "cannot create a dataspace"),
                 H5Sclose);
    const std::int64_t dummy = 0;
    write_attribute(s, object, name, H5T_STD_I64LE, space.get(), H5T_NATIVE_INT64,
                    value.empty() ? &dummy : value.data());
  });
}

void H5File::set_attribute(std::string_view object, std::string_view name,
                           const std::vector<std::string>& value) {
  for (const std::string& v : value)
    if (v.find('\0') != std::string::npos)
      throw std::invalid_argument("attribute '" + std::string(name) + "': string contains NUL");
  change_or_defer(writable_state(), [object = std::string(object), name = std::string(name),
                                     value](const FileState& s) {
    Handle type = utf8_string_type(s.name);
    const hsize_t n = value.size();
    Handle space(check_id(H5Screate_simple(1, &n, nullptr), s.name, "cannot create a dataspace"),
                 H5Sclose);
    std::vector<const char*> data;
    for (const std::string& v : value) data.push_back(v.c_str());
    const char* dummy = "";
    write_attribute(s, object, name, type.get(), space.get(), type.get(),
                    data.empty() ? static_cast<const void*>(&dummy) : data.data());
  });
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

namespace {
template <class T>
void write_or_defer(FileState& s, std::string_view path, std::span<const T> values,
                    const Shape& shape, DType dtype, const DatasetOptions& options) {
  if (!s.streaming) {
    write_static(s, path, values.data(), values.size(), shape, dtype, options);
    return;
  }
  check_static(normalize(path), values.size(), shape, options);  // fail now, not at close
  s.deferred.push_back([path = std::string(path),
                        values = std::vector<T>(values.begin(), values.end()), shape, dtype,
                        options](const FileState& f) {
    write_static(f, path, values.data(), values.size(), shape, dtype, options);
  });
}
}  // namespace

void H5File::write_dataset(std::string_view path, std::span<const double> values,
                           const Shape& shape, const DatasetOptions& options) {
  write_or_defer(writable_state(), path, values, shape, DType::float64, options);
}

void H5File::write_dataset(std::string_view path, std::span<const std::int64_t> values,
                           const Shape& shape, const DatasetOptions& options) {
  write_or_defer(writable_state(), path, values, shape, DType::int64, options);
}

Shape H5File::dataset_shape(std::string_view path) const {
  const FileState& s = state();
  const std::string p = normalize(path);
  Handle ds = open_dataset(s, p);
  Handle space(check_id(H5Dget_space(ds.get()), s.name, "cannot read the shape of '" + p + "'"),
               H5Sclose);
  const std::vector<hsize_t> dims = extent_dims(s, space.get(), p);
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

}  // namespace bearingsim::output
