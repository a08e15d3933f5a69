#include "host/primitives/model_check.hpp"

#include <memory>

#include "firmware/model/model.hpp"
#include "firmware/model/model_table.hpp"
#include "host/common/table_file.hpp"

namespace walkreach::primitives {

ModelInfo read_model_table(const std::vector<std::uint8_t>& image, const std::string& path) {
  tables::TableView view;
  tables::TableExpectation e;
  e.kind = tables::TableKind::model;
  const auto st = view.parse(image.data(), image.size(), e);
  if (st != tables::TableStatus::ok)
    throw host::TableFileError(path + ": not a valid model table: " + tables::name(st) + ": " + tables::describe(st));
  auto robot = std::make_unique<model::Model>();
  model::ModelLoadError err;
  if (model::load_model(view, *robot, &err) != model::ModelStatus::ok)
    throw host::TableFileError(path + ": model table refused: " + model::name(err.status));
  ModelInfo info;
  info.hash = view.header().model_hash;
  const auto& names = demos::hrp2_joint_names();
  for (std::size_t j = 0; j < names.size(); ++j) {
    const int idx = model::find_joint(*robot, names[j].c_str());
    if (idx < 0)
      throw host::TableFileError(path + ": joint " + names[j] + " of the demonstrations is not a joint of the model");
    if (idx != static_cast<int>(j))
      throw host::TableFileError(path + ": joint " + names[j] + " is model joint " + std::to_string(idx) +
                                 ", the controller order expects " + std::to_string(j));
    info.limits.push_back({robot->lower_limit[idx], robot->upper_limit[idx], robot->velocity_limit[idx]});
  }
  return info;
}

ModelInfo read_model_table_file(const std::string& path) { return read_model_table(host::read_table_file(path), path); }

}  // namespace walkreach::primitives
