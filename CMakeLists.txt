cmake_minimum_required(VERSION 3.25)
project(walkreach VERSION 0.1.0 LANGUAGES C CXX)

# What this build contains. The presets (CMakePresets.json) set these; see README.md.
#   host           : everything (firmware, HAL backends, simulator, host tools, tests, benches)
#   aarch64        : firmware + HAL for the robot computer, firmware unit tests under qemu
#   baremetal-check: firmware core only, linked for arm-none-eabi with no heap
#   fuzz           : libFuzzer targets (clang-14)
option(WALKREACH_HOST_TOOLS "Build host tools and the simulator (needs urdfdom, ODE, LIBSVM, KDL)" ON)
option(WALKREACH_TESTS "Build tests" ON)
option(WALKREACH_BENCHMARKS "Build Google Benchmark binaries" ON)
option(WALKREACH_BAREMETAL "Firmware-core-only bare-metal build (arm-none-eabi, no heap)" OFF)
option(WALKREACH_FUZZ "Build libFuzzer targets (clang)" OFF)
option(WALKREACH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

if(WALKREACH_SANITIZE)
  # vptr checks need RTTI, which firmware code is built without.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

include(cmake/walkreach.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Firmware: pure libraries (no heap, no exceptions, no RTTI) + the Linux app.
add_subdirectory(firmware)
if(NOT WALKREACH_BAREMETAL)
  add_subdirectory(hal)
endif()

if(WALKREACH_HOST_TOOLS AND NOT WALKREACH_BAREMETAL)
  add_subdirectory(sim)
  add_subdirectory(host)
endif()

if(WALKREACH_BAREMETAL OR WALKREACH_TESTS OR WALKREACH_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
