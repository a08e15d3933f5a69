#include "host/common/json_file.hpp"

#include <fstream>
#include <stdexcept>

namespace walkreach::host {

void write_json(const std::string& path, const Json& doc) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << doc.dump(2) << '\n';
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

Json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    return Json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
}

}  // namespace walkreach::host
