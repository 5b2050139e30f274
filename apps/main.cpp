// bearingsim: the command line. It only wires: scenes, the run driver and the outputs.
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <vector>

#include "commands/calibrate.hpp"
#include "commands/cases.hpp"
#include "commands/collect.hpp"
#include "commands/compare.hpp"
#include "commands/diagnose.hpp"
#include "commands/measurement.hpp"
#include "commands/report.hpp"
#include "commands/static.hpp"
#include "commands/study.hpp"
#include "commands/sweep.hpp"
#include "output/json_file.hpp"
#include "output/run_folder.hpp"
#include "run/memory_estimate.hpp"
#include "run/run.hpp"
#include "run/run_command.hpp"
#include "run/setup.hpp"
#include "scene/catalogue.hpp"
#include "scene/scene.hpp"
#include "support/registry.hpp"
#include "version.hpp"

namespace app = bearingsim::app;

namespace {

int fail(int code, const std::string& message) {
  app::finish_cluster();
  std::fprintf(stderr, "bearingsim: error: %s\n", app::one_line(message).c_str());
  return code;
}

// What the command line sets: one struct shared by the subcommands' options.
struct CliOptions {
  std::string scene_path, out_dir = "out";
  std::vector<std::string> overrides;
  bool quiet = false, with_report = false, allow_large_memory = false, overwrite = false;
  std::string electrical, netlists_dir, baseline_dir;
  double netlist_at = -1.0;
  std::string netlist_out, report_dir, collect_dir, calibration_out, shard;
  int calibration_particles = 2000, jobs = 1;
  std::vector<std::string> vary, reference;
  bool markdown = false;
  std::string compare_a, compare_b;
  app::CompareOptions compare;
  app::MeasurementOptions measurement;
  std::string compare_out;
  std::string diagnose_run, diagnose_out;
};

// The subcommands, by what they produce.
struct Commands {
  CLI::App *run, *report, *netlist, *statics, *calibrate, *study, *sweep, *collect, *keys, *show,
      *compare, *diagnose;
};

// Runs of one scene: run, netlist, static, calibrate.
void add_scene_commands(CLI::App& cli, CliOptions& o, Commands& c) {
  c.run = cli.add_subcommand("run", "Run a scene (no SCENE: the embedded default scene)");
  c.run->add_option("scene", o.scene_path, "Scene file (TOML)");
  c.run->add_option("--out", o.out_dir, "Output folder (results.h5, summary.json, scene.toml)")
      ->capture_default_str();
  c.run->add_option("--set", o.overrides, "Override a scene key: --set load.Fr=-4000")->take_all();
  c.run->add_flag("--quiet,-q", o.quiet, "No progress on stderr");
  c.run->add_option("--electrical", o.electrical,
                    "Electrical backend: native, ngspice, ngspice-batch (electrical.backend)");
  c.run->add_option("--netlists", o.netlists_dir,
                    "Write one SPICE netlist per electrical sample into this folder "
                    "(interval: electrical.netlists_from/_to)");
  c.run->add_option("--baseline", o.baseline_dir,
                    "Diagnose against this earlier run's folder (the same bearing, load and speed "
                    "without the fault; replaces diagnosis.baseline)");
  c.run->add_flag("--report", o.with_report, "Also write the figures and DIR/report.html");
  c.run->add_flag("--allow-large-memory", o.allow_large_memory,
                  "Run even if the memory estimate exceeds the available memory");
  c.run->add_flag("--overwrite", o.overwrite,
                  "Replace an earlier run in --out (its results, report and figures)");

  c.netlist = cli.add_subcommand(
      "netlist", "Run a scene to time T and write the bearing's network then as a SPICE netlist");
  c.netlist->add_option("scene", o.scene_path, "Scene file (TOML)");
  c.netlist->add_option("--at", o.netlist_at, "Time [s] of the network")->required();
  c.netlist->add_option("--out", o.netlist_out, "Netlist file (.cir)")->required();
  c.netlist->add_option("--set", o.overrides, "Override a scene key")->take_all();
  c.netlist->add_option("--electrical", o.electrical, "Electrical backend used while running");
  c.netlist->add_flag("--quiet,-q", o.quiet, "No progress on stderr");

  c.statics = cli.add_subcommand(
      "static",
      "Solve a rigid-ring scene's static equilibrium directly (KINSOL), no time stepping");
  c.statics->add_option("scene", o.scene_path, "Scene file (TOML)");
  c.statics->add_option("--out", o.out_dir, "Output folder (summary.json)")->capture_default_str();
  c.statics->add_option("--set", o.overrides, "Override a scene key")->take_all();
  c.statics->add_flag("--quiet,-q", o.quiet, "Nothing on stderr but errors");

  c.calibrate = cli.add_subcommand(
      "calibrate",
      "Virtual tensile test: the beams' (E_mu, r_mu) that give the ring material's E and nu");
  c.calibrate->add_option("scene", o.scene_path, "Scene file (its materials.rings and rings.seed)");
  c.calibrate->add_option("--particles", o.calibration_particles, "Specimen particles")
      ->capture_default_str();
  c.calibrate->add_option("--out", o.calibration_out, "Also write the JSON to this file");
  c.calibrate->add_option("--set", o.overrides, "Override a scene key")->take_all();
  c.calibrate->add_flag("--quiet,-q", o.quiet, "Nothing on stderr but errors");
}

// Many runs of a scene: study, sweep, and collect of their shards.
void add_case_commands(CLI::App& cli, CliOptions& o, Commands& c) {
  c.study = cli.add_subcommand("study",
                               "What accuracy costs in time: vary settings, measure error "
                               "against a reference and wall time");
  c.study->add_option("scene", o.scene_path, "Scene file (TOML)");
  c.study->add_option("--vary", o.vary, "KEY=V1,V2,... (several: every combination)")
      ->required()
      ->take_all();
  c.study
      ->add_option("--reference", o.reference,
                   "The reference's settings KEY=VALUE (several allowed); default for a static "
                   "scene: the KINSOL equilibrium")
      ->take_all()
      ->delimiter(',');
  c.study
      ->add_option("--out", o.out_dir,
                   "Output folder (study.csv, study.md, study.json, one subfolder per run)")
      ->capture_default_str();
  c.study->add_option("--set", o.overrides, "Override a scene key")->take_all();
  c.study->add_flag("--quiet,-q", o.quiet, "No progress on stderr");
  c.study->add_flag("--overwrite", o.overwrite, "Replace earlier runs in the run folders");
  c.study->add_flag("--report", o.with_report,
                    "Also draw DIR/study.png: error against wall time, the Pareto front marked");
  const std::string jobs_help =
      "Cases at a time on this machine, each in its own process (under mpirun: per rank)";
  const std::string shard_help =
      "I/N: run only the cases k with k % N == I (a batch array task); then `collect`";
  c.study->add_option("--jobs,-j", o.jobs, jobs_help)->capture_default_str();
  c.study->add_option("--shard", o.shard, shard_help);

  c.sweep = cli.add_subcommand(
      "sweep", "Run a scene once per value of the varied keys; tabulate the summaries");
  c.sweep->add_option("scene", o.scene_path, "Scene file (TOML)");
  c.sweep->add_option("--vary", o.vary, "KEY=V1,V2,... (several: every combination)")
      ->required()
      ->take_all();
  c.sweep
      ->add_option("--out", o.out_dir,
                   "Output folder (one subfolder per run, sweep.csv, sweep.json)")
      ->capture_default_str();
  c.sweep->add_option("--set", o.overrides, "Override a scene key")->take_all();
  c.sweep->add_option("--electrical", o.electrical, "Electrical backend");
  c.sweep->add_flag("--quiet,-q", o.quiet, "No progress on stderr");
  c.sweep->add_flag("--overwrite", o.overwrite, "Replace earlier runs in the run folders");
  c.sweep->add_flag("--report", o.with_report, "Also write the figures and DIR/report.html");
  c.sweep->add_option("--jobs,-j", o.jobs, jobs_help)->capture_default_str();
  c.sweep->add_option("--shard", o.shard, shard_help);

  c.collect = cli.add_subcommand(
      "collect", "The table of a sweep or study run as shards (--shard i/N) from its folder");
  c.collect->add_option("dir", o.collect_dir, "The sweep's or study's --out folder")->required();
  c.collect->add_flag("--quiet,-q", o.quiet, "Nothing on stderr but errors");
}

// What needs no run: report, keys, scene.
void add_info_commands(CLI::App& cli, CliOptions& o, Commands& c) {
  c.report = cli.add_subcommand(
      "report", "Figures (PNG, SVG) and a self-contained DIR/report.html of a run or sweep folder");
  c.report->add_option("dir", o.report_dir, "Output folder of a run or a sweep")->required();
  c.report->add_flag("--quiet,-q", o.quiet, "Only warnings and errors");

  c.compare = cli.add_subcommand(
      "compare",
      "Two runs' summary numbers side by side with their relative differences; exit 0 when "
      "all agree within --rtol, 1 otherwise. With a .csv as B: a measured R(t), |Z|(t) or "
      "|Z|(f) beside the run A, with error figures and spectral lines (written to "
      "A/comparison.json)");
  c.compare->add_option("A", o.compare_a, "A results folder (or its summary.json)")->required();
  c.compare
      ->add_option("B", o.compare_b,
                   "Another results folder (or summary.json), or a measurement (.csv)")
      ->required();
  c.compare->add_option("--from", o.measurement.from_s,
                        "With a measurement: compare from this time [s] (default: the run's "
                        "statistics window)");
  c.compare
      ->add_option("--lines", o.measurement.lines,
                   "With a measurement: how many spectral lines to list")
      ->capture_default_str();
  c.compare->add_option("--out", o.compare_out,
                        "With a measurement: the JSON file written (default A/comparison.json)");
  c.compare->add_option("--rtol", o.compare.rtol, "Relative tolerance")->capture_default_str();
  c.compare->add_option("--atol", o.compare.atol, "Absolute tolerance (for numbers near zero)")
      ->capture_default_str();
  c.compare->add_flag("--differences", o.compare.differences_only,
                      "Only the numbers beyond the tolerance");

  c.diagnose = cli.add_subcommand(
      "diagnose",
      "Diagnose a finished run again from its recorded signal, against a healthy run of the "
      "same bearing, load and speed (writes RUN/diagnosis.json)");
  c.diagnose->add_option("RUN", o.diagnose_run, "The run's results folder")->required();
  c.diagnose->add_option("--baseline", o.baseline_dir,
                         "The healthy run's folder (default: the run's own baseline as it ran: "
                         "RUN/healthy_twin with diagnosis.baseline = healthy_twin, else none)");
  c.diagnose->add_option("--set", o.overrides, "Override a diagnosis.* key")->take_all();
  c.diagnose->add_option("--out", o.diagnose_out,
                         "The JSON file written (default RUN/diagnosis.json)");

  c.keys = cli.add_subcommand("keys", "List every scene key with its default and unit");
  c.keys->add_flag("--markdown", o.markdown, "As the Markdown table of docs/keys.md");

  c.show =
      cli.add_subcommand("scene", "Print a scene with every default and catalogue value filled in");
  c.show->add_option("scene", o.scene_path, "Scene file (TOML)");
  c.show->add_option("--set", o.overrides, "Override a scene key")->take_all();
}

// An unknown subcommand names the nearest one rather than "A subcommand is required";
// empty when argv[1] is a known subcommand (or an option).
std::string unknown_subcommand(CLI::App& cli, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  try {
    cli.get_subcommand(argv[1]);
    return "";
  } catch (const CLI::OptionNotFound&) {
  }
  std::vector<std::string> names;
  for (const CLI::App* sub : cli.get_subcommands([](CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  const std::string nearest = bearingsim::support::nearest_name(argv[1], names);
  return std::string("unknown subcommand '") + argv[1] + "'" +
         (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)");
}

int keys_command(const CliOptions& o) {
  if (o.markdown) {
    std::cout << app::scene_keys_markdown();
    return 0;
  }
  for (const auto& k : app::scene_keys())
    std::cout << k.key << " = " << app::key_default_phrase(k) << "  [" << k.unit << "]  " << k.doc
              << "\n";
  return 0;
}

int static_command(const CliOptions& o) {
  const auto summary =
      app::run_static(app::Scene::load(o.scene_path, o.overrides), {o.out_dir, o.quiet});
  if (!o.quiet)
    std::fprintf(stderr,
                 "bearingsim: static equilibrium in %.3g ms (%ld iterations); Qmax = %.6g N; "
                 "%s/summary.json\n",
                 summary["timing"]["solve_s"].get<double>() * 1e3,
                 summary["solver"]["iterations"].get<long>(),
                 summary["load_distribution"]["Qmax_N"].get<double>(), o.out_dir.c_str());
  return summary["status"] == "complete" ? 0 : app::exit_run_failed;
}

int calibrate_command(const CliOptions& o) {
  const auto result = app::run_calibration(app::Scene::load(o.scene_path, o.overrides),
                                           o.calibration_particles, o.quiet);
  std::cout << result.dump(2) << "\n";
  if (!o.calibration_out.empty())
    bearingsim::output::write_json_atomically(o.calibration_out, result);
  return result["converged"].get<bool>() ? 0 : app::exit_run_failed;
}

int cases_command(const CliOptions& o, bool is_study) {
  std::vector<app::Variation> variations;
  for (const auto& v : o.vary) variations.push_back(app::parse_variation(v));
  const app::Shard parts = o.shard.empty() ? app::Shard{} : app::parse_shard(o.shard);
  if (o.jobs < 1) return fail(app::exit_bad_input, "--jobs must be >= 1");
  int code = 0;
  const auto started = std::filesystem::file_time_type::clock::now();
  if (is_study) {
    app::StudyOptions options;
    options.out_dir = o.out_dir;
    options.quiet = o.quiet;
    options.overwrite = o.overwrite;
    options.reference = o.reference;
    options.jobs = o.jobs;
    options.shard = parts;
    code = app::run_study(o.scene_path, o.overrides, variations, options);
  } else {
    app::SweepOptions options;
    options.out_dir = o.out_dir;
    options.quiet = o.quiet;
    options.overwrite = o.overwrite;
    options.jobs = o.jobs;
    options.shard = parts;
    code = app::run_sweep(o.scene_path, o.overrides, variations, options);
  }
  // The table (and so the report) is rank 0's, and no shard's.
  const bool table = app::cluster_rank().rank == 0 && !parts.active();
  app::finish_cluster();
  // A study whose reference failed writes no table: there is nothing to draw (an older
  // study.json in the folder is not this run's).
  const std::filesystem::path study_table = std::filesystem::path(o.out_dir) / "study.json";
  const bool study_drawn = !is_study || (std::filesystem::exists(study_table) &&
                                         std::filesystem::last_write_time(study_table) >= started);
  if (!o.with_report || !table || !study_drawn) return code;
  const int report_code = app::make_report(o.out_dir, o.quiet);
  return code != 0 ? code : report_code;
}

int netlist_command(CliOptions o) {
  if (!(o.netlist_at >= 0.0)) return fail(app::exit_bad_input, "--at must be >= 0");
  bearingsim::output::check_output_file(o.netlist_out, "--out");
  // Every digit: std::to_string would write 1e-7 as 0.000000.
  const std::string at = app::toml_float(o.netlist_at);
  o.overrides.push_back("time.duration=" + app::toml_float(std::max(o.netlist_at, 1e-12)));
  const app::Scene scene = app::Scene::load(o.scene_path, o.overrides);
  // The run's own output is a by-product here: it goes to a scratch folder, and so does the
  // netlist until the run has completed; --out is written only then, whole (a failed run
  // leaves an earlier file there as it was). A failed run's folder is kept for its run.log.
  const auto scratch =
      std::filesystem::temp_directory_path() / ("bearingsim_netlist_" + std::to_string(getpid()));
  const auto scratch_netlist = scratch / "bearing.cir";
  app::RunOptions options;
  options.out_dir = scratch;
  options.quiet = o.quiet;
  options.final_netlist = scratch_netlist;
  if (!scene.boolean("effects.electrical"))
    return fail(app::exit_bad_input, "netlist: the scene has effects.electrical = false");
  app::RunOutcome outcome;
  try {
    outcome = app::run_scene(scene, options);
  } catch (...) {
    std::filesystem::remove_all(scratch);
    throw;
  }
  if (outcome.status != "complete")
    return fail(outcome.exit_code, "netlist: no netlist for --at " + at + " s: " + outcome.error +
                                       " (the run's folder: " + scratch.string() + ")");
  // Only a failed run's folder is kept (above); this one goes on every way out from here.
  struct RemovedAtExit {
    std::filesystem::path dir;
    ~RemovedAtExit() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } remove_scratch{scratch};
  const bool have_netlist = std::filesystem::exists(scratch_netlist);
  if (outcome.settled)
    return fail(app::exit_bad_input, "netlist: --at " + at +
                                         " s lies past where the run "
                                         "settled (time.stop_when_settled, t = " +
                                         app::toml_float(outcome.end_time) +
                                         " s): no netlist written");
  if (!have_netlist)
    return fail(app::exit_bad_input, "netlist: --at " + at +
                                         " s comes before the run's first electrical sample: "
                                         "no netlist written");
  // Beside --out first, then renamed over it: never a half-written netlist.
  const std::filesystem::path out(o.netlist_out);
  const auto partial = out.parent_path() / ("." + out.filename().string() + ".partial");
  std::filesystem::copy_file(scratch_netlist, partial,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::rename(partial, out);
  if (!o.quiet) std::fprintf(stderr, "bearingsim: netlist written to %s\n", o.netlist_out.c_str());
  return 0;
}

int run_command(const CliOptions& o, bool netlists_given) {
  app::RunRequest request;
  request.scene_path = o.scene_path;
  request.overrides = o.overrides;
  request.allow_large_memory = o.allow_large_memory;
  request.options.out_dir = o.out_dir;
  request.options.quiet = o.quiet;
  request.options.overwrite = o.overwrite;
  if (netlists_given) request.options.netlists_dir = o.netlists_dir;
  if (!o.baseline_dir.empty()) request.options.baseline_dir = o.baseline_dir;
  const app::RunOutcome outcome = app::run_request(request);
  // The report says when a run was interrupted or failed, so it is made for those too.
  const int report_code = o.with_report ? app::make_report(o.out_dir, o.quiet) : 0;
  if (outcome.status == "failed") return fail(outcome.exit_code, outcome.error);
  if (outcome.exit_code == 0 && report_code != 0) return report_code;
  if (outcome.status == "interrupted")
    std::fprintf(stderr, "bearingsim: interrupted; the output written so far is in %s\n",
                 o.out_dir.c_str());
  else if (!o.quiet)
    std::fprintf(stderr, "bearingsim: done; results in %s\n", o.out_dir.c_str());
  return outcome.exit_code;
}

// The parsed subcommand, run; exceptions go to main's one-line messages.
int dispatch(const Commands& c, CliOptions& o) {
  if (*c.keys) return keys_command(o);
  if (*c.show) {
    std::cout
        << app::with_catalogue_values(app::Scene::load(o.scene_path, o.overrides)).effective_toml();
    return 0;
  }
  if (*c.report) return app::make_report(o.report_dir, o.quiet);
  if (*c.diagnose) {
    app::DiagnoseRequest request;
    request.run_dir = o.diagnose_run;
    if (c.diagnose->count("--baseline") > 0) {
      if (o.baseline_dir.empty()) throw app::SceneError("--baseline: must name a run's folder");
      request.baseline_dir = o.baseline_dir;
    }
    request.overrides = o.overrides;
    request.out_file = o.diagnose_out;
    return app::diagnose_command(request, std::cout);
  }
  if (*c.compare && app::is_measurement_file(o.compare_b))
    return app::measurement_compare_command(o.compare_a, o.compare_b, o.compare_out, o.measurement,
                                            std::cout);
  if (*c.compare) {
    for (const char* option : {"--from", "--lines", "--out"})
      if (c.compare->count(option) > 0)
        throw app::SceneError(std::string(option) + ": only with a measurement (.csv) as B");
    return app::compare_command(o.compare_a, o.compare_b, o.compare, std::cout);
  }
  for (const CLI::App* sub : {c.run, c.netlist, c.sweep})
    if (*sub && sub->count("--electrical") > 0 && o.electrical.empty())
      return fail(app::exit_bad_input,
                  "--electrical: must name a backend (native, ngspice, ngspice-batch)");
  if (!o.electrical.empty()) o.overrides.push_back("electrical.backend=" + o.electrical);
  if (*c.statics) return static_command(o);
  if (*c.calibrate) return calibrate_command(o);
  if (*c.collect) return app::collect_cases(o.collect_dir, o.quiet);
  if (*c.study || *c.sweep) return cases_command(o, bool(*c.study));
  if (*c.netlist) return netlist_command(o);
  if (*c.run) return run_command(o, c.run->count("--netlists") > 0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"bearingsim: electromechanical DEM simulation of a rolling bearing"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", app::version_line());
  CliOptions options;
  Commands commands{};
  add_scene_commands(cli, options, commands);
  add_case_commands(cli, options, commands);
  add_info_commands(cli, options, commands);
  if (const std::string unknown = unknown_subcommand(cli, argc, argv); !unknown.empty())
    return fail(app::exit_bad_input, unknown);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(app::exit_bad_input, e.what());
  }
  try {
    return dispatch(commands, options);
  } catch (const app::SceneError& e) {
    return fail(app::exit_bad_input, e.what());
  } catch (const bearingsim::output::OutputPathError& e) {
    return fail(app::exit_bad_input, e.what());
  } catch (const std::invalid_argument& e) {
    return fail(app::exit_bad_input, e.what());
  } catch (const std::exception& e) {
    return fail(app::exit_run_failed, e.what());
  }
}
