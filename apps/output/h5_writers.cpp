// The appending writers: TimeSeries, AppendableColumn, FrameTable, and the H5File calls that
// create them. See h5file.hpp for the layout and the guarantees.
#include "apps/output/h5_detail.hpp"

namespace bearingsim::output {

using namespace detail;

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
    start_streaming(*file);  // the first append fixes the layout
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
// SWMR allows no new datasets once writing has started.
void require_layout_open(const FileState& s, const std::string& what) {
  if (s.streaming) {
    throw std::logic_error("HDF5 file '" + s.name + "': cannot " + what +
                           ": the layout is fixed once appending has started");
  }
}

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
  Shape row_shape;           // {} = one value a row; {2} = two (a position)
  std::size_t row_size = 1;  // values a row
  std::size_t chunk_rows = 4096;
  Handle ds;
  bool attached = false;
  std::vector<double> dvalues;  // the buffer; one of the two is used, as dtype says
  std::vector<std::int64_t> ivalues;
  std::size_t written = 0;

  ~Impl() override {
    if (attached) file->remove(this);
  }

  // Rows buffered (whole rows: append takes whole rows only).
  std::size_t buffered() const {
    return (dtype == DType::float64 ? dvalues.size() : ivalues.size()) / row_size;
  }

  void require_attached() const {
    if (!attached) {
      throw std::runtime_error("HDF5 file '" + file->name + "': column '" + path + "' is closed");
    }
  }

  // Writes the first `rows` buffered rows.
  template <class T>
  void write_rows(std::vector<T>& buffer, std::size_t rows) {
    if (rows == 0) return;
    append_rows(*file, ds, path, written, rows, row_shape, dtype, buffer.data());
    written += rows;
    buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(rows * row_size));
  }

  template <class T>
  void append(std::vector<T>& buffer, std::span<const T> rows, DType rows_type) {
    require_attached();
    start_streaming(*file);  // the first append fixes the layout
    if (rows_type != dtype) {
      throw std::logic_error("column '" + path + "' holds " + dtype_name(dtype) + ", " +
                             dtype_name(rows_type) + " rows were appended");
    }
    if (rows.size() % row_size != 0) {
      throw std::logic_error("column '" + path + "' has rows of " + std::to_string(row_size) +
                             " values, " + std::to_string(rows.size()) + " values were appended");
    }
    buffer.insert(buffer.end(), rows.begin(), rows.end());
    // Write whole chunks only, up to the last chunk boundary; the rest waits for more rows.
    const std::size_t boundary = (written + buffered()) / chunk_rows * chunk_rows;
    if (boundary > written) write_rows(buffer, boundary - written);
  }

  void write_buffer() override {
    if (buffered() == 0) return;
    require_attached();
    if (dtype == DType::float64) {
      write_rows(dvalues, buffered());
    } else {
      write_rows(ivalues, buffered());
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
  require_layout_open(s, "create the time series '" + g + "'");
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
  // H5MD's unit of the time element; time is always seconds here.
  set_attribute(join(g, "time"), "unit", "s");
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
                                       const ColumnOptions& options, const Shape& row_shape) {
  const std::shared_ptr<FileState> file = state_;
  const FileState& s = writable_state();
  const std::string p = normalize(path);
  check_gzip(options.gzip_level);
  if (options.chunk_rows == 0) throw std::invalid_argument("chunk_rows must be positive");
  require_layout_open(s, "create the column '" + p + "'");
  make_groups(s, parent_of(p));
  require_free(s, p);

  auto impl = std::make_unique<AppendableColumn::Impl>();
  impl->file = file;
  impl->path = p;
  impl->dtype = dtype;
  impl->row_shape = row_shape;
  impl->row_size = checked_product(row_shape, "column '" + p + "'");
  if (impl->row_size == 0) {
    throw std::invalid_argument("column '" + p + "': row shape " + shape_text(row_shape) +
                                " has a zero extent");
  }
  impl->chunk_rows = options.chunk_rows;
  impl->ds = create_extendible(s, p, dtype, row_shape, options.chunk_rows, options.gzip_level);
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
    made.push_back(create_column(join(g, c.name), c.dtype, options, c.row_shape));
  TimeSeries index = create_time_series(join(g, "frame_rows"), {2}, DType::int64,
                                        {.chunk_frames = 64, .gzip_level = options.gzip_level});
  return FrameTable(std::move(names), std::move(made), std::move(index));
}

}  // namespace bearingsim::output
