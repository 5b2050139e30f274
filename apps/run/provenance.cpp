#include "run/provenance.hpp"

#include <unistd.h>

#include <array>
#include <ctime>

#include "version.hpp"

namespace bearingsim::app {

namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text.data();
}

std::string host_name() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0 || name[0] == '\0') return "unknown";
  return name.data();
}

}  // namespace

Provenance provenance_now() {
  const BuildInfo& b = build_info();
  return {b.version, b.git_commit, b.build_type, b.compiler, utc_now(), host_name()};
}

nlohmann::json provenance_json(const Provenance& p) {
  return {{"version", p.version},   {"git_commit", p.git_commit},   {"build_type", p.build_type},
          {"compiler", p.compiler}, {"started_utc", p.started_utc}, {"host", p.host}};
}

std::string provenance_comment(const Provenance& p) {
  return "# bearingsim " + p.version + " (git " + p.git_commit + ", " + p.build_type + ", " +
         p.compiler + "), started " + p.started_utc + " on " + p.host + "\n";
}

void write_provenance_attributes(output::H5File& file, const Provenance& p) {
  const nlohmann::json fields = provenance_json(p);
  for (const auto& [name, value] : fields.items())
    file.set_attribute("/", name, value.get<std::string>());
}

}  // namespace bearingsim::app
