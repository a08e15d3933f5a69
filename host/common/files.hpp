// Small file-system helpers of the host tools (std::filesystem underneath). Each throws
// std::runtime_error naming the path on failure.
#pragma once

#include <string>
#include <vector>

namespace walkreach::host {

std::string read_text_file(const std::string& path);           // the whole file, bytes as they are
bool file_exists(const std::string& path);                    // a regular file
void make_directories(const std::string& path);               // like mkdir -p
void copy_file(const std::string& from, const std::string& to);  // overwrites `to`
// The regular files of `dir` whose names start with `prefix` and end with `suffix`,
// sorted by name, as paths.
std::vector<std::string> list_files(const std::string& dir, const std::string& prefix, const std::string& suffix);
// A number for a command line: "%.6f", no exponent.
std::string format_number(double v);

}  // namespace walkreach::host
