find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(memnav_tests
  test_bresenham.cpp
  test_pose_ekf.cpp
  test_beam_scan.cpp
  test_occupancy_grid.cpp
  test_grid_dbscan.cpp
  test_marching_squares.cpp
  test_resample.cpp
  test_pockets.cpp
  test_scene_extractor.cpp
  test_gpdf.cpp
  test_safety_gp.cpp
  test_ce_cbf.cpp
  test_field_set.cpp
  test_control_basics.cpp
  test_guidance.cpp
  test_command_polygon.cpp
  test_qp_solver.cpp
  test_yield.cpp
  test_people_preview.cpp
  test_lidar.cpp
  test_deskew.cpp
  test_person_body.cpp
  test_person_walk.cpp
  test_camera.cpp
  test_distance_transform.cpp
  test_route_planner.cpp
  test_shape_fit.cpp
  test_hungarian.cpp
  test_lidar_detector.cpp
  test_cross_validation.cpp
  test_people_tracker.cpp
  test_settings.cpp
  test_dwa.cpp
)
# PCL's Euclidean clustering is the reference the LiDAR branch's clustering is tested against.
find_package(PCL 1.12 REQUIRED COMPONENTS common kdtree search segmentation)
target_link_libraries(memnav_tests PRIVATE memnav_core GTest::gtest_main ${PCL_LIBRARIES})
target_include_directories(memnav_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
gtest_discover_tests(memnav_tests DISCOVERY_TIMEOUT 60)
