#include "commands/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "commands/cases.hpp"
#include "commands/static.hpp"
#include "output/json_file.hpp"
#include "run/setup.hpp"

namespace bearingsim::app {
namespace {

using nlohmann::json;

double number_at(const json& j, const std::string& pointer) {
  const json::json_pointer p(pointer);
  if (!j.contains(p) || !j[p].is_number()) return std::nan("");
  return j[p].get<double>();
}

double relative(double value, double reference) {
  if (!std::isfinite(value) || !std::isfinite(reference) || reference == 0.0) return std::nan("");
  return std::abs(value - reference) / std::abs(reference);
}

// The largest difference of the per-ball loads, as a fraction of the reference's Qmax.
// None when either summary lacks them (a case that wrote no summary).
double distribution_error(const json& run, const json& reference) {
  const json::json_pointer loads("/load_distribution/Q_N");
  if (!run.contains(loads) || !reference.contains(loads)) return std::nan("");
  const json& a = run[loads];
  const json& b = reference[loads];
  if (!a.is_array() || !b.is_array() || a.size() != b.size()) return std::nan("");
  const double qmax = number_at(reference, "/load_distribution/Qmax_N");
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i].get<double>() - b[i].get<double>()) / qmax);
  return worst;
}

double first_peak(const json& summary) {
  const json::json_pointer p("/electrical/spectrum_peaks_hz");
  if (!summary.contains(p) || summary[p].empty()) return std::nan("");
  return summary[p][0].get<double>();
}

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

int write_study_table(const std::filesystem::path& out_dir,
                      const std::vector<Variation>& variations, const std::string& reference_kind,
                      const nlohmann::json& reference, bool is_static,
                      const std::vector<CaseResult>& results) {
  const std::vector<Combination> combos = combinations(variations);
  const double ref_qmax = is_static ? number_at(reference, "/load_distribution/Qmax_N")
                                    : number_at(reference, "/load_statistics/Qmax_mean_N");
  json rows = json::array();
  for (std::size_t i = 0; i < combos.size(); ++i) {
    const CaseResult& o = results[i];
    json row;
    for (const auto& [k, v] : combos[i]) row[k] = v;
    row["folder"] = folder_name(combos[i]);
    row["status"] = o.status;
    if (!o.error.empty()) row["error_message"] = o.error;
    const json s = o.summary.is_object() ? o.summary : json::object();
    const double qmax = is_static ? number_at(s, "/load_distribution/Qmax_N")
                                  : number_at(s, "/load_statistics/Qmax_mean_N");
    row["Qmax_N"] = qmax;
    row["Qmax_error"] = relative(qmax, ref_qmax);
    row["distribution_error"] = is_static ? distribution_error(s, reference) : std::nan("");
    row["R_mean_error"] = relative(number_at(s, "/electrical/R_mean_ohm"),
                                   number_at(reference, "/electrical/R_mean_ohm"));
    row["R_rms_error"] = relative(number_at(s, "/electrical/R_rms_ohm"),
                                  number_at(reference, "/electrical/R_rms_ohm"));
    row["peak_error"] = relative(first_peak(s), first_peak(reference));
    row["wall_s"] = number_at(s, "/timing/wall_s");
    row["loop_s"] = number_at(s, "/timing/loop_s");
    // The figure a run is judged by: its worst error among Qmax and mean R; none for a run
    // that did not complete (its partial numbers are no accuracy).
    double worst = o.status == "complete" ? 0.0 : std::nan("");
    for (const char* key : {"Qmax_error", "R_mean_error"})
      if (o.status == "complete" && row[key].is_number() && std::isfinite(row[key].get<double>()))
        worst = std::max(worst, row[key].get<double>());
    row["error"] = worst;
    for (auto& [k, v] : row.items())
      if (v.is_number_float() && !std::isfinite(v.get<double>())) v = nullptr;
    rows.push_back(row);
  }
  // Pareto front: no other run is at least as accurate and at least as fast, and better in one.
  for (auto& a : rows) {
    bool dominated = false;
    for (const auto& b : rows) {
      if (&a == &b || a["status"] != "complete" || b["status"] != "complete") continue;
      const double ea = a["error"].get<double>(), eb = b["error"].get<double>();
      const double ta = a["loop_s"].get<double>(), tb = b["loop_s"].get<double>();
      if (eb <= ea && tb <= ta && (eb < ea || tb < ta)) dominated = true;
    }
    a["pareto"] = a["status"] == "complete" && !dominated;
  }

  // --- the table -------------------------------------------------------------------------
  std::vector<std::string> keys;
  for (const Variation& v : variations) keys.push_back(v.key);
  const std::vector<std::string> columns = {"Qmax_N",       "Qmax_error",  "distribution_error",
                                            "R_mean_error", "R_rms_error", "peak_error",
                                            "error",        "loop_s",      "wall_s"};
  std::ofstream csv(out_dir / "study.csv");
  std::ofstream md(out_dir / "study.md");
  md << "Reference: " << reference_kind << ". Errors are relative to it; `error` is the worst of "
     << "Qmax_error and R_mean_error; `loop_s` the time-stepping wall time; * marks the Pareto "
        "front.\n\n|";
  for (const auto& k : keys) {
    csv << k << ",";
    md << " " << k << " |";
  }
  csv << "status,pareto";
  md << " status | pareto |";
  for (const auto& c : columns) {
    csv << "," << c;
    md << " " << c << " |";
  }
  csv << "\n";
  md << "\n|";
  for (std::size_t i = 0; i < keys.size() + 2 + columns.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& row : rows) {
    md << "|";
    for (const auto& k : keys) {
      csv << row[k].get<std::string>() << ",";
      md << " " << row[k].get<std::string>() << " |";
    }
    const bool front = row["pareto"].get<bool>();
    csv << row["status"].get<std::string>() << "," << (front ? "1" : "0");
    md << " " << row["status"].get<std::string>() << " | " << (front ? "*" : "") << " |";
    for (const auto& c : columns) {
      const std::string v = row[c].is_number() ? cell(row[c].get<double>()) : "";
      csv << "," << v;
      md << " " << v << " |";
    }
    csv << "\n";
    md << "\n";
  }
  json table = {{"reference", reference_kind},
                {"reference_summary", reference},
                {"varied", keys},
                {"runs", rows}};
  output::write_json_atomically(out_dir / "study.json", table);
  return first_failure(results);
}

int run_study(const std::string& scene_path, const std::vector<std::string>& overrides,
              const std::vector<Variation>& variations, const StudyOptions& options) {
  if (variations.empty()) throw SceneError("study: give at least one --vary KEY=V1,V2,...");
  if (options.jobs < 1) throw SceneError("--jobs must be >= 1");
  const std::vector<Combination> combos = combinations(variations);
  auto scene_for = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> all = overrides;
    all.insert(all.end(), extra.begin(), extra.end());
    return Scene::load(scene_path, all);
  };
  const std::vector<CaseSpec> cases = case_specs(combos);
  const bool is_static = plan_run(scene_for({})).bearing.drive.speed == 0.0;
  if (options.reference.empty() && !is_static)
    throw SceneError(
        "study: a dynamic scene needs --reference KEY=VALUE,... (e.g. the finest time.dt)");
  for (const auto& c : cases) {
    try {
      plan_run(scene_for(c.settings));
    } catch (const SceneError& e) {
      throw SceneError("study " + c.name + ": " + e.what());
    }
  }
  std::filesystem::create_directories(options.out_dir);
  std::string reference_kind;
  if (options.reference.empty()) {
    reference_kind = "static equilibrium (KINSOL)";
  } else {
    reference_kind = "run with";
    for (const auto& r : options.reference) reference_kind += " " + r;
  }
  const bool first = cluster_rank().rank == 0;
  if (first)  // what `bearingsim collect` needs to make the table
    output::write_json_atomically(options.out_dir / "plan.json",
                                  {{"kind", "study"},
                                   {"varied", variations_json(variations)},
                                   {"static", is_static},
                                   {"reference", reference_kind}});

  // --- the reference (rank 0, shard 0) ---------------------------------------------------
  json reference;
  int reference_code = exit_ok;
  if (first && options.shard.index == 0) {
    if (options.reference.empty()) {
      reference = run_static(scene_for({}), {options.out_dir / "reference", options.quiet});
    } else {
      if (!options.quiet)
        std::fprintf(stderr, "study: reference run (%s)\n", reference_kind.c_str());
      RunOptions ro;
      ro.out_dir = options.out_dir / "reference";
      ro.quiet = options.quiet;
      ro.overwrite = options.overwrite;
      const RunOutcome outcome = run_scene(scene_for(options.reference), ro);
      if (outcome.exit_code != exit_ok) {
        std::fprintf(stderr, "bearingsim: error: study: the reference run did not complete: %s\n",
                     outcome.error.c_str());
        reference_code = outcome.exit_code;
      }
      reference = outcome.summary;
    }
  }
  // Alone, a failed reference ends the study; in an MPI job the other ranks are already
  // running their cases, and they are waited for.
  if (reference_code != exit_ok && cluster_rank().size == 1) return reference_code;

  // --- the runs --------------------------------------------------------------------------
  const CaseRunOptions run = case_run_options(scene_path, overrides, options, "study");
  const std::vector<CaseResult> results = run_cases(run, cases);
  if (reference_code != exit_ok) return reference_code;
  if (!writes_table(run)) return first_failure(results);
  return write_study_table(options.out_dir, variations, reference_kind, reference, is_static,
                           results);
}

}  // namespace bearingsim::app
