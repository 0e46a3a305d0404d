# A robot 0.5 m tall, as memnav's simulator had it before its body reached the sensors: it
# drives under desk tops and under the warehouse's shelf bodies (0.735 m up), the grid keeps
# points up to 0.7 m and clears a cell along each ray's planar trace (the planar rule of a
# 2-D LiDAR, the paper's), the vacate reset takes a person's disc alone, the scene leaves a
# shelf's unseen inside open, memnav's barriers are on the GPDF distance, and the LiDAR's
# rings reach +15 degrees; its scans are taken at one instant and every ray returns. The tables of docs/ marked "the 0.5 m robot" were made with it:
# memnav bench --config bench/short_robot.yaml ...
robot:
  height: 0.5
grid:
  z_max: 0.7
  z_slabs: 1
  vacate_margin: 0.0
scene:
  fill_pockets: false
control:
  barrier_distance: field
sim:
  lidar_elevation_max: 0.2618
  lidar_sweep: false
  lidar_dropout_near: 0.0
  lidar_dropout_far: 0.0
