// Round trips through the HDF5 output layer: everything written must read back with the same
// values, shapes and element types, also from a file whose writer was killed after a flush.
#include "apps/output/h5file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace bearingsim::output {
namespace {

namespace fs = std::filesystem;

class H5FileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("bearingsim_h5_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name) const { return dir_ / name; }

  fs::path dir_;
};

// Frame k of a series: distinct, non-trivial values so that a shifted or misplaced frame shows.
double value_at(std::size_t frame, std::size_t i) {
  return std::sin(0.37 * static_cast<double>(frame) + 1.3) * 1e3 + static_cast<double>(i) * 0.125;
}

std::vector<double> frame_values(std::size_t frame, std::size_t size) {
  std::vector<double> v(size);
  for (std::size_t i = 0; i < size; ++i) v[i] = value_at(frame, i);
  return v;
}

template <class F>
void expect_throw_containing(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST_F(H5FileTest, GroupsAreCreatedOnDemandAndListed) {
  const fs::path path = file("groups.h5");
  {
    H5File f = H5File::create(path);
    EXPECT_TRUE(f.is_open());
    EXPECT_TRUE(f.is_writable());
    EXPECT_EQ(f.path(), path);
    f.create_group("/observables/ball_load");
    f.create_group("observables//torque/");    // same normalisation as "/observables/torque"
    f.create_group("/observables/ball_load");  // already there: fine
    f.create_group("/particles/outer_ring");
    const double xy[] = {1.0, 2.0};
    f.write_dataset("/particles/outer_ring/radius", xy, {2});
    EXPECT_THROW(f.create_group("/particles/outer_ring/radius/x"), std::runtime_error);
  }
  H5File f = H5File::open_read_only(path);
  EXPECT_FALSE(f.is_writable());
  EXPECT_TRUE(f.exists("/"));
  EXPECT_TRUE(f.is_group("/"));
  EXPECT_TRUE(f.exists("/observables/ball_load"));
  EXPECT_TRUE(f.is_group("/observables/torque"));
  EXPECT_FALSE(f.exists("/observables/missing"));
  EXPECT_FALSE(f.exists("/nowhere/at/all"));  // missing intermediate groups
  EXPECT_TRUE(f.is_dataset("/particles/outer_ring/radius"));
  EXPECT_FALSE(f.is_group("/particles/outer_ring/radius"));
  EXPECT_FALSE(f.exists("/particles/outer_ring/radius/below_a_dataset"));
  EXPECT_EQ(f.children("/"), (std::vector<std::string>{"observables", "particles"}));
  EXPECT_EQ(f.children("/observables"), (std::vector<std::string>{"ball_load", "torque"}));
  EXPECT_TRUE(f.children("/observables/torque").empty());
  EXPECT_THROW(f.children("/particles/outer_ring/radius"), std::runtime_error);
  EXPECT_THROW(f.exists("/a/../b"), std::invalid_argument);
}

TEST_F(H5FileTest, ErrorsNameTheFileAndHdf5StaysQuiet) {
  const fs::path missing = file("does_not_exist.h5");
  ::testing::internal::CaptureStderr();
  expect_throw_containing([&] { H5File::open_read_only(missing); }, missing.string());
  expect_throw_containing([&] { H5File::open_read_only(missing); }, "cannot open");
  const fs::path no_dir = file("no/such/dir/out.h5");
  expect_throw_containing([&] { H5File::create(no_dir); }, no_dir.string());
  { std::ofstream(file("not_hdf5.h5")) << "plain text, not HDF5\n"; }
  EXPECT_THROW(H5File::open_read_only(file("not_hdf5.h5")), std::runtime_error);
  {
    H5File f = H5File::create(file("ok.h5"));
    expect_throw_containing([&] { f.read_double_dataset("/absent"); }, "/absent");
    expect_throw_containing([&] { f.double_attribute("/", "absent"); }, "absent");
  }
  // HDF5's default handler would have printed its error stack for each failure above.
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(H5FileTest, ReadOnlyFileRefusesWrites) {
  const fs::path path = file("ro.h5");
  H5File::create(path).close();
  H5File f = H5File::open_read_only(path);
  EXPECT_THROW(f.create_group("/g"), std::logic_error);
  EXPECT_THROW(f.set_attribute("/", "status", "running"), std::logic_error);
  EXPECT_THROW(f.create_time_series("/observables/x", {}), std::logic_error);
  const double v = 1.0;
  EXPECT_THROW(f.write_dataset("/d", std::span<const double>(&v, 1), {1}), std::logic_error);
  EXPECT_FALSE(f.exists("/g"));
}

TEST_F(H5FileTest, MoveTransfersOwnershipAndClosedFileRejectsUse) {
  const fs::path path = file("move.h5");
  H5File a = H5File::create(path);
  a.set_attribute("/", "n", std::int64_t{7});
  H5File b = std::move(a);
  EXPECT_FALSE(a.is_open());  // NOLINT(bugprone-use-after-move): documented moved-from state
  EXPECT_THROW(a.exists("/"), std::logic_error);
  EXPECT_TRUE(b.is_open());
  H5File c;
  c = std::move(b);
  EXPECT_EQ(c.int64_attribute("/", "n"), 7);
  c.close();
  EXPECT_FALSE(c.is_open());
  c.close();  // closing twice is harmless
  EXPECT_EQ(H5File::open_read_only(path).int64_attribute("/", "n"), 7);
}

TEST_F(H5FileTest, AttributesRoundTripAndCanBeOverwritten) {
  const fs::path path = file("attrs.h5");
  {
    H5File f = H5File::create(path);
    f.create_group("/observables/ball_load");
    f.set_attribute("/", "status", "running");
    f.set_attribute("/", "bearing", std::string("6204 deep groove"));
    f.set_attribute("/", "seed", std::int64_t{-1234567890123});
    f.set_attribute("/", "balls", 8);  // an int is stored as int64, not as a double
    f.set_attribute("/", "big", std::size_t{1} << 40);
    f.set_attribute("/", "dt", 2.5e-9);
    f.set_attribute("/observables/ball_load", "unit", "N");
    f.set_attribute("/observables/ball_load", "angles", std::vector<double>{0.0, 0.5, -1.25});
    f.set_attribute("/observables/ball_load", "one", std::vector<double>{3.0});
    f.set_attribute("/observables/ball_load", "none", std::vector<double>{});
    f.set_attribute("/", "label", "µm — ünïcode");
    f.set_attribute("/", "inf", INFINITY);

    // A run overwrites its status at the end, with a longer string.
    f.set_attribute("/", "status", "interrupted");
    // Overwriting may change the type too.
    f.set_attribute("/", "dt", "not a number any more");
    EXPECT_THROW(f.set_attribute("/", "bad", std::string_view("a\0b", 3)), std::invalid_argument);
    EXPECT_THROW(f.set_attribute("/no/such/group", "x", 1.0), std::runtime_error);
    EXPECT_THROW(f.set_attribute("/", "", 1.0), std::invalid_argument);
    // Attributes on a dataset as well.
    const std::int64_t ids[] = {4, 5, 6};
    f.write_dataset("/particles/ring/id", ids, {3});
    f.set_attribute("/particles/ring/id", "unit", "1");
  }
  H5File f = H5File::open_read_only(path);
  EXPECT_EQ(f.string_attribute("/", "status"), "interrupted");
  EXPECT_EQ(f.string_attribute("/", "bearing"), "6204 deep groove");
  EXPECT_EQ(f.string_attribute("/", "label"), "µm — ünïcode");
  EXPECT_EQ(f.int64_attribute("/", "seed"), -1234567890123);
  EXPECT_EQ(f.attribute_type("/", "balls"), AttributeType::int64);
  EXPECT_EQ(f.int64_attribute("/", "balls"), 8);
  EXPECT_EQ(f.int64_attribute("/", "big"), std::int64_t{1} << 40);
  EXPECT_EQ(f.double_attribute("/", "inf"), INFINITY);
  EXPECT_EQ(f.attribute_type("/", "dt"), AttributeType::string);
  EXPECT_EQ(f.string_attribute("/", "dt"), "not a number any more");
  EXPECT_EQ(f.string_attribute("/observables/ball_load", "unit"), "N");
  EXPECT_EQ(f.double_vector_attribute("/observables/ball_load", "angles"),
            (std::vector<double>{0.0, 0.5, -1.25}));
  EXPECT_EQ(f.attribute_type("/observables/ball_load", "one"), AttributeType::float64_vector);
  EXPECT_EQ(f.double_vector_attribute("/observables/ball_load", "one"), std::vector<double>{3.0});
  EXPECT_TRUE(f.double_vector_attribute("/observables/ball_load", "none").empty());
  EXPECT_EQ(f.string_attribute("/particles/ring/id", "unit"), "1");

  EXPECT_EQ(f.attribute_names("/"), (std::vector<std::string>{"balls", "bearing", "big", "dt",
                                                              "inf", "label", "seed", "status"}));
  EXPECT_TRUE(f.has_attribute("/", "seed"));
  EXPECT_FALSE(f.has_attribute("/", "bad"));
  EXPECT_FALSE(f.has_attribute("/", ""));

  // Typed getters refuse other types instead of converting.
  EXPECT_THROW(f.double_attribute("/", "seed"), std::runtime_error);
  EXPECT_THROW(f.int64_attribute("/", "inf"), std::runtime_error);
  EXPECT_THROW(f.string_attribute("/", "seed"), std::runtime_error);
  EXPECT_THROW(f.double_attribute("/observables/ball_load", "angles"), std::runtime_error);
  EXPECT_THROW(f.double_vector_attribute("/", "inf"), std::runtime_error);
  EXPECT_THROW(f.string_attribute("/", "missing"), std::runtime_error);
}

TEST_F(H5FileTest, StaticDatasetsKeepValuesShapesAndTypes) {
  const fs::path path = file("static.h5");
  std::vector<double> xy(5 * 2);
  for (std::size_t i = 0; i < xy.size(); ++i) xy[i] = 0.1 * static_cast<double>(i) - 0.3;
  const std::vector<std::int64_t> ids{-3, 0, 9'000'000'000'000, 4};
  {
    H5File f = H5File::create(path);
    f.write_dataset("/particles/outer_ring/position", xy, {5, 2});
    f.write_dataset("/particles/outer_ring/id", ids, {4});
    f.write_dataset("/particles/outer_ring/matrix", ids, {2, 2});
    const double mass = 0.0283;
    f.write_dataset("/scalar", std::span<const double>(&mass, 1), {});
    f.write_dataset("/empty", std::span<const double>(), {0, 2});

    EXPECT_THROW(f.write_dataset("/particles/outer_ring/id", ids, {4}), std::runtime_error);
    EXPECT_THROW(f.write_dataset("/wrong_shape", ids, {3}), std::invalid_argument);
    EXPECT_THROW(f.write_dataset("/wrong_shape", ids, {2, 3}), std::invalid_argument);
    EXPECT_FALSE(f.exists("/wrong_shape"));
    EXPECT_THROW(f.write_dataset("/gz", ids, {4}, {.gzip_level = 10}), std::invalid_argument);
  }
  H5File f = H5File::open_read_only(path);
  const Array<double> pos = f.read_double_dataset("/particles/outer_ring/position");
  EXPECT_EQ(pos.shape, (Shape{5, 2}));
  EXPECT_EQ(pos.values, xy);
  EXPECT_EQ(f.dataset_dtype("/particles/outer_ring/position"), DType::float64);

  const Array<std::int64_t> id = f.read_int64_dataset("/particles/outer_ring/id");
  EXPECT_EQ(id.shape, (Shape{4}));
  EXPECT_EQ(id.values, ids);
  EXPECT_EQ(f.dataset_dtype("/particles/outer_ring/id"), DType::int64);
  EXPECT_EQ(f.dataset_shape("/particles/outer_ring/matrix"), (Shape{2, 2}));
  EXPECT_EQ(f.read_int64_dataset("/particles/outer_ring/matrix").values, ids);

  const Array<double> scalar = f.read_double_dataset("/scalar");
  EXPECT_TRUE(scalar.shape.empty());
  EXPECT_EQ(scalar.values, std::vector<double>{0.0283});
  const Array<double> empty = f.read_double_dataset("/empty");
  EXPECT_EQ(empty.shape, (Shape{0, 2}));
  EXPECT_TRUE(empty.values.empty());

  // No silent conversion between the two element types.
  EXPECT_THROW(f.read_double_dataset("/particles/outer_ring/id"), std::runtime_error);
  EXPECT_THROW(f.read_int64_dataset("/particles/outer_ring/position"), std::runtime_error);
}

TEST_F(H5FileTest, CompressionShrinksTheFileAndRoundTrips) {
  // Smooth data over many chunks: compressible, and larger than one 1 MiB chunk.
  const std::size_t rows = 150'000;
  std::vector<double> v(rows * 2);
  for (std::size_t i = 0; i < rows; ++i) {
    v[2 * i] = static_cast<double>(i / 100);
    v[2 * i + 1] = -1.0;
  }
  {
    H5File raw = H5File::create(file("raw.h5"));
    raw.write_dataset("/d", v, {rows, 2});
    H5File gz = H5File::create(file("gz.h5"));
    gz.write_dataset("/d", v, {rows, 2}, {.gzip_level = 6});
  }
  const auto raw_size = fs::file_size(file("raw.h5"));
  const auto gz_size = fs::file_size(file("gz.h5"));
  EXPECT_GT(raw_size, v.size() * sizeof(double));
  EXPECT_LT(gz_size * 10, raw_size) << "gzip did not compress: " << gz_size << " vs " << raw_size;
  H5File gz = H5File::open_read_only(file("gz.h5"));
  const Array<double> back = gz.read_double_dataset("/d");
  EXPECT_EQ(back.shape, (Shape{rows, 2}));
  EXPECT_EQ(back.values, v);
}

TEST_F(H5FileTest, TimeSeriesAppendAcrossChunkBoundaries) {
  const fs::path path = file("series.h5");
  const std::size_t frames = 23;  // five full chunks of 4 and a partial one
  const std::size_t n = 3;
  {
    H5File f = H5File::create(path);
    TimeSeries scalar =
        f.create_time_series("/observables/torque", {}, DType::float64, {.chunk_frames = 4});
    TimeSeries vec =
        f.create_time_series("/observables/ball_load", {n}, DType::float64, {.chunk_frames = 4});
    TimeSeries pos = f.create_time_series("/particles/balls/position", {n, 2}, DType::float64,
                                          {.chunk_frames = 4, .gzip_level = 4});
    TimeSeries count =
        f.create_time_series("/observables/contacts", {n}, DType::int64, {.chunk_frames = 4});
    EXPECT_EQ(vec.frame_shape(), (Shape{n}));
    EXPECT_EQ(pos.frame_size(), 2 * n);
    EXPECT_EQ(scalar.frame_size(), 1u);
    EXPECT_EQ(count.dtype(), DType::int64);
    EXPECT_EQ(vec.group(), "/observables/ball_load");
    for (std::size_t k = 0; k < frames; ++k) {
      const auto step = static_cast<std::int64_t>(10 * k + 5);
      const double t = 1e-6 * static_cast<double>(k);
      const double torque = value_at(k, 0);
      scalar.append(step, t, &torque);
      vec.append(step, t, frame_values(k, n));
      pos.append(step, t, frame_values(k, 2 * n).data());
      std::vector<std::int64_t> c(n);
      for (std::size_t i = 0; i < n; ++i) c[i] = static_cast<std::int64_t>(k * 100 + i);
      count.append(step, t, c);
      // Written in whole chunks, the rest stays buffered.
      EXPECT_EQ(vec.frames(), k + 1);
      EXPECT_EQ(vec.written_frames(), (k + 1) / 4 * 4);
    }
    // The buffered three frames are written by the destructors.
  }
  H5File f = H5File::open_read_only(path);
  EXPECT_EQ(f.children("/observables/ball_load"),
            (std::vector<std::string>{"step", "time", "value"}));
  EXPECT_EQ(f.dataset_dtype("/observables/ball_load/step"), DType::int64);
  EXPECT_EQ(f.dataset_dtype("/observables/ball_load/time"), DType::float64);
  EXPECT_EQ(f.dataset_dtype("/observables/ball_load/value"), DType::float64);
  EXPECT_EQ(f.dataset_dtype("/observables/contacts/value"), DType::int64);
  EXPECT_EQ(f.dataset_shape("/observables/torque/value"), (Shape{frames}));
  EXPECT_EQ(f.dataset_shape("/observables/ball_load/value"), (Shape{frames, n}));
  EXPECT_EQ(f.dataset_shape("/particles/balls/position/value"), (Shape{frames, n, 2}));
  EXPECT_EQ(f.dataset_shape("/observables/ball_load/step"), (Shape{frames}));

  const Series<double> torque = f.read_double_series("/observables/torque");
  const Series<double> load = f.read_double_series("/observables/ball_load");
  const Series<double> pos = f.read_double_series("/particles/balls/position");
  const Series<std::int64_t> count = f.read_int64_series("/observables/contacts");
  ASSERT_EQ(load.frames(), frames);
  ASSERT_EQ(pos.value.values.size(), frames * n * 2);
  ASSERT_EQ(count.value.values.size(), frames * n);
  for (std::size_t k = 0; k < frames; ++k) {
    EXPECT_EQ(load.step[k], static_cast<std::int64_t>(10 * k + 5));
    EXPECT_EQ(load.time[k], 1e-6 * static_cast<double>(k));
    EXPECT_EQ(torque.value.values[k], value_at(k, 0));
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(load.value.values[k * n + i], value_at(k, i)) << "frame " << k;
      EXPECT_EQ(count.value.values[k * n + i], static_cast<std::int64_t>(k * 100 + i));
    }
    for (std::size_t i = 0; i < 2 * n; ++i) {
      EXPECT_EQ(pos.value.values[k * 2 * n + i], value_at(k, i)) << "frame " << k;
    }
  }
  EXPECT_EQ(count.step, load.step);
}

TEST_F(H5FileTest, FlushMidChunkThenKeepAppending) {
  const fs::path path = file("flush.h5");
  const std::size_t n = 2;
  {
    H5File f = H5File::create(path);
    TimeSeries s = f.create_time_series("/observables/x", {n}, DType::float64,
                                        {.chunk_frames = 4, .gzip_level = 1});
    for (std::size_t k = 0; k < 17; ++k) {
      s.append(static_cast<std::int64_t>(k), static_cast<double>(k), frame_values(k, n));
      if (k == 5 || k == 6 || k == 13) {
        s.flush();
        EXPECT_EQ(s.written_frames(), k + 1);
      }
    }
    EXPECT_EQ(s.written_frames(), 16u);  // chunks stay aligned after the partial flushes
    s.close();
    EXPECT_THROW(s.append(100, 100.0, frame_values(0, n)), std::runtime_error);
  }
  H5File f = H5File::open_read_only(path);
  const Series<double> s = f.read_double_series("/observables/x");
  ASSERT_EQ(s.frames(), 17u);
  EXPECT_EQ(s.value.shape, (Shape{17, n}));
  for (std::size_t k = 0; k < 17; ++k) {
    EXPECT_EQ(s.step[k], static_cast<std::int64_t>(k));
    EXPECT_EQ(s.value.values[k * n + 1], value_at(k, 1));
  }
}

TEST_F(H5FileTest, TimeSeriesRejectsBadInput) {
  H5File f = H5File::create(file("bad.h5"));
  TimeSeries s = f.create_time_series("/observables/x", {3});
  // The group already holds a series.
  EXPECT_THROW(f.create_time_series("/observables/x", {3}), std::runtime_error);
  const std::vector<double> frame{1.0, 2.0, 3.0};
  s.append(10, 0.0, frame);
  EXPECT_THROW(s.append(10, 1.0, frame), std::invalid_argument);  // step must increase
  EXPECT_THROW(s.append(9, 1.0, frame), std::invalid_argument);
  EXPECT_THROW(s.append(11, NAN, frame), std::invalid_argument);
  EXPECT_THROW(s.append(11, 1.0, std::vector<double>{1.0, 2.0}), std::invalid_argument);
  const std::int64_t ints[3] = {1, 2, 3};
  EXPECT_THROW(s.append(11, 1.0, ints), std::logic_error);  // dtype mismatch
  EXPECT_EQ(s.frames(), 1u);
  // Bad shapes are refused up front; once appending has started (SWMR), any new series.
  EXPECT_THROW(f.create_time_series("/observables/y", {0}), std::invalid_argument);
  EXPECT_THROW(f.create_time_series("/observables/y", {3}), std::logic_error);
  EXPECT_THROW(f.create_time_series("/observables/y", {}, DType::float64, {.chunk_frames = 0}),
               std::invalid_argument);
  EXPECT_FALSE(f.exists("/observables/y/value"));
  TimeSeries moved = std::move(s);
  EXPECT_THROW(s.frames(), std::logic_error);  // NOLINT(bugprone-use-after-move)
  moved.append(11, 1.0, frame);
  EXPECT_EQ(moved.frames(), 2u);
}

TEST_F(H5FileTest, ClosingTheFileFlushesLiveWriters) {
  const fs::path path = file("order.h5");
  H5File f = H5File::create(path);
  TimeSeries s = f.create_time_series("/observables/x", {});
  AppendableColumn c = f.create_column("/table/col", DType::int64);
  for (int k = 0; k < 5; ++k) {
    const double v = k * 1.5;
    s.append(k, k * 0.1, &v);
    c.append(k);
  }
  f.close();  // the writers outlive the file: their buffers are written first
  EXPECT_THROW(s.append(5, 0.5, std::vector<double>{1.0}), std::runtime_error);
  EXPECT_THROW(c.append(std::int64_t{5}), std::runtime_error);
  EXPECT_THROW(s.flush(), std::runtime_error);

  H5File r = H5File::open_read_only(path);
  const Series<double> back = r.read_double_series("/observables/x");
  EXPECT_EQ(back.step, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(back.value.values, (std::vector<double>{0.0, 1.5, 3.0, 4.5, 6.0}));
  EXPECT_EQ(r.read_int64_dataset("/table/col").values, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
}

TEST_F(H5FileTest, ColumnsGrowAcrossChunks) {
  const fs::path path = file("columns.h5");
  std::vector<double> expected_d;
  std::vector<std::int64_t> expected_i;
  {
    H5File f = H5File::create(path);
    AppendableColumn d = f.create_column("/table/force", DType::float64, {.chunk_rows = 8});
    AppendableColumn i = f.create_column("/table/ball", DType::int64, {.chunk_rows = 8});
    EXPECT_THROW(f.create_column("/table/force", DType::float64), std::runtime_error);
    EXPECT_EQ(d.path(), "/table/force");
    EXPECT_EQ(i.dtype(), DType::int64);
    std::mt19937 rng(42);
    for (int round = 0; round < 12; ++round) {
      const std::size_t rows = rng() % 13;  // 0..12 rows: crosses boundaries irregularly
      std::vector<double> block(rows);
      for (double& x : block) x = std::ldexp(static_cast<double>(rng()), -20);
      d.append(block);
      expected_d.insert(expected_d.end(), block.begin(), block.end());
      for (std::size_t r = 0; r < rows; ++r) {
        i.append(static_cast<int>(rng() % 1000) - 500);  // any integer type becomes int64
        expected_i.push_back(0);
      }
      if (round == 5) d.flush();
    }
    EXPECT_EQ(d.size(), expected_d.size());
    EXPECT_THROW(d.append(std::int64_t{1}), std::logic_error);
    EXPECT_THROW(i.append(1.0), std::logic_error);
    EXPECT_THROW(f.create_column("/table/zero", DType::float64, {.chunk_rows = 0}),
                 std::invalid_argument);
    EXPECT_THROW(f.create_column("/table/late", DType::float64), std::logic_error);
  }
  H5File f = H5File::open_read_only(path);
  const Array<double> d = f.read_double_dataset("/table/force");
  EXPECT_EQ(d.shape, (Shape{expected_d.size()}));
  EXPECT_EQ(d.values, expected_d);
  // Re-run the generator for the integers written alongside.
  std::mt19937 rng(42);
  std::size_t at = 0;
  for (int round = 0; round < 12; ++round) {
    const std::size_t rows = rng() % 13;
    for (std::size_t r = 0; r < rows; ++r) rng();
    for (std::size_t r = 0; r < rows; ++r) {
      expected_i[at++] = static_cast<std::int64_t>(static_cast<int>(rng() % 1000) - 500);
    }
  }
  const Array<std::int64_t> i = f.read_int64_dataset("/table/ball");
  EXPECT_EQ(i.values, expected_i);
  EXPECT_EQ(f.dataset_dtype("/table/ball"), DType::int64);
}

// A column of (rows, 2) positions (the micro-contacts' `position`): whole rows only, across
// chunk boundaries, read back as (rows, 2) in the order appended.
TEST_F(H5FileTest, ColumnsOfPositionsKeepTheirRows) {
  const fs::path path = file("positions.h5");
  std::vector<double> expected;
  {
    H5File f = H5File::create(path);
    AppendableColumn xy =
        f.create_column("/table/position", DType::float64, {.chunk_rows = 4}, {2});
    EXPECT_THROW(f.create_column("/table/none", DType::float64, {}, {0}), std::invalid_argument);
    for (std::size_t rows : {3u, 0u, 5u, 1u, 4u}) {  // 13 rows over chunks of 4
      std::vector<double> block(2 * rows);
      for (std::size_t v = 0; v < block.size(); ++v) block[v] = double(expected.size() + v) + 0.25;
      xy.append(block);
      expected.insert(expected.end(), block.begin(), block.end());
    }
    EXPECT_EQ(xy.size(), 13u);  // rows, not values
    EXPECT_THROW(xy.append(std::vector<double>{1.0, 2.0, 3.0}), std::logic_error);  // 1.5 rows
    EXPECT_EQ(xy.size(), 13u);
  }
  H5File f = H5File::open_read_only(path);
  const Array<double> back = f.read_double_dataset("/table/position");
  EXPECT_EQ(back.shape, (Shape{13, 2}));
  EXPECT_EQ(back.values, expected);
}

TEST_F(H5FileTest, FrameTableStoresVariableLengthFrames) {
  const fs::path path = file("contacts.h5");
  const std::vector<std::size_t> rows_per_frame{3, 0, 5, 1, 0, 0, 9, 2};
  auto force = [](std::size_t frame, std::size_t r) { return 100.0 * frame + 0.5 * r; };
  {
    H5File f = H5File::create(path);
    FrameTable t = f.create_frame_table("/observables/micro_contacts",
                                        {{"ball", DType::int64},
                                         {"race", DType::int64},
                                         {"particle", DType::int64},
                                         {"normal_force", DType::float64}},
                                        {.chunk_rows = 4});
    EXPECT_EQ(t.column_count(), 4u);
    for (std::size_t k = 0; k < rows_per_frame.size(); ++k) {
      for (std::size_t r = 0; r < rows_per_frame[k]; ++r) {
        t.column("ball").append(static_cast<std::int64_t>(r % 8));
        t.column("race").append(static_cast<std::int64_t>(r % 2));
        t.column(2).append(static_cast<std::int64_t>(1000 * k + r));
        t.column("normal_force").append(force(k, r));
      }
      t.end_frame(static_cast<std::int64_t>(k) * 50, static_cast<double>(k) * 1e-5);
      if (k == 3) t.flush();
    }
    EXPECT_EQ(t.frames(), rows_per_frame.size());
    EXPECT_EQ(t.rows(), 20u);
    t.column("ball").append(std::int64_t{1});  // one column ahead of the others
    EXPECT_THROW(t.end_frame(1000, 1.0), std::logic_error);
    EXPECT_THROW(t.column("nope"), std::out_of_range);
    EXPECT_THROW(f.create_frame_table("/t2", {{"a", DType::int64}, {"a", DType::int64}}),
                 std::invalid_argument);
    EXPECT_THROW(f.create_frame_table("/t3", {}), std::invalid_argument);
  }
  H5File f = H5File::open_read_only(path);
  const Series<std::int64_t> index = f.read_int64_series("/observables/micro_contacts/frame_rows");
  ASSERT_EQ(index.frames(), rows_per_frame.size());
  EXPECT_EQ(index.value.shape, (Shape{rows_per_frame.size(), 2}));
  const Array<double> fn = f.read_double_dataset("/observables/micro_contacts/normal_force");
  const Array<std::int64_t> particle = f.read_int64_dataset("/observables/micro_contacts/particle");
  // The extra row appended after the last end_frame was written, but belongs to no frame.
  EXPECT_EQ(f.read_int64_dataset("/observables/micro_contacts/ball").values.size(), 21u);
  EXPECT_EQ(fn.values.size(), 20u);
  std::int64_t expected_offset = 0;
  for (std::size_t k = 0; k < rows_per_frame.size(); ++k) {
    const std::int64_t offset = index.value.values[2 * k];
    const std::int64_t count = index.value.values[2 * k + 1];
    EXPECT_EQ(offset, expected_offset);
    EXPECT_EQ(count, static_cast<std::int64_t>(rows_per_frame[k]));
    EXPECT_EQ(index.step[k], static_cast<std::int64_t>(k) * 50);
    for (std::int64_t r = 0; r < count; ++r) {
      const auto row = static_cast<std::size_t>(offset + r);
      EXPECT_EQ(fn.values[row], force(k, static_cast<std::size_t>(r)));
      EXPECT_EQ(particle.values[row], static_cast<std::int64_t>(1000 * k) + r);
    }
    expected_offset += count;
  }
}

TEST_F(H5FileTest, ReadingASeriesCutsItToTheFramesAllThreeHold) {
  // As if a writer had died between writing value and step: the reader must not misalign.
  const fs::path path = file("ragged.h5");
  {
    H5File f = H5File::create(path);
    const std::vector<std::int64_t> step{1, 2, 3};
    const std::vector<double> time{0.1, 0.2, 0.3, 0.4};
    const std::vector<double> value{1, 2, 3, 4, 5, 6, 7, 8};
    f.write_dataset("/s/step", step, {3});
    f.write_dataset("/s/time", time, {4});
    f.write_dataset("/s/value", value, {4, 2});
  }
  const Series<double> s = H5File::open_read_only(path).read_double_series("/s");
  EXPECT_EQ(s.frames(), 3u);
  EXPECT_EQ(s.time, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(s.value.shape, (Shape{3, 2}));
  EXPECT_EQ(s.value.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
}

// What the killed writer does: `flushed` frames of `series` series of frame shape {n} (plus
// three rows a frame in each of `columns` columns), a flush, `unflushed` more frames, death.
struct CrashPlan {
  std::size_t series = 3;
  std::size_t n = 3;
  std::size_t columns = 1;
  std::size_t column_chunk = 8;
  std::size_t flushed = 10;
  std::size_t unflushed = 0;
  int gzip = 0;
};

std::int64_t column_value(std::size_t column, std::size_t row) {
  return static_cast<std::int64_t>(1'000'000 * column + row);
}

void write_then_die(const fs::path& path, const CrashPlan& plan) {
  const pid_t pid = ::fork();
  ASSERT_NE(pid, -1);
  if (pid == 0) {
    try {
      H5File f = H5File::create(path);
      f.set_attribute("/", "status", "running");
      std::vector<TimeSeries> series;
      for (std::size_t j = 0; j < plan.series; ++j) {
        series.push_back(f.create_time_series("/observables/s" + std::to_string(j), {plan.n},
                                              DType::float64,
                                              {.chunk_frames = 4, .gzip_level = plan.gzip}));
      }
      std::vector<AppendableColumn> columns;
      for (std::size_t j = 0; j < plan.columns; ++j) {
        columns.push_back(
            f.create_column("/table/c" + std::to_string(j), DType::int64,
                            {.chunk_rows = plan.column_chunk, .gzip_level = plan.gzip}));
      }
      for (std::size_t k = 0; k < plan.flushed + plan.unflushed; ++k) {
        if (k == plan.flushed) f.flush();
        for (std::size_t j = 0; j < plan.series; ++j) {
          series[j].append(static_cast<std::int64_t>(k), static_cast<double>(k),
                           frame_values(k + j, plan.n));
        }
        for (std::size_t j = 0; j < plan.columns; ++j) {
          for (std::size_t r = 0; r < 3; ++r) columns[j].append(column_value(j, 3 * k + r));
        }
      }
      if (plan.unflushed == 0) f.flush();
      // Changed after the last flush: a reader must still see "running".
      f.set_attribute("/", "status", "complete");
      // Die with the file and all writers open: no destructor, no atexit handler runs.
      ::_exit(0);
    } catch (...) {
      ::_exit(3);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "the child failed to write";
}

// The file must hold exactly the state of the flush: later frames never reached the metadata.
void expect_flushed_state(const fs::path& path, const CrashPlan& plan) {
  H5File f = H5File::open_read_only(path);
  EXPECT_EQ(f.string_attribute("/", "status"), "running");
  for (std::size_t j = 0; j < plan.series; ++j) {
    const std::string g = "/observables/s" + std::to_string(j);
    const Series<double> s = f.read_double_series(g);
    ASSERT_EQ(s.frames(), plan.flushed) << g;
    ASSERT_EQ(f.dataset_shape(g + "/value"), (Shape{plan.flushed, plan.n})) << g;
    for (std::size_t k = 0; k < plan.flushed; ++k) {
      EXPECT_EQ(s.step[k], static_cast<std::int64_t>(k));
      EXPECT_EQ(s.time[k], static_cast<double>(k));
      for (std::size_t i = 0; i < plan.n; ++i) {
        ASSERT_EQ(s.value.values[k * plan.n + i], value_at(k + j, i)) << g << " frame " << k;
      }
    }
  }
  for (std::size_t j = 0; j < plan.columns; ++j) {
    const std::string c = "/table/c" + std::to_string(j);
    const Array<std::int64_t> col = f.read_int64_dataset(c);
    ASSERT_EQ(col.values.size(), 3 * plan.flushed) << c;
    for (std::size_t r = 0; r < col.values.size(); ++r) {
      ASSERT_EQ(col.values[r], column_value(j, r)) << c << " row " << r;
    }
  }
}

TEST_F(H5FileTest, KilledAfterFlushKeepsTheFlushedFrames) {
  const fs::path path = file("killed.h5");
  const CrashPlan plan;
  write_then_die(path, plan);
  expect_flushed_state(path, plan);
}

TEST_F(H5FileTest, KilledBetweenFlushesKeepsTheFlushedFrames) {
  // After the flush, appends keep extending the datasets and adding chunks (one per column
  // row): far more metadata than HDF5's default cache holds, which would make it write some.
  const fs::path path = file("killed_late.h5");
  const CrashPlan plan{
      .series = 20, .n = 16, .columns = 200, .column_chunk = 1, .flushed = 10, .unflushed = 200};
  write_then_die(path, plan);
  expect_flushed_state(path, plan);
  // The dead writer left no lock behind: the file can be written again.
  H5File again = H5File::create(path);
  EXPECT_TRUE(again.is_open());
}

TEST_F(H5FileTest, KilledBetweenFlushesWithCompression) {
  // The flush wrote incomplete compressed chunks, which later appends rewrite, larger,
  // elsewhere in the file: the space of the flushed copies must not be handed out again.
  const fs::path path = file("killed_gzip.h5");
  const CrashPlan plan{.series = 20,
                       .n = 16,
                       .columns = 2,
                       .column_chunk = 8,
                       .flushed = 10,
                       .unflushed = 3000,
                       .gzip = 6};
  write_then_die(path, plan);
  expect_flushed_state(path, plan);
}

TEST_F(H5FileTest, KilledAfterTheLastFlushedChunkWasRewritten) {
  // One compressed column: the incomplete chunk of the flush is the last block of the file,
  // and the first block freed after it. HDF5 would shrink the file over it and put the
  // rewritten chunk at the same place, under the flushed metadata's feet.
  const fs::path path = file("killed_tail.h5");
  const CrashPlan plan{
      .series = 0, .columns = 1, .column_chunk = 8, .flushed = 10, .unflushed = 100, .gzip = 6};
  write_then_die(path, plan);
  expect_flushed_state(path, plan);
}

TEST_F(H5FileTest, StreamingFileIsReadableWhileWrittenAndChangesWaitForClose) {
  const fs::path path = file("live.h5");
  H5File w = H5File::create(path);
  w.set_attribute("/", "status", "running");
  TimeSeries s = w.create_time_series("/s", {2}, DType::float64, {.chunk_frames = 4});
  // Set-up happens under a hidden name: no reader can find a file that needs h5clear.
  EXPECT_FALSE(fs::exists(path));
  s.append(0, 0.0, frame_values(0, 2));  // the first append starts SWMR writing
  EXPECT_TRUE(w.is_streaming());
  EXPECT_TRUE(fs::exists(path));
  for (std::size_t k = 1; k < 6; ++k) s.append(std::int64_t(k), double(k), frame_values(k, 2));
  w.flush();
  w.set_attribute("/", "status", "complete");  // kept for close(): SWMR adds no attributes
  w.write_dataset("/final/spectrum", std::vector<double>{1.0, 2.0}, {2});
  {
    const H5File r = H5File::open_read_only(path);  // opens as an SWMR reader
    const Series<double> seen = r.read_double_series("/s");
    ASSERT_EQ(seen.frames(), 6u);
    for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(seen.value.values[2 * k + 1], value_at(k, 1));
    EXPECT_EQ(r.string_attribute("/", "status"), "running");
    EXPECT_FALSE(r.exists("/final"));
  }
  EXPECT_THROW(w.write_dataset("/final/bad", std::vector<double>{1.0}, {2}), std::invalid_argument);
  w.close();
  const H5File r = H5File::open_read_only(path);
  EXPECT_EQ(r.string_attribute("/", "status"), "complete");
  EXPECT_EQ(r.read_double_dataset("/final/spectrum").values, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(r.read_double_series("/s").frames(), 6u);
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename(), "live.h5") << "a leftover: " << entry.path();
}

TEST_F(H5FileTest, KilledAtRandomMomentsOfAFlushLoopLeavesAConsistentFile) {
  // A writer that appends and flushes as fast as it can, killed at random moments (which
  // land inside flushes too): every kill must leave a file whose series read back whole.
  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> delay_us(2'000, 60'000);
  for (int trial = 0; trial < 12; ++trial) {
    const fs::path path = file("kill_" + std::to_string(trial) + ".h5");
    const pid_t pid = ::fork();
    ASSERT_NE(pid, -1);
    if (pid == 0) {
      H5File f = H5File::create(path);
      f.set_attribute("/", "status", "running");
      std::vector<TimeSeries> series;
      for (int j = 0; j < 8; ++j)
        series.push_back(f.create_time_series("/s" + std::to_string(j), {5}, DType::float64,
                                              {.chunk_frames = 3}));
      for (std::size_t k = 0;; ++k) {
        for (int j = 0; j < 8; ++j)
          series[std::size_t(j)].append(std::int64_t(k), double(k), frame_values(k, 5));
        f.flush();
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(random)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status));
    if (!fs::exists(path)) continue;  // killed in the set-up, before the first append
    SCOPED_TRACE("trial " + std::to_string(trial));
    const H5File r = H5File::open_read_only(path);
    EXPECT_EQ(r.string_attribute("/", "status"), "running");
    for (int j = 0; j < 8; ++j) {
      const Series<double> s = r.read_double_series("/s" + std::to_string(j));
      for (std::size_t k = 0; k < s.frames(); ++k) {
        ASSERT_EQ(s.step[k], std::int64_t(k));
        for (std::size_t i = 0; i < 5; ++i) ASSERT_EQ(s.value.values[5 * k + i], value_at(k, i));
      }
    }
  }
}

}  // namespace
}  // namespace bearingsim::output
