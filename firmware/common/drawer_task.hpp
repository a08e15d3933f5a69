// The drawer task's geometry (paper Sec. 3.1: walk to a drawer, open it with the left hand,
// reach into it with the right): one definition for the three places that must agree —
// the demonstrations the primitives are learned from (host/demos), the simulator's scene
// (sim/scene.hpp) and the controller's reach targets (firmware/control/walking.hpp).
// Lateral offsets are in the goal frame (y left), relative to the drawer's centre line,
// which the goal's lateral offset places; heights above the ground. [m]
#pragma once

namespace walkreach::task {

// Where the hands go. The demonstrations put the pelvis on the drawer's centre line at
// half-sitting height (BODY origin 0.6487 m): handle 0.22 m left and 0.22 m above it,
// object 0.20 m right and 0.14 m above it.
inline constexpr double kHandleHeight = 0.8687;     // handle centre
inline constexpr double kHandleLateral = 0.22;      // handle centre, left of the centre line
inline constexpr double kHandleProtrusion = 0.05;   // handle centre in front of the drawer front
inline constexpr double kObjectHeight = 0.7887;     // object centre, resting on the drawer bottom
inline constexpr double kObjectLateral = -0.20;     // object centre, right of the centre line
inline constexpr double kDrawerPull = 0.20;         // how far the left hand pulls the drawer out

// The drawer that gives those positions (the object is a cube resting on the bottom).
inline constexpr double kObjectSize = 0.06;         // cube edge
inline constexpr double kDrawerWall = 0.015;        // bottom and wall thickness
inline constexpr double kDrawerHeight = 0.20;       // front panel height
inline constexpr double kDrawerWidth = 0.60;        // outer width: the object and the handle inside it
inline constexpr double kDrawerTopHeight = kObjectHeight - 0.5 * kObjectSize - kDrawerWall + kDrawerHeight;
inline constexpr double kHandleBelowTop = kDrawerTopHeight - kHandleHeight;

}  // namespace walkreach::task
