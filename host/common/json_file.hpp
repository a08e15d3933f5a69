// JSON the host tools write: nlohmann/json, keys in insertion order, two-space indent.
// A non-finite double is written as null (nlohmann's behaviour for NaN and infinities):
// "not measured" and "not a number" both read as null (docs/host.md "Files the tools write").
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace walkreach::host {

using Json = nlohmann::ordered_json;

// v when measured and finite, otherwise null.
inline Json number_or_null(double v, bool measured = true) { return measured ? Json(v) : Json(nullptr); }

// Writes `doc` to `path` (dump with indent 2, newline at the end). Throws std::runtime_error
// naming the file when it cannot be written.
void write_json(const std::string& path, const Json& doc);
// Reads a JSON file. Throws std::runtime_error naming the file and the parse error.
Json read_json(const std::string& path);

}  // namespace walkreach::host
