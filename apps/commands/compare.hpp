// `bearingsim compare A B` (docs/commands.md): two runs' summaries side by side, every number
// with its relative difference, and whether they agree within a tolerance.
#pragma once

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace bearingsim::app {

struct CompareOptions {
  double rtol = 1e-9;  // relative: |a − b| <= rtol·max(|a|, |b|) ...
  double atol = 0.0;   // ... or |a − b| <= atol
  bool differences_only = false;
};

// One number of the summaries, by its path ("load_distribution.Q_N[3]"); null on the side
// that does not have it.
struct ComparedNumber {
  std::string path;
  nlohmann::json a, b;
  double relative = 0.0;  // |a − b| / max(|a|, |b|); inf when one side is missing
  bool within = true;
};

struct SummaryComparison {
  std::vector<ComparedNumber> numbers;
  std::size_t beyond = 0;  // numbers not within the tolerance
};

// A results folder's summary.json, or a summary file itself. Throws SceneError naming
// `which` ("A", "B") when it is neither or cannot be read (exit 2).
nlohmann::json read_summary(const std::string& path, const std::string& which);

// Every number of either summary, in A's order then B's extra ones. What depends on the
// machine, the moment or the folder (provenance, timing, memory, wall times, paths) is left
// out, as the reference test leaves it out; strings and booleans are not compared.
SummaryComparison compare_summaries(const nlohmann::json& a, const nlohmann::json& b,
                                    const CompareOptions& options);

// The table: quantity, A, B, relative difference ('*' beyond the tolerance), and a last line
// with the counts.
void print_comparison(std::ostream& out, const SummaryComparison& c, const CompareOptions& options);

// The CLI's compare: 0 when every number agrees, 1 otherwise; throws SceneError (exit 2)
// for bad input.
int compare_command(const std::string& a, const std::string& b, const CompareOptions& options,
                    std::ostream& out);

}  // namespace bearingsim::app
