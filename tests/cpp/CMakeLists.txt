find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(memnav_tests
  test_bresenham.cpp
  test_beam_scan.cpp
  test_occupancy_grid.cpp
  test_grid_dbscan.cpp
  test_marching_squares.cpp
  test_resample.cpp
  test_scene_extractor.cpp
  test_gpdf.cpp
  test_field_set.cpp
  test_control_basics.cpp
  test_command_polygon.cpp
  test_qp_solver.cpp
  test_yield.cpp
  test_lidar.cpp
  test_camera.cpp
  test_distance_transform.cpp
  test_route_planner.cpp
)
target_link_libraries(memnav_tests PRIVATE memnav_core GTest::gtest_main)
gtest_discover_tests(memnav_tests DISCOVERY_TIMEOUT 60)
