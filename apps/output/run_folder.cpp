#include "output/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>

namespace bearingsim::output {
namespace fs = std::filesystem;

namespace {

constexpr const char* kLockName = ".bearingsim.lock";

// Built by appending: GCC 12 warns falsely (-Wrestrict) about `"'" + std::string` at -O3.
std::string quoted(const fs::path& p) {
  std::string out(1, '\'');
  out += p.string();
  out += '\'';
  return out;
}

[[noreturn]] void refuse(std::string_view option, const std::string& what) {
  throw OutputPathError(std::string(option) + ": " + what);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

// The folder must be a folder, or not exist below a folder we may write into.
void check_shape(const fs::path& dir, std::string_view option) {
  if (dir.empty()) refuse(option, "the output folder must not be empty");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) refuse(option, quoted(dir) + " exists and is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
      refuse(option, "cannot write into " + quoted(dir) + ": " + std::strerror(errno));
    return;
  }
  // The nearest existing ancestor must be a writable folder.
  fs::path up = fs::absolute(dir, ec).parent_path();
  while (!up.empty() && !fs::exists(up, ec) && up != up.root_path()) up = up.parent_path();
  if (!fs::is_directory(up, ec))
    refuse(option, "cannot make " + quoted(dir) + ": " + quoted(up) + " is not a folder");
  if (::access(up.c_str(), W_OK | X_OK) != 0)
    refuse(option, "cannot make " + quoted(dir) + ": " + quoted(up) + " is not writable (" +
                       std::strerror(errno) + ")");
}

// Another live run holds the lock: flock is released when its holder dies, so a lock file
// left by a killed run does not count.
bool held_by_another_run(const fs::path& dir) {
  const fs::path lock = dir / kLockName;
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // also drops the lock if we got it
  return held;
}

void refuse_earlier_run(const fs::path& dir, std::string_view option) {
  const std::vector<std::string> present = present_run_files(dir);
  if (!present.empty())
    refuse(option, quoted(dir) + " holds an earlier run (" + joined(present) +
                       "); choose another folder or pass --overwrite");
}

}  // namespace

const std::vector<std::string>& run_file_names() {
  // Hidden .partial files are an interrupted write's leftovers: part of the earlier run.
  static const std::vector<std::string> names = {"results.h5",
                                                 "summary.json",
                                                 "scene.toml",
                                                 "results.xdmf",
                                                 "run.log",
                                                 "report.html",
                                                 "comparison.json",
                                                 "diagnosis.json",
                                                 "figures",
                                                 ".results.h5.partial",
                                                 ".results.h5.final.partial",
                                                 ".summary.json.partial",
                                                 ".scene.toml.partial",
                                                 ".run.log.partial"};
  return names;
}

std::vector<std::string> present_run_files(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const std::string& name : run_file_names())
    if (fs::exists(dir / name, ec)) out.push_back(name);
  return out;
}

void check_output_folder(const fs::path& dir, std::string_view option) {
  check_shape(dir, option);
}

void check_output_file(const fs::path& file, std::string_view option) {
  if (file.empty()) refuse(option, "the output file name must not be empty");
  std::error_code ec;
  if (fs::is_directory(file, ec)) refuse(option, quoted(file) + " is a folder; give a file name");
  const fs::path parent = fs::absolute(file, ec).parent_path();
  if (!fs::is_directory(parent, ec)) refuse(option, quoted(parent) + " is not a folder");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    refuse(option, "cannot write into " + quoted(parent) + ": " + std::strerror(errno));
}

void check_run_folder(const fs::path& dir, bool overwrite, std::string_view option) {
  check_shape(dir, option);
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (held_by_another_run(dir))
    refuse(option, quoted(dir) + " is in use by another bearingsim run");
  if (!overwrite) refuse_earlier_run(dir, option);
}

RunFolder RunFolder::claim(const fs::path& dir, bool overwrite, std::string_view option) {
  check_shape(dir, option);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) refuse(option, "cannot make " + quoted(dir) + ": " + ec.message());
  RunFolder folder;
  folder.dir_ = dir;
  const fs::path lock = dir / kLockName;
  folder.lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (folder.lock_fd_ < 0)
    refuse(option, "cannot write into " + quoted(dir) + ": " + std::strerror(errno));
  if (::flock(folder.lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    // The destructor closes the descriptor, which we never locked.
    if (err == EWOULDBLOCK) refuse(option, quoted(dir) + " is in use by another bearingsim run");
    refuse(option, "cannot lock " + quoted(lock) + ": " + std::strerror(err));
  }
  // Who holds it, for whoever looks (the lock itself is the flock, not this text).
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(folder.lock_fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(folder.lock_fd_, pid.data(), pid.size(), 0);
  }
  if (!overwrite) {
    refuse_earlier_run(dir, option);
  } else {
    for (const std::string& name : present_run_files(dir)) {
      fs::remove_all(dir / name, ec);
      if (ec)
        refuse(option,
               "cannot clear the earlier run's " + quoted(dir / name) + ": " + ec.message());
    }
  }
  return folder;
}

RunFolder::RunFolder(RunFolder&& other) noexcept
    : dir_(std::move(other.dir_)), lock_fd_(std::exchange(other.lock_fd_, -1)) {}

RunFolder& RunFolder::operator=(RunFolder&& other) noexcept {
  if (this != &other) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    dir_ = std::move(other.dir_);
    lock_fd_ = std::exchange(other.lock_fd_, -1);
  }
  return *this;
}

RunFolder::~RunFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

std::string condense_to_run_log(const fs::path& dir, std::string_view text) {
  const std::size_t newline = text.find('\n');
  std::string line(text.substr(0, newline));
  {
    std::ofstream log(dir / "run.log", std::ios::app);
    log << text << '\n';
    if (!log) return line;  // the line still says what failed
  }
  if (newline != std::string_view::npos)
    line += " (full text in " + (dir / "run.log").string() + ")";
  return line;
}

void write_text_atomically(const fs::path& file, std::string_view text) {
  std::string name(1, '.');
  name += file.filename().string();
  name += ".partial";
  const fs::path part = file.parent_path() / name;
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + part.string());
  }
  fs::rename(part, file);
}

}  // namespace bearingsim::output
