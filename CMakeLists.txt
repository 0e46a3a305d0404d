cmake_minimum_required(VERSION 3.18)
# C is needed as well: PCL's config asks for MPI::MPI_C through its VTK dependency chain.
project(memnav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MEMNAV_BUILD_PYTHON "Build the pybind11 module memnav._core" ${SKBUILD})
option(MEMNAV_BUILD_TESTS "Build the GoogleTest suite" OFF)
option(MEMNAV_BUILD_APPS "Build the C++ benchmark executables" OFF)
# memnav is built from source on the machine that runs it (pip install .), so by default
# it uses that CPU's vector units (AVX2 here, NEON on a Jetson). Turn off for a wheel
# meant for other machines.
option(MEMNAV_NATIVE "Compile for the building machine's CPU (-march=native)" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer over memnav and its tests
# (scripts/test.sh --sanitize): any report fails the run.
option(MEMNAV_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets of the C++ entry points (cpp/fuzz, scripts/fuzz.sh --cpp); clang only.
option(MEMNAV_FUZZ "Build the libFuzzer targets, everything with -fsanitize=fuzzer-no-link,address,undefined" OFF)
if(MEMNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(MEMNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MEMNAV_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

if(MEMNAV_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native MEMNAV_HAS_MARCH_NATIVE)
  if(MEMNAV_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/third_party/cmake)
include(MemnavDependencies)

add_library(memnav_core STATIC
  cpp/src/baselines/dwa/critics.cpp
  cpp/src/baselines/dwa/dwa_planner.cpp
  cpp/src/baselines/dwa/global_plan.cpp
  cpp/src/baselines/dwa/local_costmap.cpp
  cpp/src/baselines/dwa/trajectory.cpp
  cpp/src/core/point_sets.cpp
  cpp/src/estimation/pose_ekf.cpp
  cpp/src/field/circle_field.cpp
  cpp/src/field/field_set.cpp
  cpp/src/field/gpdf.cpp
  cpp/src/field/safety_gp.cpp
  cpp/src/control/barrier.cpp
  cpp/src/control/ce_cbf_controller.cpp
  cpp/src/control/circulation.cpp
  cpp/src/control/command_polygon.cpp
  cpp/src/control/barriers.cpp
  cpp/src/control/guidance.cpp
  cpp/src/control/mcbf_controller.cpp
  cpp/src/control/nominal.cpp
  cpp/src/control/people_preview.cpp
  cpp/src/control/stage.cpp
  cpp/src/control/unicycle.cpp
  cpp/src/control/yield.cpp
  cpp/src/control/qp_solver.cpp
  cpp/src/mapping/beam_scan.cpp
  cpp/src/mapping/deskew.cpp
  cpp/src/mapping/occupancy_grid.cpp
  cpp/src/mapping/occupancy_grid_pcl.cpp
  cpp/src/perception/cross_validation.cpp
  cpp/src/perception/hungarian.cpp
  cpp/src/perception/instance_mask.cpp
  cpp/src/perception/lidar_detector.cpp
  cpp/src/perception/people_perception.cpp
  cpp/src/perception/people_tracker.cpp
  cpp/src/perception/pinhole_camera.cpp
  cpp/src/perception/shape_fit.cpp
  cpp/src/planning/distance_transform.cpp
  cpp/src/planning/route_planner.cpp
  cpp/src/scene/grid_dbscan.cpp
  cpp/src/scene/marching_squares.cpp
  cpp/src/sim/lidar.cpp
  cpp/src/sim/polygon_world.cpp
  cpp/src/sim/ray_fan.cpp
  cpp/src/sim/camera.cpp
  cpp/src/sim/person_body.cpp
  cpp/src/sim/person_walk.cpp
  cpp/src/scene/pockets.cpp
  cpp/src/scene/resample.cpp
  cpp/src/scene/scene_extractor.cpp
)
target_include_directories(memnav_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include)
# No fused multiply-adds in the people's walk: where a person stands is then the same to the
# bit with and without FMA units, and the closed loop, which amplifies rounding, with it.
set_source_files_properties(cpp/src/sim/person_walk.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
# The beams' transform pass takes square roots of sums of squares, never negative: without
# errno to set, it vectorises.
set_source_files_properties(cpp/src/mapping/beam_scan.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>")
target_link_libraries(memnav_core PUBLIC Eigen3::Eigen memnav::pcl proxsuite::proxsuite)
# GCC 12 reports false maybe-uninitialized warnings inside its own AVX-512 intrinsics
# when Eigen is built with -march=native; they say nothing about memnav's code.
target_compile_options(memnav_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

if(MEMNAV_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  memnav_find_pybind11()
  pybind11_add_module(_core
    cpp/bindings/module.cpp
    cpp/bindings/bind_settings.cpp
    cpp/bindings/bind_mapping.cpp
    cpp/bindings/bind_scene.cpp
    cpp/bindings/bind_field.cpp
    cpp/bindings/bind_control.cpp
    cpp/bindings/bind_sim.cpp
    cpp/bindings/bind_planning.cpp
    cpp/bindings/bind_perception.cpp
    cpp/bindings/bind_baselines.cpp
    cpp/bindings/bind_estimation.cpp
  )
  target_link_libraries(_core PRIVATE memnav_core)
  install(TARGETS _core LIBRARY DESTINATION memnav)
endif()

if(MEMNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

if(MEMNAV_BUILD_TESTS OR MEMNAV_FUZZ)
  add_subdirectory(cpp/fuzz)
endif()

if(MEMNAV_BUILD_APPS)
  add_subdirectory(cpp/apps)
endif()
