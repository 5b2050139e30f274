// RAII access to the run's HDF5 output file, in an H5MD-like layout:
//   /particles/<group>/<field>/{step,time,value}   and   /observables/<name>/{step,time,value}
// with step int64, time double [s] and value the per-frame array, frame first.
//
// Only apps/output/h5*.cpp see HDF5's C API: this header holds no HDF5 type, so the rest of
// the code base (and its compile times) never depend on hdf5.h.
//
// Crash safety (docs/output.md): a written file lives in three phases.
//  1. Set-up: create() makes ".NAME.partial" beside NAME; groups, attributes, static
//     datasets, series, columns and tables are created. A writer killed now leaves no NAME.
//  2. Streaming: begin_streaming(), or the first append, starts HDF5's single-writer/
//     multiple-reader (SWMR) mode and renames the file to NAME. From here on the file on disk
//     is at every moment a complete HDF5 file holding the frames of the last flush(): HDF5
//     orders its metadata writes, and the metadata cache writes nothing between flushes.
//     Readers (also while the run goes on) open it with SWMR reading, which open_read_only()
//     and the report do by themselves; other tools need `h5py.File(name, "r", swmr=True)`
//     or, after a crash, `h5clear -s`. SWMR allows appends only: new series, columns and
//     tables are refused; groups, attributes and static datasets are kept for close().
//  3. close(): the file is closed (it then opens normally); if changes were kept, they are
//     applied to a copy ".NAME.final.partial", which replaces NAME in one rename.
// The cost: files need HDF5 >= 1.10 to read, a little space is leaked by compressed chunks
// that were flushed incomplete and rewritten, the chunk indexes written so far stay in memory
// (tens of bytes per chunk; chunks are >= 64 KiB), and a finishing copy of the file at close.
//
// Not thread-safe: use an H5File and the writers created from it from one thread at a time.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace bearingsim::output {

// Element types the output layer stores; in the file they are IEEE 754 binary64 and signed
// 64-bit integers, both little-endian, whatever the host.
enum class DType { float64, int64 };

// What an attribute holds, as far as this layer understands it.
enum class AttributeType { string, float64, int64, float64_vector, other };

using Shape = std::vector<std::size_t>;

// A dataset read back: row-major values and the dataset's shape ({} for a scalar).
template <class T>
struct Array {
  std::vector<T> values;
  Shape shape;
};

// A time series read back. `value.shape` is {frames, frame_shape...}. If the writer died
// between writing step, time and value, the three are cut to the frames they all hold.
template <class T>
struct Series {
  std::vector<std::int64_t> step;
  std::vector<double> time;  // [s]
  Array<T> value;
  std::size_t frames() const { return step.size(); }
};

struct DatasetOptions {
  int gzip_level = 0;  // 0 = stored uncompressed (and contiguous); 1..9 = deflate + shuffle
};

struct SeriesOptions {
  // Frames buffered in memory before they are handed to HDF5. The on-disk chunks hold a
  // multiple of this for small frames (>= 64 KiB a chunk) and fewer frames for frames so large
  // that a chunk would exceed 1 MiB.
  std::size_t chunk_frames = 64;
  int gzip_level = 0;  // 0 = off: compression costs the DEM loop time, opt in
};

struct ColumnOptions {
  std::size_t chunk_rows = 4096;  // rows buffered in memory before a write; the chunk length
  int gzip_level = 0;
};

namespace detail {
struct FileState;
}

class TimeSeries;
class AppendableColumn;
class FrameTable;

class H5File {
 public:
  enum class Mode { create_truncate, read_only };

  H5File() = default;  // not open; assign an opened file to it
  H5File(const std::filesystem::path& path, Mode mode);
  static H5File create(const std::filesystem::path& path) { return {path, Mode::create_truncate}; }
  static H5File open_read_only(const std::filesystem::path& path) {
    return {path, Mode::read_only};
  }

  H5File(H5File&&) noexcept;
  H5File& operator=(H5File&&) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  // Flushes the live writers and closes; errors are reported on stderr (a destructor cannot
  // throw). Call close() to get them as exceptions.
  ~H5File();

  bool is_open() const { return state_ != nullptr; }
  bool is_writable() const;
  const std::filesystem::path& path() const;

  // Writes every live writer's buffer, then flushes HDF5 so the file is complete on disk.
  void flush();
  // Fixes the layout and starts HDF5's SWMR writing; the file appears under its name. Called
  // by the first append if not before. From then on, creating a series, column or table
  // throws std::logic_error, and groups, attributes and static datasets are deferred to
  // close() (reading the file meanwhile does not see them).
  void begin_streaming();
  bool is_streaming() const;
  // flush() and close. Writers created from this file stay valid objects but throw on use.
  void close();

  // --- structure ----------------------------------------------------------------------------
  // Paths are absolute ("/observables/ball_load"); a missing leading '/' means the same.
  // Creates the group and any missing parents; an existing group is fine, anything else at
  // one of those paths is an error.
  void create_group(std::string_view path);
  bool exists(std::string_view path) const;  // false if any component is missing
  bool is_group(std::string_view path) const;
  bool is_dataset(std::string_view path) const;
  std::vector<std::string> children(std::string_view group) const;  // names, sorted

  // --- attributes, on the file ("/"), a group or a dataset; writing replaces ----------------
  void set_attribute(std::string_view object, std::string_view name, std::string_view value);
  void set_attribute(std::string_view object, std::string_view name, const char* value) {
    set_attribute(object, name, std::string_view(value));
  }
  void set_attribute(std::string_view object, std::string_view name, double value);
  void set_attribute(std::string_view object, std::string_view name, std::int64_t value);
  // Any other integer (int, std::size_t...) is stored as int64, never silently as a double.
  template <std::integral I>
  requires(!std::same_as<I, bool> &&
           !std::same_as<I, std::int64_t>) void set_attribute(std::string_view object,
                                                              std::string_view name, I value) {
    set_attribute(object, name, checked_int64(value));
  }
  // Always a 1-D array attribute, even with one or zero elements.
  void set_attribute(std::string_view object, std::string_view name,
                     const std::vector<double>& value);
  void set_attribute(std::string_view object, std::string_view name,
                     const std::vector<std::int64_t>& value);
  // A 1-D array of variable-length UTF-8 strings (e.g. H5MD's box `boundary`).
  void set_attribute(std::string_view object, std::string_view name,
                     const std::vector<std::string>& value);

  bool has_attribute(std::string_view object, std::string_view name) const;
  std::vector<std::string> attribute_names(std::string_view object) const;  // sorted
  AttributeType attribute_type(std::string_view object, std::string_view name) const;
  // Each throws std::runtime_error if the attribute is missing or of another type.
  std::string string_attribute(std::string_view object, std::string_view name) const;
  double double_attribute(std::string_view object, std::string_view name) const;
  std::int64_t int64_attribute(std::string_view object, std::string_view name) const;
  std::vector<double> double_vector_attribute(std::string_view object, std::string_view name) const;

  // --- static datasets, written once -------------------------------------------------------
  // shape {} is a scalar; the product of shape must equal values.size(). Parent groups are
  // created; an existing object at `path` is an error (output is written once, not patched).
  void write_dataset(std::string_view path, std::span<const double> values, const Shape& shape,
                     const DatasetOptions& options = {});
  void write_dataset(std::string_view path, std::span<const std::int64_t> values,
                     const Shape& shape, const DatasetOptions& options = {});

  Shape dataset_shape(std::string_view path) const;
  // nullopt for element types other than floating point / integer numbers.
  std::optional<DType> dataset_dtype(std::string_view path) const;
  // Floating-point datasets only (any width), respectively integer datasets only.
  Array<double> read_double_dataset(std::string_view path) const;
  Array<std::int64_t> read_int64_dataset(std::string_view path) const;

  // --- appendable data ---------------------------------------------------------------------
  // Creates <group>/step, <group>/time and <group>/value (value: {frames, frame_shape...}).
  // frame_shape {} makes a scalar series. The group must not already hold a series.
  TimeSeries create_time_series(std::string_view group, const Shape& frame_shape,
                                DType dtype = DType::float64, const SeriesOptions& options = {});
  // A dataset (rows, row_shape...) that grows as rows are appended: row_shape {} makes it a
  // flat 1-D column, {2} a column of positions (rows, 2).
  AppendableColumn create_column(std::string_view path, DType dtype,
                                 const ColumnOptions& options = {}, const Shape& row_shape = {});

  struct ColumnSpec {
    std::string name;
    DType dtype;
    Shape row_shape = {};  // as create_column's
  };
  // A variable-length per-frame table (e.g. the micro-contact list): one AppendableColumn per
  // spec at <group>/<name>, plus the int64 time series <group>/frame_rows whose value is
  // {offset, count}: frame k's rows are [offset, offset + count) of every column.
  FrameTable create_frame_table(std::string_view group, const std::vector<ColumnSpec>& columns,
                                const ColumnOptions& options = {});

  // Reads <group>/{step,time,value}.
  Series<double> read_double_series(std::string_view group) const;
  Series<std::int64_t> read_int64_series(std::string_view group) const;

 private:
  template <std::integral I>
  static std::int64_t checked_int64(I value);
  detail::FileState& state() const;           // throws if not open
  detail::FileState& writable_state() const;  // throws if not open or read-only
  std::shared_ptr<detail::FileState> state_;
};

// Frames of a fixed shape, appended in order. Obtained from H5File::create_time_series.
class TimeSeries {
 public:
  TimeSeries(TimeSeries&&) noexcept;
  TimeSeries& operator=(TimeSeries&&) noexcept;
  ~TimeSeries();  // flush(); errors go to stderr

  // `frame` holds frame_size() values, row-major. The pointer overload matching the series'
  // dtype must be used (std::logic_error otherwise); steps must strictly increase.
  void append(std::int64_t step, double time, const double* frame);
  void append(std::int64_t step, double time, const std::int64_t* frame);
  // As above, and checks that the span holds exactly one frame.
  void append(std::int64_t step, double time, std::span<const double> frame);
  void append(std::int64_t step, double time, std::span<const std::int64_t> frame);

  void flush();  // writes the buffered frames and flushes the file
  void close();  // flush() and detach: later use throws

  const std::string& group() const;
  const Shape& frame_shape() const;
  std::size_t frame_size() const;  // values per frame (1 for a scalar series)
  DType dtype() const;
  std::size_t frames() const;          // appended so far, buffered or not
  std::size_t written_frames() const;  // of which already handed to HDF5

  struct Impl;

 private:
  friend class H5File;
  friend class FrameTable;
  explicit TimeSeries(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A growing dataset of rows (1-D, or rows of a fixed shape). Obtained from H5File::create_column
// or a FrameTable.
class AppendableColumn {
 public:
  AppendableColumn(AppendableColumn&&) noexcept;
  AppendableColumn& operator=(AppendableColumn&&) noexcept;
  ~AppendableColumn();  // flush(); errors go to stderr

  // The overload must match the column's dtype, and `rows` hold whole rows (a multiple of
  // the row shape's size; std::logic_error otherwise).
  void append(std::span<const double> rows);
  void append(std::span<const std::int64_t> rows);
  void append(double row) { append(std::span<const double>(&row, 1)); }
  void append(std::int64_t row) { append(std::span<const std::int64_t>(&row, 1)); }
  template <std::integral I>
  requires(!std::same_as<I, bool> && !std::same_as<I, std::int64_t>) void append(I row) {
    append(static_cast<std::int64_t>(row));
  }

  void flush();  // writes the buffered rows and flushes the file
  void close();

  const std::string& path() const;
  DType dtype() const;
  std::size_t size() const;  // rows appended so far, buffered or not

  struct Impl;

 private:
  friend class H5File;
  friend class FrameTable;
  explicit AppendableColumn(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Columns of equal length plus the per-frame row index; see H5File::create_frame_table.
// Usage per frame: append that frame's rows to every column, then end_frame(step, time).
class FrameTable {
 public:
  FrameTable(FrameTable&&) noexcept = default;
  FrameTable& operator=(FrameTable&&) noexcept = default;
  ~FrameTable() = default;  // the members flush themselves

  AppendableColumn& column(std::string_view name);  // std::out_of_range if unknown
  AppendableColumn& column(std::size_t index) { return columns_.at(index); }
  std::size_t column_count() const { return columns_.size(); }

  // Closes the current frame: every column must have grown by the same number of rows since
  // the previous end_frame (std::logic_error otherwise, naming the columns).
  void end_frame(std::int64_t step, double time);
  // Rows appended since the last end_frame are buffered too, but they belong to no frame yet.
  void flush();
  void close();

  std::size_t frames() const { return index_.frames(); }
  std::size_t rows() const { return rows_; }  // rows in the frames ended so far

 private:
  friend class H5File;
  FrameTable(std::vector<std::string> names, std::vector<AppendableColumn> columns,
             TimeSeries index);
  std::vector<std::string> names_;
  std::vector<AppendableColumn> columns_;
  TimeSeries index_;
  std::size_t rows_ = 0;
};

template <std::integral I>
std::int64_t H5File::checked_int64(I value) {
  if constexpr (std::is_unsigned_v<I> && sizeof(I) >= sizeof(std::int64_t)) {
    if (value > static_cast<I>(std::numeric_limits<std::int64_t>::max())) {
      throw std::out_of_range("attribute value does not fit into int64");
    }
  }
  return static_cast<std::int64_t>(value);
}

}  // namespace bearingsim::output
