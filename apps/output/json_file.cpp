#include "apps/output/json_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace bearingsim::output {

namespace {

using nlohmann::json;

json finite_copy(const json& value, const json::json_pointer& where) {
  switch (value.type()) {
    case json::value_t::object: {
      json out = json::object();
      for (const auto& [key, item] : value.items()) out[key] = finite_copy(item, where / key);
      return out;
    }
    case json::value_t::array: {
      json out = json::array();
      for (std::size_t i = 0; i < value.size(); ++i)
        out.push_back(finite_copy(value[i], where / i));
      return out;
    }
    case json::value_t::number_float: {
      const double x = value.get<double>();
      if (std::isnan(x)) {
        const std::string at = where.to_string();
        throw std::domain_error("NaN in JSON output at " + (at.empty() ? "the root" : at));
      }
      if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
      return value;
    }
    default:
      return value;
  }
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
  throw std::runtime_error("cannot write JSON file '" + path.string() + "': " + what + ": " +
                           std::strerror(err));
}

// Removes the temporary file unless it was renamed into place, and closes it.
class TempFile {
 public:
  explicit TempFile(const std::filesystem::path& target) : target_(target) {
    const std::filesystem::path dir =
        target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    // Hidden, and named after the target, so a leftover from a killed process is recognisable.
    std::string pattern = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    fd_ = ::mkstemp(buffer.data());
    if (fd_ < 0) fail(target, "cannot create a temporary file in '" + dir.string() + "'", errno);
    name_ = buffer.data();
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!name_.empty()) ::unlink(name_.c_str());
  }

  void write_all(std::string_view text) {
    while (!text.empty()) {
      const ssize_t n = ::write(fd_, text.data(), text.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(target_, "write failed", errno);
      }
      text.remove_prefix(static_cast<std::size_t>(n));
    }
  }

  void commit() {
    // mkstemp creates the file readable by its owner only; a summary is for everyone's tools.
    if (::fchmod(fd_, 0644) != 0) fail(target_, "chmod failed", errno);
    // Without fsync the rename can reach the disk before the data, and a power cut would
    // leave an empty summary in place of the old one.
    if (::fsync(fd_) != 0) fail(target_, "fsync failed", errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail(target_, "close failed", errno);
    if (::rename(name_.c_str(), target_.c_str()) != 0) fail(target_, "rename failed", errno);
    name_.clear();
  }

 private:
  std::filesystem::path target_;
  std::string name_;
  int fd_ = -1;
};

// Makes the rename itself durable. Best effort: the file is already complete and in place,
// and some file systems cannot fsync a folder.
void sync_folder(const std::filesystem::path& target) {
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

nlohmann::json with_finite_numbers(const nlohmann::json& value) {
  return finite_copy(value, json::json_pointer());
}

std::string to_json_text(const nlohmann::json& value, int indent) {
  // Strict UTF-8: an invalid string is an error, not a silently replaced character.
  return with_finite_numbers(value).dump(indent, ' ', false, json::error_handler_t::strict) + "\n";
}

void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& value,
                           int indent) {
  const std::string text = to_json_text(value, indent);  // throws before anything is created
  TempFile temp(path);
  temp.write_all(text);
  temp.commit();
  sync_folder(path);
}

}  // namespace bearingsim::output
