# Prioritized whole-body IK (docs/ik.md): closed-form legs, CoM loop on the waist, hand
# tasks and posture in the null space.
walkreach_firmware_library(wr_ik ik.cpp)
target_link_libraries(wr_ik PUBLIC wr_model)
# Debug (the debug-asan preset): -O1 keeps asserts and sanitizers but inlines Eigen.
target_compile_options(wr_ik PRIVATE $<$<CONFIG:Debug>:-O1>)
