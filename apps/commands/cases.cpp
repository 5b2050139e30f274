#include "commands/cases.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#ifdef BEARINGSIM_HAVE_MPI
#include <mpi.h>
#endif

#include "output/run_folder.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"

extern char** environ;

namespace bearingsim::app {
namespace {

using nlohmann::json;

// What mpirun (Open MPI), the PMI of MPICH/Slurm's srun, or PMIx put in each rank's
// environment; none of them is set in a process started otherwise.
int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* v = std::getenv(name); v != nullptr && std::atoi(v) > 0) return std::atoi(v);
  }
  return 1;
}

bool mpi_started = false;

ClusterRank start_cluster() {
  ClusterRank r;
  const int launched = launcher_world_size();
#ifdef BEARINGSIM_HAVE_MPI
  if (launched > 1) {
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) MPI_Init(nullptr, nullptr);
    mpi_started = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &r.size);
  }
#else
  if (launched > 1)
    throw SceneError(
        "started by mpirun with " + std::to_string(launched) +
        " ranks, but this bearingsim was built without MPI (install libopenmpi-dev and rebuild; "
        "or use --jobs N on one machine)");
#endif
  return r;
}

CaseResult from_outcome(const RunOutcome& o) {
  CaseResult r;
  r.status = o.status;
  r.exit_code = o.exit_code;
  r.error = o.error;
  r.summary = o.summary;
  return r;
}

// `on_progress`: the case's own fraction done (RunOptions::on_progress), or empty.
CaseResult run_in_process(const CaseRunOptions& options, const CaseSpec& c,
                          std::function<void(double)> on_progress = {}) {
  std::vector<std::string> all = options.overrides;
  all.insert(all.end(), c.settings.begin(), c.settings.end());
  RunOptions ro;
  ro.out_dir = options.out_dir / c.name;
  ro.quiet = options.quiet;
  ro.overwrite = options.overwrite;
  ro.on_progress = std::move(on_progress);
  try {
    return from_outcome(run_scene(Scene::load(options.scene_path, all), ro));
  } catch (const std::exception& e) {
    CaseResult r;
    r.status = "failed";
    const bool bad_input = dynamic_cast<const SceneError*>(&e) != nullptr ||
                           dynamic_cast<const output::OutputPathError*>(&e) != nullptr;
    r.exit_code = bad_input ? exit_bad_input : exit_run_failed;
    r.error = e.what();
    return r;
  }
}

// `bearingsim run` of this same binary (or options.program) for one case; returns its pid.
pid_t spawn_case(const CaseRunOptions& options, const CaseSpec& c, int threads_per_case) {
  std::vector<std::string> args = {"bearingsim", "run"};
  if (!options.scene_path.empty()) args.push_back(options.scene_path);
  args.insert(args.end(), {"--out", (options.out_dir / c.name).string(), "--quiet"});
  if (options.overwrite) args.push_back("--overwrite");
  for (const auto& list : {options.overrides, c.settings})
    for (const std::string& s : list) args.insert(args.end(), {"--set", s});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Each case gets its share of the cores unless the user chose the threads.
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
  if (std::getenv("OMP_NUM_THREADS") == nullptr)
    env_text.push_back("OMP_NUM_THREADS=" + std::to_string(threads_per_case));
  std::vector<char*> envp;
  for (std::string& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const std::string program = options.program.empty() ? "/proc/self/exe" : options.program.string();
  const int err = posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), envp.data());
  if (err != 0)
    throw std::runtime_error(std::string("cannot start a case process: ") + std::strerror(err));
  return pid;
}

CaseResult finished_case(const std::filesystem::path& folder, int wait_status) {
  CaseResult r = read_case(folder);
  if (WIFEXITED(wait_status)) {
    r.exit_code = WEXITSTATUS(wait_status);
    if (r.summary.is_null()) {  // it stopped before writing its summary
      r.status = "failed";
      r.error = "the case exited with code " + std::to_string(r.exit_code) + " (no summary)";
      if (r.exit_code == 0) r.exit_code = exit_run_failed;
    }
  } else {
    r.status = "failed";
    r.exit_code = exit_run_failed;
    r.error = "the case was killed by signal " + std::to_string(WTERMSIG(wait_status));
  }
  return r;
}

void progress(const CaseRunOptions& o, const ClusterRank& cr, std::size_t k, std::size_t n,
              const std::string& name) {
  if (o.quiet) return;
  if (cr.size > 1)
    std::fprintf(stderr, "%s [rank %d/%d]: run %zu/%zu: %s\n", o.label.c_str(), cr.rank, cr.size,
                 k + 1, n, name.c_str());
  else
    std::fprintf(stderr, "%s: run %zu/%zu: %s\n", o.label.c_str(), k + 1, n, name.c_str());
}

// Runs `mine` (indices into cases) with up to `jobs` child processes at a time.
void run_spawned(const CaseRunOptions& options, const std::vector<CaseSpec>& cases,
                 const std::vector<std::size_t>& mine, const ClusterRank& cr,
                 std::vector<CaseResult>& results) {
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  const int threads = std::max(1, cores / options.jobs);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  std::size_t done = 0;
  while (next < mine.size() || !running.empty()) {
    if (options.stop_requested && options.stop_requested()) next = mine.size();
    while (next < mine.size() && int(running.size()) < options.jobs) {
      const std::size_t k = mine[next++];
      progress(options, cr, k, cases.size(), cases[k].name);
      running[spawn_case(options, cases[k], threads)] = k;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t k = it->second;
    running.erase(it);
    results[k] = finished_case(options.out_dir / cases[k].name, status);
    if (options.on_progress) options.on_progress(double(++done) / double(mine.size()));
    if (!options.quiet && results[k].status != "complete")
      std::fprintf(stderr, "%s: %s did not complete (%s): %s\n", options.label.c_str(),
                   cases[k].name.c_str(), results[k].status.c_str(), results[k].error.c_str());
  }
}

json case_json(const CaseResult& r) {
  return {
      {"status", r.status}, {"exit_code", r.exit_code}, {"error", r.error}, {"summary", r.summary}};
}

CaseResult case_from_json(const json& j) {
  CaseResult r;
  r.status = j.at("status").get<std::string>();
  r.exit_code = j.at("exit_code").get<int>();
  r.error = j.at("error").get<std::string>();
  r.summary = j.at("summary");
  return r;
}

// Every rank's outcomes to rank 0 (one JSON message per rank).
void gather_to_root(const ClusterRank& cr, const std::vector<std::size_t>& mine,
                    std::vector<CaseResult>& results) {
#ifdef BEARINGSIM_HAVE_MPI
  if (cr.size <= 1) return;
  if (cr.rank != 0) {
    json mine_json = json::object();
    for (std::size_t k : mine) mine_json[std::to_string(k)] = case_json(results[k]);
    const std::string text = mine_json.dump();
    MPI_Send(text.data(), int(text.size()), MPI_CHAR, 0, 7, MPI_COMM_WORLD);
    return;
  }
  for (int source = 1; source < cr.size; ++source) {
    MPI_Status st;
    MPI_Probe(source, 7, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_CHAR, &count);
    std::string text(std::size_t(count), '\0');
    MPI_Recv(text.data(), count, MPI_CHAR, source, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const json theirs = json::parse(text);
    for (const auto& [key, value] : theirs.items())
      results[std::stoul(key)] = case_from_json(value);
  }
#else
  (void)cr;
  (void)mine;
  (void)results;
#endif
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(text);
    s.count = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw SceneError("--shard " + text + ": expected I/N (e.g. 0/4)");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw SceneError("--shard " + text + ": needs 0 <= I < N");
  return s;
}

ClusterRank cluster_rank() {
  static const ClusterRank r = start_cluster();
  return r;
}

void finish_cluster() {
#ifdef BEARINGSIM_HAVE_MPI
  if (mpi_started) {
    int done = 0;
    MPI_Finalized(&done);
    if (!done) MPI_Finalize();
  }
#endif
}

bool writes_table(const CaseRunOptions& options) {
  return cluster_rank().rank == 0 && !options.shard.active();
}

CaseResult read_case(const std::filesystem::path& folder) {
  CaseResult r;
  std::ifstream in(folder / "summary.json");
  if (!in) {
    r.status = "missing";
    r.exit_code = exit_run_failed;
    r.error = "no " + (folder / "summary.json").string();
    return r;
  }
  r.summary = json::parse(in, nullptr, false);
  if (r.summary.is_discarded() || !r.summary.is_object()) {
    r.summary = nullptr;
    r.status = "failed";
    r.exit_code = exit_run_failed;
    r.error = (folder / "summary.json").string() + " cannot be read";
    return r;
  }
  r.status = r.summary.value("status", "failed");
  r.error = r.summary.value("error", "");
  r.exit_code = r.status == "complete"      ? exit_ok
                : r.status == "interrupted" ? exit_interrupted
                                            : exit_run_failed;
  return r;
}

std::vector<CaseResult> run_cases(const CaseRunOptions& options,
                                  const std::vector<CaseSpec>& cases) {
  if (options.jobs < 1) throw SceneError("--jobs must be >= 1");
  const ClusterRank cr = cluster_rank();
  std::vector<CaseResult> results(cases.size());
  std::vector<std::size_t> mine;
  std::size_t in_shard = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    if (!options.shard.owns(k)) continue;
    if (int(in_shard++ % std::size_t(cr.size)) == cr.rank) mine.push_back(k);
  }
  if (options.jobs > 1) {
    run_spawned(options, cases, mine, cr, results);
  } else {
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const std::size_t k = mine[i];
      if (options.stop_requested && options.stop_requested()) break;
      progress(options, cr, k, cases.size(), cases[k].name);
      std::function<void(double)> case_progress;
      if (options.on_progress)
        case_progress = [&options, i, n = double(mine.size())](double f) {
          options.on_progress((double(i) + f) / n);
        };
      results[k] = run_in_process(options, cases[k], std::move(case_progress));
      if (options.on_progress) options.on_progress(double(i + 1) / double(mine.size()));
      if (!options.quiet && results[k].status != "complete")
        std::fprintf(stderr, "%s: %s did not complete (%s): %s\n", options.label.c_str(),
                     cases[k].name.c_str(), results[k].status.c_str(), results[k].error.c_str());
    }
  }
  gather_to_root(cr, mine, results);
  return results;
}

}  // namespace bearingsim::app
