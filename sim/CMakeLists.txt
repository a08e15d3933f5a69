# ODE simulation of HRP-2 (docs/sim.md): URDF -> ODE model, servos, sensors,
# drawer scene, fall detection (docs/sim.md). Library wr_sim; the HAL adapter is hal/sim.
find_package(PkgConfig REQUIRED)
pkg_check_modules(WR_ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(WR_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

# The one URDF reader (sim/robot_description.hpp), also used by host/model: no ODE.
add_library(wr_robot_description STATIC robot_description.cpp)
target_link_libraries(wr_robot_description PUBLIC walkreach_host_flags Eigen3::Eigen PRIVATE PkgConfig::WR_URDFDOM)

# simulation.cpp and the files of its seams (sim/simulation_impl.hpp, docs/sim.md "Source layout")
add_library(wr_sim STATIC simulation.cpp model_building.cpp ode_world.cpp collision.cpp
            servos.cpp sensors.cpp scene.cpp hrp2.cpp multibody_zmp.cpp)
target_link_libraries(wr_sim PUBLIC wr_robot_description walkreach_host_flags Eigen3::Eigen PkgConfig::WR_ODE)
# ODE headers default to dDOUBLE (ode/precision.h); simulation.cpp asserts dReal is double.
target_compile_definitions(wr_sim PRIVATE WALKREACH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The virtual robot on the CAN buses (walkreach-virtual-robot): the simulator behind virtual drives.
add_subdirectory(virtual_robot)
