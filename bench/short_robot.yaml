# The 0.5 m robot of the paper's simulation (a Freight-class base): it drives under the
# warehouse's shelf bodies (0.735 m up) and under desk tops, its grid keeps a planar band to
# 0.7 m, and its LiDAR rings span +-15 degrees (a VLP-16). The defaults are a robot as
# tall as its camera mount, 1 m, with the grid's column rule and a LiDAR that looks up to
# +45 degrees.
# memnav bench --config bench/short_robot.yaml ...
robot:
  height: 0.5
grid:
  z_max: 0.7
  z_slabs: 1
scene:
  fill_pockets: false
sim:
  lidar_elevation_max: 0.2618
