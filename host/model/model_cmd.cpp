// `walkreach model build --urdf FILE --out FILE` and the model-table describer used by
// `walkreach table check FILE` (docs/model.md).
#include <cinttypes>
#include <cstdio>
#include <memory>
#include <string>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/model_table.hpp"
#include "host/cli/command.hpp"
#include "host/common/table_file.hpp"
#include "host/model/urdf_model.hpp"

namespace {

using namespace walkreach;

// Prints the model and checks it loads into the firmware Model.
bool describe_model_table(const tables::TableView& view, std::string& error) {
  auto m = std::make_unique<model::Model>();
  model::ModelLoadError where;
  const model::ModelStatus st = model::load_model(view, *m, &where);
  if (st != model::ModelStatus::ok) {
    error = std::string(model::name(st)) + " in section " + model::name(where.section) +
            (where.index >= 0 ? " element " + std::to_string(where.index) : std::string());
    return false;
  }
  const model::Model& M = *m;
  std::printf("  model         %d joints, %d bodies, %d frames, total mass %.4f kg, gravity (%g, %g, %g) m/s^2\n",
              M.n_joints, M.n_bodies, M.n_frames, M.total_mass, M.gravity.x(), M.gravity.y(), M.gravity.z());
  std::printf("  bodies        %-20s %-14s %-11s %8s %9s %9s %7s %7s %9s\n", "joint", "link", "type", "mass kg", "lower",
              "upper", "vel", "effort", "half-sit");
  std::printf("    %2d %-20s %-14s %-11s %8.4f\n", 0, M.joint_name[0], M.body_name[0], model::name(M.joint_type[0]),
              M.mass[0]);
  for (int i = 1; i < M.n_bodies; ++i) {
    const int j = i - 1;
    std::printf("    %2d %-20s %-14s %-11s %8.4f %9.4f %9.4f %7.3f %7.1f %9.4f  parent %d\n", i, M.joint_name[i],
                M.body_name[i], model::name(M.joint_type[i]), M.mass[i], M.lower_limit[j], M.upper_limit[j],
                M.velocity_limit[j], M.effort_limit[j], M.half_sitting[7 + j], M.parent[i]);
  }
  std::printf("  frames       ");
  for (int k = 0; k < M.n_frames; ++k) std::printf(" %s", M.frame_name[k]);
  std::printf("\n");
  // Half-sitting figures: base height, sole heights, CoM (the LIPM height).
  auto data = std::make_unique<model::Data>();
  model::ConfigVector q = M.half_sitting;
  const model::Vector3 com = model::center_of_mass(M, *data, q);
  model::update_frame_placements(M, *data);
  std::printf("  half-sitting  base (%.6f, %.6f, %.6f) m, CoM (%.4f, %.4f, %.4f) m\n", q[0], q[1], q[2], com.x(),
              com.y(), com.z());
  for (const char* sole : {"RLEG_SOLE", "LLEG_SOLE"}) {
    const int f = model::find_frame(M, sole);
    if (f >= 0)
      std::printf("  %-13s (%.6f, %.6f, %.6f) m in half-sitting\n", sole, data->opf[f].x(), data->opf[f].y(),
                  data->opf[f].z());
  }
  return true;
}

const bool registered = host::register_table_describer(tables::TableKind::model, &describe_model_table);

}  // namespace

WALKREACH_COMMAND(model_build, "model build", "build the model table from a URDF") {
  using namespace walkreach;
  (void)registered;
  struct Options {
    std::string urdf, out, label;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--urdf", o->urdf, "the robot's URDF")->required();
  app.add_option("--out", o->out, "the model table to write")->required();
  app.add_option("--label", o->label, "the table's label");
  return [o] {
    // errors: host::UrdfError / TableFileError, one line, printed by the CLI's main
    const host::RobotDescription robot = host::parse_urdf_file(o->urdf);
    const std::vector<std::uint8_t> image = host::build_model_table(robot, o->label);
    host::load_model_image(image, o->out);  // the firmware loader accepts what we wrote
    host::write_file_atomic(o->out, image);
    tables::TableView view;
    const tables::TableStatus parsed = view.parse(image.data(), image.size());
    if (parsed != tables::TableStatus::ok)
      throw host::TableFileError(o->out + ": written table refused: " + tables::describe(parsed));
    std::printf("%s: model table, %d joints, %zu frames, %.4f kg, %zu bytes, model hash %016" PRIx64 "%s\n",
                o->out.c_str(), robot.joint_count(), robot.frames.size(), robot.total_mass(), image.size(),
                view.header().model_hash, robot.has_half_sitting ? "" : " (no half_sitting configuration)");
    return 0;
  };
}
