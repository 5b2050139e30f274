// The "ngspice-batch" backend: `ngspice -b` on a netlist file in a fresh temporary folder.
//
// The netlist's .control block runs the analysis and `write`s an ASCII rawfile, whose
// values carry 16 significant digits (plenty for 1e-9 relative agreement) and whose header
// names every vector, so nothing depends on the layout of printed tables. A process per
// solve costs milliseconds: this backend is a cross-check, not a per-sample solver.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "electrics/ngspice/ngspice_deck.hpp"
#include "support/interrupt.hpp"

extern char** environ;

namespace bearingsim::electrics {

namespace {

namespace fs = std::filesystem;

constexpr const char* kBatchBackendName = "ngspice-batch";

[[noreturn]] void fail(const std::string& message) {
  throw BackendError(kBatchBackendName, message);
}

// A private folder for one run, removed with everything in it.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "bearingsim-ngspice-XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      fail("cannot create a temporary folder: " + std::string(std::strerror(errno)));
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ProcessResult {
  int exit_status;  // -1 when killed by a signal
  std::string standard_output;
  std::string standard_error;
};

// Runs `argv` in `folder` (stdin from /dev/null, stdout and stderr to files there), killing
// it after `timeout`.
ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& folder,
                          std::chrono::milliseconds timeout) {
  const std::string out_path = (folder / "stdout.txt").string();
  const std::string err_path = (folder / "stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  // Relative file names in the netlist then stay inside the folder, whatever its path holds.
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // Its own process group, so that a timeout kills whatever it started as well.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) fail("cannot start " + argv[0] + ": " + std::strerror(spawned));

  // Poll, sleeping a little longer each time: a run takes milliseconds, so a short first
  // sleep keeps the latency small without spinning.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto pause = std::chrono::microseconds(50);
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) fail("waitpid failed: " + std::string(std::strerror(errno)));
    if (support::interrupt_requested()) {  // SIGINT: not a moment longer
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      fail("interrupted: ngspice was stopped");
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      fail("ngspice did not finish within " + std::to_string(timeout.count()) +
           " ms; its stderr:\n" + read_text(err_path));
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(2000));
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out_path), read_text(err_path)};
}

double parse_number(const std::string& text, const std::string& context) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') fail("unreadable number '" + text + "' in " + context);
  return value;
}

// Every point of an ASCII rawfile (as `write` makes with filetype=ascii), by vector name.
std::vector<ngspice::Vectors> parse_ascii_rawfile_points(const std::string& text) {
  std::istringstream in(text);
  std::size_t variable_count = 0;
  std::vector<std::string> names;
  std::string line;
  bool values_found = false;
  while (std::getline(in, line)) {
    if (line.rfind("No. Variables:", 0) == 0) {
      std::istringstream field(line.substr(line.find(':') + 1));
      if (!(field >> variable_count)) fail("unreadable rawfile header line '" + line + "'");
    } else if (line.rfind("Variables:", 0) == 0) {
      for (std::size_t k = 0; k < variable_count && std::getline(in, line); ++k) {
        std::istringstream fields(line);
        std::string index, name;
        fields >> index >> name;
        names.push_back(name);
      }
    } else if (line.rfind("Values:", 0) == 0) {
      values_found = true;
      break;
    }
  }
  if (!values_found || names.size() != variable_count || variable_count == 0)
    fail("the rawfile is incomplete:\n" + text);
  std::vector<ngspice::Vectors> points;
  for (std::string point; in >> point;) {  // the point's index, then one value per vector
    ngspice::Vectors vectors;
    for (const std::string& name : names) {
      std::string token;
      if (!(in >> token)) fail("the rawfile has no value for " + name);
      const auto comma = token.find(',');  // complex data: "re,im"
      const std::string context = "the rawfile's value of " + name;
      vectors[name] = comma == std::string::npos
                          ? std::complex<double>(parse_number(token, context), 0.0)
                          : std::complex<double>(parse_number(token.substr(0, comma), context),
                                                 parse_number(token.substr(comma + 1), context));
    }
    points.push_back(std::move(vectors));
  }
  if (points.empty()) fail("the rawfile has no point:\n" + text);
  return points;
}

// The first point, as an operating point or a one-frequency AC analysis has.
ngspice::Vectors parse_ascii_rawfile(const std::string& text) {
  ngspice::Vectors vectors = parse_ascii_rawfile_points(text).front();
  vectors.erase("frequency");  // the AC scale
  return vectors;
}

// `netlist` with a .control block inserted before its final `.end`.
std::string with_control_block(const std::string& netlist, const std::string& control) {
  std::istringstream in(netlist);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  // The last line whose first word is exactly ".end" (not ".ends", ".endc").
  std::size_t end = lines.size();
  for (std::size_t k = lines.size(); k-- > 0;) {
    std::string word;
    std::istringstream(lines[k]) >> word;
    for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (word == ".end") {
      end = k;
      break;
    }
  }
  std::string text;
  for (std::size_t k = 0; k < end; ++k) text += lines[k] + "\n";
  return text + control + ".end\n";
}

// `netlist` run by `ngspice -b` with `command` in its .control block: the ASCII rawfile.
std::string run_batch_text(const std::string& netlist, const std::string& command,
                           const ngspice::BatchOptions& options);

class NgspiceBatchBackend final : public Backend {
 public:
  std::string name() const override { return kBatchBackendName; }

  DcSolution solve_dc(const Network& network) override {
    const ngspice_detail::Deck deck = ngspice_detail::make_deck(network, Analysis::dc);
    return ngspice_detail::dc_solution(network, deck, run(deck, Analysis::dc, 0.0),
                                       kBatchBackendName);
  }

  AcSolution solve_ac(const Network& network, double frequency_hz) override {
    ngspice_detail::check_frequency(frequency_hz);
    const ngspice_detail::Deck deck = ngspice_detail::make_deck(network, Analysis::ac);
    return ngspice_detail::ac_solution(network, deck, run(deck, Analysis::ac, frequency_hz),
                                       frequency_hz, kBatchBackendName);
  }

  TransientSolution solve_transient(const Network& network,
                                    const TransientOptions& options) override {
    const ngspice_detail::Deck deck = ngspice_detail::make_transient_deck(network, options);
    std::string netlist;
    for (const std::string& line : deck.netlist_lines()) netlist += line + "\n";
    const std::string raw =
        run_batch_text(netlist, ngspice_detail::transient_command(options), options_);
    // The rawfile's names are ngspice's print names already: "time", "v(node)", "i(source)".
    std::map<std::string, std::vector<double>> series;
    for (const ngspice::Vectors& point : parse_ascii_rawfile_points(raw))
      for (const auto& [name, value] : point) series[name].push_back(value.real());
    return ngspice_detail::transient_solution(network, deck, series, options, kBatchBackendName);
  }

 private:
  ngspice::Vectors run(const ngspice_detail::Deck& deck, Analysis analysis, double frequency_hz) {
    std::string netlist;
    for (const std::string& line : deck.netlist_lines()) netlist += line + "\n";
    return ngspice::run_batch(netlist, analysis, frequency_hz, options_);
  }

  // Looked up once, at construction, so that a missing executable shows at once.
  ngspice::BatchOptions options_{.executable = ngspice::find_ngspice_executable()};
};

}  // namespace

namespace detail {
std::unique_ptr<Backend> make_ngspice_batch_backend() {
  return std::make_unique<NgspiceBatchBackend>();
}
}  // namespace detail

std::string ngspice::find_ngspice_executable() {
  const char* path = std::getenv("PATH");
  std::istringstream folders(path ? path : "");
  for (std::string folder; std::getline(folders, folder, ':');) {
    const fs::path candidate = fs::path(folder.empty() ? "." : folder) / "ngspice";
    std::error_code error;
    if (fs::is_regular_file(candidate, error) && ::access(candidate.c_str(), X_OK) == 0)
      return fs::absolute(candidate).string();
  }
  fail("no 'ngspice' executable on PATH (Debian: apt-get install ngspice)");
}

ngspice::Vectors ngspice::run_batch(const std::string& netlist, Analysis analysis,
                                    double frequency_hz, const BatchOptions& options) {
  return parse_ascii_rawfile(
      run_batch_text(netlist, analysis_command(analysis, frequency_hz), options));
}

namespace {

std::string run_batch_text(const std::string& netlist, const std::string& command,
                           const ngspice::BatchOptions& options) {
  const std::string executable =
      options.executable.empty() ? ngspice::find_ngspice_executable() : options.executable;
  TemporaryFolder folder;
  {
    std::ofstream file(folder.path() / "circuit.cir");
    file << with_control_block(
        netlist, ".control\nset filetype=ascii\n" + command + "\nwrite result.raw\nquit\n.endc\n");
    if (!file) fail("cannot write the netlist in " + folder.path().string());
  }
  // -n: no user or local .spiceinit, so a personal setting cannot change the results.
  const ProcessResult result =
      run_process({executable, "-b", "-n", "circuit.cir"}, folder.path(), options.timeout);
  if (result.exit_status != 0)
    fail("ngspice exited with status " + std::to_string(result.exit_status) + "; its stderr:\n" +
         result.standard_error);
  // For our linear circuits ngspice writes to stderr only when something went wrong
  // (parse errors, singular matrices and the gmin stepping that tries to rescue them).
  // Except the progress of a long transient ("Reference value : 1.2e-04", carriage-return
  // separated), which is chatter.
  std::string errors = result.standard_error;
  for (std::size_t at; (at = errors.find("Reference value")) != std::string::npos;) {
    const std::size_t end = errors.find_first_of("\r\n", at);
    errors.erase(at, end == std::string::npos ? std::string::npos : end - at + 1);
  }
  if (errors.find_first_not_of(" \r\n") != std::string::npos)
    fail("ngspice reported:\n" + result.standard_error);
  const fs::path raw = folder.path() / "result.raw";
  if (!fs::exists(raw)) fail("ngspice wrote no results; its output:\n" + result.standard_output);
  return read_text(raw);
}

}  // namespace

}  // namespace bearingsim::electrics
