# A robot as tall as its sensors: the body reaches the camera mount (1 m), the grid's band
# reaches the body's top, and the grid clears a cell only where its rays proved that whole
# band free (the column rule, grid.z_slabs). The default robot is 0.5 m tall and drives
# under the warehouse's shelf bodies (0.735 m up); this one must keep to the 0.91-0.94 m
# aisles, which it can only on barriers built on the clearance (the GPDF reads the middle
# of such an aisle as 0.17 m from its walls), and it needs LiDAR rings that look up to
# +45 degrees to see a shelf body it starts beside. Near the sensor the column rule proves
# nothing free, so the vacate reset also takes the rim of a person's disc.
# memnav bench --config bench/tall_robot.yaml ...
robot:
  height: 1.0
grid:
  z_max: 1.0
  z_slabs: 4
  vacate_rim: true
scene:
  fill_pockets: true
control:
  barrier_distance: clearance
sim:
  lidar_elevation_max: 0.7854
