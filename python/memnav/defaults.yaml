# memnav defaults. Units: metres, seconds, radians; log-odds for the grid values.
# `python -c "import memnav.config as c; print(c.describe())"` prints every key with its range.
robot:
  radius: 0.25         # m, disc covering the footprint
grid:
  resolution: 0.05     # m per cell
  l_init: 0.0          # log-odds of a never-observed cell
  l_free: -0.4         # update of a traversed cell
  l_occ: 0.85          # update of a return's cell
  l_min: -2.0          # clamp floor, and the value of a vacated cell
  l_max: 3.5           # clamp ceiling
  l_thr: 0.5           # occupied when above
  num_beams: 720       # beams over 360 degrees
  z_min: 0.1           # m, world frame
  z_max: 1.8           # m, world frame
  min_range: 0.2       # m, nearer planar returns are the robot itself
  max_range: 10.0      # m, farther returns only clear
scene:
  r_proc: 5.0          # m, processing radius around the robot
  eps: null            # m, DBSCAN radius; null = 2 x robot.radius
  min_pts: 3           # cells, DBSCAN core threshold
  r_dyn: 0.5           # m, contour points this close to a track are dynamic
  n_min: 5             # points, smaller sets are dropped
  n_s: 200             # points per resampled set
  jitter_sigma: 0.01   # m
  seed: 0
fields:
  length_scale: 0.2    # m, GPDF kernel length scale L
  noise: 1.0e-06       # GPDF sigma_o^2
  offset: 0.0          # m, added to GPDF distances
  min_separation: 1.0e-09  # m, closer GPDF points are one point
  min_gpdf_extent: 1.0 # m, smaller tracked obstacles are circles
