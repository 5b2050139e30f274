// Helpers the app tests share for driving the built CLI (BEARINGSIM_CLI) and for scratch
// folders.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace bearingsim::app::testing {

struct CliResult {
  int code = -1;
  std::string err;
};

// Runs the CLI with stderr captured; stdout discarded.
inline CliResult cli(const std::string& args) {
  namespace fs = std::filesystem;
  const fs::path err_file =
      fs::temp_directory_path() / ("bearingsim_cli_" + std::to_string(getpid()) + ".err");
  const std::string cmd =
      std::string(BEARINGSIM_CLI) + " " + args + " >/dev/null 2>" + err_file.string();
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err_file);
  return r;
}

// An empty path under the temporary folder, unique to this process.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("bearingsim_test_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  return d;
}

}  // namespace bearingsim::app::testing
