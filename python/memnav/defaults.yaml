# memnav defaults. Units: metres, seconds, radians; log-odds for the grid values.
# `python -c "import memnav.config as c; print(c.describe())"` prints every key with its range.
robot:
  radius: 0.25         # m, disc covering the footprint
  v_min: -1.0              # m/s, most negative (reverse) speed
  v_max: 1.0               # m/s, top forward speed
  omega_max: 2.0           # rad/s, turn-rate bound
  accel_max: 1.0           # m/s^2, bound on dv/dt
  alpha_max: 3.0           # rad/s^2, bound on domega/dt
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
  z_max: 0.7           # m, world frame: the robot's height and a margin; it passes under what is higher
  min_range: 0.2       # m, nearer planar returns are the robot itself
  max_range: 10.0      # m, farther returns only clear
  min_scan_points: 30  # a scan with fewer returns (any height, beyond min_range) is a blinded sensor: it clears nothing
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
control:
  dt: 0.05                 # s, control period
  use_modulation: true     # false: no guidance row (the paper's Adaptive CBF ablation)
  use_stages: true         # false: always the normal stage, no temporary targets
  barrier: heading_augmented # barrier form
  lookahead: 0.2           # m, a
  heading_weight: 0.05     # m, w of the heading_augmented form
  sensing_range: 3.0       # m, fields farther than this give no CBF row
  weight_v: 1.0            # 1/(m/s)^2, QP weight on (v - v_nom)^2
  weight_omega: 0.05       # 1/(rad/s)^2, QP weight on (omega - omega_nom)^2
  slack_penalty: 10000.0   # 1/(m/s)^2, QP cost of guidance- and yield-row slack
  k_v: 1.0                 # 1/s, nominal speed per metre to the goal
  k_omega: 2.0             # 1/s, nominal turn rate per radian of heading error
  v_nominal: 1.0           # m/s, top nominal speed
guidance:
  steps: 40                # N: rollout steps per candidate direction
  activation_range: 3.0    # m, h^phi is only taken from clusters this close
  clearance: 0.35          # m, a cluster obstructs the straight path when it passes this close
  nu_phi: 0.3              # m/s, minimum speed along phi in the guidance row
  hysteresis: 0.15         # relative cost bonus of last cycle's direction
  projection_steps: 8      # Newton steps onto the zero isoline (narrow stage)
stages:
  r_close: 1.5             # m, dynamic stage: a person closer than this ...
  v_close: 0.2             # m/s, ... and approaching faster than this
  rect_length: 3.0         # m, L of the inter-cluster rectangle
  rect_width: 1.6          # m, W of the inter-cluster rectangle
  r_narrow: 1.3            # m, narrow stage: clusters closer than this inside the rectangle
  bins: 36                 # N_bin: bearing bins of the confinement test
  d_confined: 4.0          # m, a bin is blocked by a point nearer than this
  confined_fraction: 0.9   # confined when this share of the bins is blocked
  opening_jump: 1.0        # m, a d_bin change this large between neighbours marks an opening
  opening_depth: 0.8       # m, the temporary target lies this far out through the opening
  goal_near: 2.5           # m, a confined goal switches to the narrow stage within this
  temporary_reached: 0.5   # m, the temporary target is dropped this close to it
  opening_clearance: 0.25   # m, the straight way to a temporary target keeps this far from the environment
  normal_gain: 1.0         # 1/s, class-K gain, normal stage
  narrow_gain: 2.0         # 1/s, class-K gain, narrow stage
  dynamic_gain: 0.6        # 1/s, class-K gain, dynamic stage
  normal_margin: 0.05      # m, delta, normal stage
  narrow_margin: 0.0       # m, delta, narrow stage
  dynamic_margin: 0.2      # m, delta, dynamic stage
yielding:
  enabled: true            # false: only the paper's CBF rows against people
  horizon: 3.0             # s, T: closest approaches within this time ahead are yielded to
  min_speed: 0.2           # m/s, obstacles slower than this are not predicted
  activation: 0.5          # m, a row is added when the soft barrier is below this
  gain: 1.0                # 1/s, class-K gain of the soft barrier
  margin: 0.2              # m, delta of the soft barrier
  samples: 8               # tau samples before the golden-section refinement
route:
  enabled: true            # false: steer straight to the goal, the paper's local guidance only
  replan_period: 0.5       # s, the route is replanned at scans at least this far apart
  resolution: 0.1          # m, planning cell side
  tolerance: 0.1           # m, cells with clearance >= robot.radius - this are free
  comfort: 0.5             # m, clearance beyond the free threshold that still costs extra
  comfort_weight: 1.0      # extra cost per metre where the route hugs a wall
  tight_cost: 50.0         # cost per metre below the free threshold
  unknown_cost: 1.0        # cost per metre through never-observed cells (1 = optimistic)
  margin: 3.0              # m, the search raster extends this far around the explored area
  lookahead: 3.0           # m, the waypoint is at most this far along the route
  person_clearance: 0.2    # m, occupied cells this far beyond a track's radius are not walls
  probe_radius: 1.5        # m, never-observed cells this close to where the robot has been count as wall

perception:
  mode: "fusion"           # fusion | lidar | external (tracks from Navigator.update_tracks)
  image_timeout: 0.3       # s, masks older than this at a scan are not used (LiDAR-only fallback); a person walks 0.45 m in 0.3 s
  z_min: 0.15              # m, height band bottom above the floor: removes the floor
  z_max: 1.2               # m, height band top: removes structure above the robot
  max_range: 12.0          # m, points farther from the sensor are not searched for people
  cell: 0.05               # m, floor binning of the band points before clustering
  cluster_tolerance: 0.2   # m, Euclidean clustering distance
  min_cluster_cells: 3     # smaller groups are noise
  radius_min: 0.1          # m, smallest circle that can be a person
  radius_max: 0.6          # m, largest circle that can be a person
  circle_rms_max: 0.04     # m, a person's circle fits its points at least this well
  line_ratio: 2.0          # and a line fits them at least this many times worse
  line_rms_max: 0.04       # m, a group fitting a line this well is a wall
  tau: 0.5                 # fraction of a candidate's seen points inside a person mask to keep it
  min_seen_points: 3       # a candidate fewer camera-seen points back is unverified
  keep_unverified: true    # keep candidates no camera sees (false: drop them)
  person_class: 0          # segmenter class id of a person (COCO: 0)
  min_mask_points: 2       # LiDAR points a mask needs inside it to give p_image
  match_distance: 0.6      # m, p_image this close to a kept candidate is that candidate
  merge_distance: 0.6      # m, recovered detections this close are one person (camera seams)
  person_radius: 0.3       # m, radius of a person recovered from a mask
  min_person_width: 0.25   # m, a mask narrower than this at its p_image's depth (and not cut by the image side) recovers no one
  max_person_width: 1.2    # m, nor one wider than this
  measurement_std: 0.1     # m, detection position noise
  accel_std: 2.0           # m/s^2, white-acceleration process noise of the constant-velocity model
  gate: 3.5                # sigma, Mahalanobis association gate
  gate_distance: 1.0       # m, and never farther than this
  max_speed: 2.5           # m/s, fastest person, for a track's second detection
  confirm_hits: 2          # detections before a track is published
  max_coast: 1.0           # s, a track undetected this long, or longer than it had been seen, is dropped
  radius_gain: 0.2         # smoothing of a track's radius per detection
  segmenter_weights: ""    # path of the YOLO segmentation weights (.pt); nothing is downloaded
  segmenter_conf: 0.25     # smallest score of a mask
  segmenter_device: "cpu"  # torch device of the segmenter: cpu, cuda, cuda:0, ...
  segmenter_imgsz: 640     # px, inference size of the segmenter

qp:
  eps_coarse: 0.0001       # first ProxQP solve; its active set is then solved exactly
  eps_abs: 1.0e-09         # second ProxQP solve, when polishing the first fails
  max_iterations: 50       # ProxQP outer iterations
  max_inner_iterations: 30 # ProxQP inner iterations per outer one
  initial_mu_in: 0.0001    # ProxQP's initial inequality penalty
  feasibility_tol: 1.0e-07 # m/s, largest row or bound violation accepted as solved
  active_tol: 1.0e-06      # m/s, a row this close to its bound is reported active
sim:
  lidar_channels: 16       # LiDAR rings
  lidar_elevation_min: -0.2618 # rad, lowest ring
  lidar_elevation_max: 0.2618 # rad, highest ring
  lidar_rays: 1024         # LiDAR bearings per ring over 360 degrees
  lidar_max_range: 30.0    # m, farthest LiDAR return
  lidar_range_noise: 0.01  # m, standard deviation of the LiDAR range
  lidar_height: 0.5        # m, LiDAR mount height above the floor
  sensor_rate: 10.0        # Hz, LiDAR (and track) rate; a divisor of the control rate
  timeout: 120.0           # s, an episode that has not reached the goal by then fails
  goal_tolerance: 0.3      # m, the goal is reached within this distance
  body_height: 0.5         # m, robot body height: static geometry starting below it can be hit
  person_height: 1.7       # m, people are cylinders this tall
  encounter_radius: 3.0    # m, a person this close (true centres) is an encounter
  localisation_noise_xy: 0.0 # m, standard deviation of the position estimate
  localisation_noise_yaw: 0.0 # rad, standard deviation of the heading estimate
  track_noise: 0.0         # m, standard deviation of ground-truth track positions
  track_delay: 0.0         # s, tracks reach the navigator this late
