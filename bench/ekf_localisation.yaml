# The navigator on the pose EKF's estimate, fed by the simulated LIO (drift, noise, 1-3 s
# dropouts, 0.5 m relocalisation jumps) and slipping skid-steer wheel odometry, instead of
# the true pose (memnav.sim.localisation; docs/sim.md).
sim:
  localisation: ekf
