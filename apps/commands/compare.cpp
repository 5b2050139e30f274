#include "commands/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "scene/scene.hpp"

namespace bearingsim::app {

using nlohmann::json;

namespace {

// What depends on the machine, the moment or the folder, not on the model (as
// tests/apps/test_reference_results.cpp leaves out).
const std::set<std::string> kNotCompared = {"timing",  "memory", "provenance", "origin",
                                            "results", "wall_s", "solve_s"};

// The numeric leaves of a summary by path, in document order.
void flatten(const json& j, const std::string& path,
             std::vector<std::pair<std::string, json>>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items())
      if (!kNotCompared.count(key)) flatten(value, path.empty() ? key : path + "." + key, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      flatten(j[i], path + "[" + std::to_string(i) + "]", out);
  } else if (j.is_number()) {
    out.emplace_back(path, j);
  }
}

ComparedNumber compare_number(const std::string& path, const json& a, const json& b,
                              const CompareOptions& o) {
  ComparedNumber c{path, a, b};
  if (a.is_null() || b.is_null()) {
    c.relative = std::numeric_limits<double>::infinity();
    c.within = false;
    return c;
  }
  const double x = a.get<double>(), y = b.get<double>();
  const double scale = std::max(std::abs(x), std::abs(y));
  const double difference = std::abs(x - y);
  c.relative = x == y ? 0.0 : scale > 0.0 ? difference / scale : 0.0;
  c.within = x == y || difference <= o.atol || difference <= o.rtol * scale;
  return c;
}

std::string number_text(const json& v) {
  if (v.is_null()) return "-";
  char text[32];
  if (v.is_number_integer()) return v.dump();
  std::snprintf(text, sizeof text, "%.10g", v.get<double>());
  return text;
}

}  // namespace

json read_summary(const std::string& path, const std::string& which) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path file = path;
  if (fs::is_directory(file, ec)) {
    if (fs::exists(file / "sweep.json", ec) && !fs::exists(file / "summary.json", ec))
      throw SceneError(which + " = '" + path +
                       "': a sweep folder (compare two of its runs' folders)");
    file /= "summary.json";
    if (!fs::exists(file, ec))
      throw SceneError(which + " = '" + path +
                       "': no summary.json (not a finished results folder)");
  } else if (!fs::exists(file, ec)) {
    throw SceneError(which + " = '" + path + "': no such folder or file");
  }
  std::ifstream in(file);
  if (!in) throw SceneError(which + " = '" + path + "': cannot read " + file.string());
  try {
    json summary = json::parse(in);
    if (!summary.is_object()) throw SceneError(which + " = '" + path + "': not a summary");
    return summary;
  } catch (const json::parse_error&) {
    throw SceneError(which + " = '" + path + "': " + file.string() + " is not JSON");
  }
}

SummaryComparison compare_summaries(const json& a, const json& b, const CompareOptions& options) {
  std::vector<std::pair<std::string, json>> in_a, in_b;
  flatten(a, "", in_a);
  flatten(b, "", in_b);
  std::map<std::string, json> b_by_path(in_b.begin(), in_b.end());
  SummaryComparison c;
  std::set<std::string> seen;
  for (const auto& [path, value] : in_a) {
    const auto it = b_by_path.find(path);
    c.numbers.push_back(
        compare_number(path, value, it == b_by_path.end() ? json() : it->second, options));
    seen.insert(path);
  }
  for (const auto& [path, value] : in_b)
    if (!seen.count(path)) c.numbers.push_back(compare_number(path, json(), value, options));
  for (const ComparedNumber& n : c.numbers) c.beyond += n.within ? 0 : 1;
  return c;
}

void print_comparison(std::ostream& out, const SummaryComparison& c,
                      const CompareOptions& options) {
  std::size_t width = 8;
  for (const ComparedNumber& n : c.numbers) width = std::max(width, n.path.size());
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %18s  %18s  %10s\n", int(width), "quantity", "A", "B",
                "rel. diff");
  out << line;
  for (const ComparedNumber& n : c.numbers) {
    if (options.differences_only && n.within) continue;
    char relative[32];
    std::snprintf(relative, sizeof relative, "%.3g", n.relative);
    std::snprintf(line, sizeof line, "%-*s  %18s  %18s  %10s%s\n", int(width), n.path.c_str(),
                  number_text(n.a).c_str(), number_text(n.b).c_str(), relative,
                  n.within ? "" : " *");
    out << line;
  }
  std::snprintf(line, sizeof line,
                "%zu numbers compared: %zu within rtol = %g (atol = %g), %zu beyond (marked *)\n",
                c.numbers.size(), c.numbers.size() - c.beyond, options.rtol, options.atol,
                c.beyond);
  out << line;
}

int compare_command(const std::string& a, const std::string& b, const CompareOptions& options,
                    std::ostream& out) {
  for (const auto& [name, value] : {std::pair{"--rtol", options.rtol}, {"--atol", options.atol}})
    if (!(value >= 0.0) || !std::isfinite(value))
      throw SceneError(std::string(name) + ": must be a finite number >= 0 (got " +
                       number_text(json(value)) + ")");
  const json sa = read_summary(a, "A"), sb = read_summary(b, "B");
  const SummaryComparison c = compare_summaries(sa, sb, options);
  print_comparison(out, c, options);
  return c.beyond == 0 ? 0 : 1;
}

}  // namespace bearingsim::app
