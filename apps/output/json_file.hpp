// JSON output (run summaries) that is never half-written and never holds a silent null where
// a number was: JSON has no inf/NaN, and nlohmann::json would print them as null.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace bearingsim::output {

// A copy of `value` with every +inf/-inf number replaced by the string "inf"/"-inf".
// A NaN is a defect of whatever computed it: std::domain_error naming its JSON pointer
// (e.g. "/balls/3/load").
nlohmann::json with_finite_numbers(const nlohmann::json& value);

// with_finite_numbers(value) as text, indented by `indent` (-1: compact), UTF-8 kept as is,
// with a final newline.
std::string to_json_text(const nlohmann::json& value, int indent = 2);

// Writes to_json_text(value, indent) to a temporary file in path's folder, fsyncs it and
// renames it over `path`: a reader (or a crash) sees the old file or the new one, never a
// mix. Nothing is created if serialisation fails. std::runtime_error naming the path on I/O
// errors.
void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& value,
                           int indent = 2);

}  // namespace bearingsim::output
