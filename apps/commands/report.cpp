#include "commands/report.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "install_paths.hpp"

namespace bearingsim::app {

int make_report(const std::filesystem::path& dir, bool quiet) {
  const char* env = std::getenv("BEARINGSIM_PYTHON");
  const std::string python = env && *env ? env : BEARINGSIM_PYTHON;
  const std::string script = report_script_path().string();
  if (!std::filesystem::exists(script)) {
    std::fprintf(stderr, "bearingsim: error: report: the report script %s is missing\n",
                 script.c_str());
    return 2;
  }
  std::vector<std::string> args = {python, script, dir.string()};
  if (quiet) args.push_back("--quiet");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("bearingsim: report: fork");
    return 3;
  }
  if (pid == 0) {
    execv(python.c_str(), argv.data());
    std::fprintf(stderr, "bearingsim: error: report: cannot run %s\n", python.c_str());
    _exit(3);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace bearingsim::app
