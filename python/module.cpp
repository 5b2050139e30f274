// _bearingsim: the Python package's C++ part. It binds only the entry points the CLI's
// `run`, `sweep` and `keys` commands call (run_command.hpp, sweep.hpp, scene.hpp), so the
// run's internals can change under it; everything else is Python (python/bearingsim/,
// docs/python.md). Bad input raises bearingsim.SceneError with the CLI's one-line message
// (its exit-2 cases), any other failure bearingsim.SimulationError.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands/compare.hpp"
#include "commands/measurement.hpp"
#include "commands/sweep.hpp"
#include "output/run_folder.hpp"
#include "run/run_command.hpp"
#include "scene/scene.hpp"
#include "version.hpp"

namespace py = pybind11;
namespace app = bearingsim::app;

namespace {

// The Python exception classes live in bearingsim/errors.py (the reader raises them too).
[[noreturn]] void raise_python(const char* name, const std::string& message) {
  const py::object type = py::module_::import("bearingsim.errors").attr(name);
  PyErr_SetString(type.ptr(), app::one_line(message).c_str());
  throw py::error_already_set();
}

// Calls `body` without the GIL and turns the CLI's error classes into Python exceptions:
// the exit-2 ones (main.cpp) into SceneError, every other into SimulationError.
template <class Body>
auto translating_errors(Body&& body) {
  try {
    py::gil_scoped_release release;
    return body();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const app::SceneError& e) {
    raise_python("SceneError", e.what());
  } catch (const bearingsim::output::OutputPathError& e) {
    raise_python("SceneError", e.what());
  } catch (const std::invalid_argument& e) {
    raise_python("SceneError", e.what());
  } catch (const std::exception& e) {
    raise_python("SimulationError", e.what());
  }
}

// A Python progress callback called from the run loop: with the GIL, and an exception it
// raises stops the run as an interruption would (the run's SIGINT handler is installed
// then) and is raised again once the run has returned.
struct ProgressRelay {
  py::object callback;
  std::optional<py::error_already_set> error;

  void operator()(double fraction) {
    if (error) return;
    py::gil_scoped_acquire gil;
    try {
      callback(fraction);
    } catch (py::error_already_set& e) {
      error = std::move(e);
      std::raise(SIGINT);
    }
  }
};

py::dict run(const std::string& scene, const std::vector<std::string>& overrides,
             const std::string& out, bool overwrite, bool quiet, const py::object& progress,
             const std::optional<std::string>& netlists, bool allow_large_memory) {
  app::RunRequest request;
  request.scene_path = scene;
  request.overrides = overrides;
  request.allow_large_memory = allow_large_memory;
  request.options.out_dir = out;
  request.options.quiet = quiet;
  request.options.overwrite = overwrite;
  if (netlists) request.options.netlists_dir = *netlists;
  ProgressRelay relay{progress, std::nullopt};
  if (!progress.is_none()) request.options.on_progress = [&relay](double f) { relay(f); };
  const app::RunOutcome outcome = translating_errors([&] { return app::run_request(request); });
  if (relay.error) throw std::move(*relay.error);
  py::dict result;
  result["status"] = outcome.status;
  result["exit_code"] = outcome.exit_code;
  result["error"] = app::one_line(outcome.error);
  result["summary_json"] = outcome.summary.is_null() ? std::string() : outcome.summary.dump();
  return result;
}

int sweep(const std::string& scene, const std::vector<std::string>& overrides,
          const std::vector<std::string>& vary, const std::string& out, bool overwrite, bool quiet,
          int jobs, const std::string& program, const py::object& progress) {
  ProgressRelay relay{progress, std::nullopt};
  const int code = translating_errors([&] {
    std::vector<app::Variation> variations;
    for (const std::string& v : vary) variations.push_back(app::parse_variation(v));
    app::SweepOptions options;
    options.out_dir = out;
    options.quiet = quiet;
    options.overwrite = overwrite;
    options.jobs = jobs;
    options.program = program;
    if (!progress.is_none()) {
      // A raising callback interrupts the case that runs and stops the sweep there.
      options.on_progress = [&relay](double f) { relay(f); };
      options.stop_requested = [&relay] { return relay.error.has_value(); };
    }
    return app::run_sweep(scene, overrides, variations, options);
  });
  if (relay.error) throw std::move(*relay.error);
  return code;
}

// `bearingsim compare A B`: the table's rows, the count beyond the tolerance and the table
// as the CLI prints it.
py::dict compare(const std::string& a, const std::string& b, double rtol, double atol) {
  app::CompareOptions options;
  options.rtol = rtol;
  options.atol = atol;
  std::string table;
  const app::SummaryComparison c = translating_errors([&] {
    std::ostringstream out;
    app::compare_command(a, b, options, out);
    table = out.str();
    return app::compare_summaries(app::read_summary(a, "A"), app::read_summary(b, "B"), options);
  });
  py::list rows;
  auto value = [](const nlohmann::json& v) -> py::object {
    if (v.is_null()) return py::none();
    if (v.is_number_integer()) return py::int_(v.get<long long>());
    return py::float_(v.get<double>());
  };
  for (const app::ComparedNumber& n : c.numbers)
    rows.append(py::make_tuple(n.path, value(n.a), value(n.b), n.relative, n.within));
  py::dict result;
  result["rows"] = rows;
  result["beyond"] = c.beyond;
  result["table"] = table;
  return result;
}

// `bearingsim compare DIR MEASURED.csv`: comparison.json's content as JSON text, and the
// figures as the CLI prints them.
py::tuple compare_measurement(const std::string& dir, const std::string& csv,
                              const std::string& out, double from_s, int lines) {
  app::MeasurementOptions options;
  options.from_s = from_s;
  options.lines = lines;
  std::string table, figures;
  translating_errors([&] {
    std::ostringstream text;
    nlohmann::json written;
    const int code = app::measurement_compare_command(dir, csv, out, options, text, &written);
    table = text.str();
    figures = written.dump();
    return code;
  });
  return py::make_tuple(figures, table);
}

const char* type_name(app::KeyType type) {
  switch (type) {
    case app::KeyType::number:
      return "number";
    case app::KeyType::integer:
      return "integer";
    case app::KeyType::boolean:
      return "boolean";
    case app::KeyType::string:
      return "string";
    case app::KeyType::number_list:
      return "number_list";
  }
  return "unknown";
}

py::list keys() {
  py::list rows;
  for (const app::KeySpec& k : app::scene_keys()) {
    py::dict row;
    row["key"] = k.key;
    row["type"] = type_name(k.type);
    row["default"] = k.default_text;
    row["default_phrase"] = app::key_default_phrase(k);  // as `bearingsim keys` prints it
    row["unit"] = k.unit;
    row["doc"] = k.doc;
    row["choices"] = k.choices;
    rows.append(row);
  }
  return rows;
}

}  // namespace

PYBIND11_MODULE(_bearingsim, m) {
  m.doc() = "bearingsim's C++ entry points; use the package `bearingsim` (docs/python.md)";
  m.def("run", &run, py::arg("scene"), py::arg("overrides"), py::arg("out"), py::arg("overwrite"),
        py::arg("quiet"), py::arg("progress"), py::arg("netlists"), py::arg("allow_large_memory"),
        "What `bearingsim run` does; returns status, exit_code, error and the summary as JSON");
  m.def("sweep", &sweep, py::arg("scene"), py::arg("overrides"), py::arg("vary"), py::arg("out"),
        py::arg("overwrite"), py::arg("quiet"), py::arg("jobs"), py::arg("program"),
        py::arg("progress"), "What `bearingsim sweep` does; returns its exit code");
  m.def("compare", &compare, py::arg("a"), py::arg("b"), py::arg("rtol"), py::arg("atol"),
        "What `bearingsim compare A B` does: rows (quantity, a, b, relative, within), beyond, "
        "table");
  m.def("compare_measurement", &compare_measurement, py::arg("dir"), py::arg("csv"), py::arg("out"),
        py::arg("from_s"), py::arg("lines"),
        "What `bearingsim compare DIR MEASURED.csv` does: comparison.json as JSON text, table");
  m.def("keys", &keys, "The scene key table (`bearingsim keys`)");
  m.def("keys_markdown", &app::scene_keys_markdown, "The key table as docs/keys.md's Markdown");
  m.def("version_line", &app::version_line, "What `bearingsim --version` prints");
  m.def("build_info", [] {
    const app::BuildInfo& b = app::build_info();
    py::dict d;
    d["version"] = b.version;
    d["git_commit"] = b.git_commit;
    d["build"] = b.build_type;
    d["compiler"] = b.compiler;
    return d;
  });
}
