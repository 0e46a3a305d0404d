# The simulator with ideal sensors and people: each LiDAR scan taken at one instant and
# every ray returning, camera masks that are exact silhouettes through the sim.camera_p_*
# noise, people who turn in no time at a steady pace, and a robot that drives on through
# a wall it touches. Some tables in docs/ were measured with it; their commands say so.
sim:
  lidar_sweep: false
  lidar_dropout_near: 0.0
  lidar_dropout_far: 0.0
  camera_masks: exact
  person_turn_time: 0.0
  person_speed_variation: 0.0
  contact_ends_episode: false
