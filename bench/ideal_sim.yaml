# The simulator with ideal sensors and people: each LiDAR scan taken at one instant and
# every ray returning, camera masks that are exact silhouettes through the sim.camera_p_*
# noise, people who are rigid cylinders and turn in no time at a steady pace (and a
# perception that looks for single arcs), and a robot that drives on through
# a wall it touches. Beside the defaults it shows what the simulator's realism costs a
# method: memnav bench --config bench/ideal_sim.yaml (or memnav run --config ...).
sim:
  lidar_sweep: false
  lidar_dropout_near: 0.0
  lidar_dropout_far: 0.0
  camera_masks: exact
  person_turn_time: 0.0
  person_speed_variation: 0.0
  contact_ends_episode: false
  person_legs: false
perception:
  leg_gap_max: 0.0
