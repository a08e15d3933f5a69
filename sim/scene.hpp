// The drawer scene of the task (paper Sec. 3.1): a cabinet with a prismatic drawer
// and a handle, an object inside the drawer. World frame: the robot starts at the origin
// facing +x; the drawer front faces the robot. [m], [kg].
#pragma once

#include <Eigen/Core>

#include "firmware/common/drawer_task.hpp"

namespace walkreach::sim {

struct SceneConfig {
  bool enabled = false;
  double drawer_distance = 2.0;   // [m] world x of the drawer front (closed) from the robot's start
  double lateral_offset = 0.0;    // [m] world y of the drawer centre (left positive)
  double yaw = 0.0;               // [rad] the cabinet turned about the vertical (its front faces -x
                                  // at 0); built at 0, turned by Simulation::move_scene only
  double object_depth = 0.2;      // [m] object centre behind the drawer front, clamped inside the drawer
  // defaults: the task geometry of firmware/common/drawer_task.hpp
  double drawer_top_height = task::kDrawerTopHeight;  // [m] top of the drawer front
  double drawer_height = task::kDrawerHeight;         // [m] front panel height
  double drawer_width = task::kDrawerWidth;           // [m] outer width (y)
  double drawer_depth = 0.46;       // [m] inner depth (x)
  double drawer_mass = 2.0;         // [kg]
  double drawer_travel = 0.35;      // [m] maximal opening
  double drawer_friction = 5.0;     // [N] Coulomb friction of the slide
  double handle_height_below_top = task::kHandleBelowTop;  // [m] handle centre below the drawer top
  double handle_lateral = task::kHandleLateral;        // [m] handle centre left of the drawer centre
  double handle_protrusion = task::kHandleProtrusion;  // [m] handle centre in front of the drawer front
  double object_lateral = task::kObjectLateral;        // [m] object centre left of the drawer centre
  double object_size = task::kObjectSize;              // [m] cube edge
  double object_mass = 0.2;         // [kg]
  double mu = 0.8;                  // friction of object / drawer / hand contacts
};

struct Scene {
  SceneConfig config;
  double drawer_opening = 0.0;                          // [m] how far the drawer is pulled out (>= 0)
  Eigen::Vector3d handle_position = Eigen::Vector3d::Zero();  // [m] world, grasp point of the handle
  Eigen::Vector3d object_position = Eigen::Vector3d::Zero();  // [m] world, object centre
};

}  // namespace walkreach::sim
