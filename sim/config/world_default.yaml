# rbpf-explore simulated world: every key and its default, written once (compiled into the
# library). A world file (worlds/<name>/world.yaml) overrides any subset; an unknown key is an
# error. Any key can be set on the command line: --set laser.noise=0.02, --set odometry.alpha3=0.
# Units: metres, seconds, radians unless a key says otherwise. Frames: the world frame is the
# frame of the map (map_server's); the odometry frame starts at the start pose.

map: ""                  # REQUIRED: the map_server YAML, relative to this world file
unknown: occupied        # how unknown map cells (-1) count: occupied (walls) or free
occupiedThreshold: 50    # a map cell with occupancy >= this (0..100) is an obstacle
seed: 1                  # default seed of the noise (a tool's --seed overrides it)
start: {x: 0.0, y: 0.0, theta: 0.0}   # start pose in the world (map) frame

robot:                   # a differential-drive disc
  radius: 0.18           # [m]; collisions are checked against the map with it
  maxSpeed: 0.5          # translational velocity limit [m/s]
  maxTurnRate: 1.2       # rotational velocity limit [rad/s]
  maxAccel: 1.0          # translational acceleration limit [m/s^2]
  maxTurnAccel: 3.0      # rotational acceleration limit [rad/s^2]

laser:                   # a 2-D laser at the robot centre (+ offsetX along the heading)
  beams: 181             # beam i at -fov/2 + i*fov/(beams-1), counter-clockwise (fov < 360)
  fov: 180.0             # field of view [deg]; 360 = all around, beams*step = 360
  maxRange: 8.0          # [m]; no return reads exactly maxRange, as real logs encode it
  noise: 0.01            # Gaussian range noise sigma [m]
  dropProbability: 0.0   # probability that a beam reads "no return" anyway (dark or specular
                         # surfaces; the mapper then clears free space through the wall)
  rate: 5.0              # scans per second
  offsetX: 0.0           # laser position ahead of the robot centre [m] (PARAM robot_frontlaser_offset)

odometry:                # odometry motion model (Thrun, Burgard, Fox, Probabilistic Robotics,
                         # table 5.6): per odometry interval the true motion (rot1, trans, rot2)
                         # is corrupted with zero-mean Gaussians of variance
                         #   rot:   alpha1 * rot^2 + alpha2 * trans^2
                         #   trans: alpha3 * trans^2 + alpha4 * (rot1^2 + rot2^2)
  alpha1: 0.05           # rotation noise from rotation
  alpha2: 0.01           # rotation noise from translation [rad^2/m^2]
  alpha3: 0.05           # translation noise from translation
  alpha4: 0.01           # translation noise from rotation [m^2/rad^2]
  rate: 20.0             # odometry intervals per second (a scan also closes one)
  scaleError: 0.01       # systematic: odometry translation = (1 + scaleError) * true (wheel radius)
  headingDrift: 0.01     # systematic: extra heading per metre travelled [rad/m] (wheel base)

follower:                # pure pursuit (Coulter 1992) with turning in place
  lookahead: 0.5         # lookahead distance along the path [m]
  goalTolerance: 0.15    # the path is reached within this distance of its end [m]
  turnInPlace: 0.8       # heading error above which the robot turns in place [rad]
  stuckTime: 15.0        # no progress along the path for this long = stuck [s]
  stuckProgress: 0.1     # progress below this does not count [m]
  blockedLookahead: 0.6  # the path this far ahead must be collision-free, else blocked [m]
  arcCheck: 1.0          # the arc the command would drive for this long must be free, else the
                         # robot turns in place toward the path first (pure pursuit cuts
                         # corners and swings wide in narrow places) [s]; 0 = off
  scanClearance: 0.03    # that arc must also keep the robot this far from what the recent scans
                         # saw (where they are relative to the robot, whatever the pose estimate's
                         # error), else a nearby clear arc is driven, or the robot turns toward
                         # the path, or the path is blocked [m]; without scans (rbpf-sim) unused

landmarks: []            # poles the laser sees as discs: a list of {x, y, radius}

step: 0.01               # integration step [s]
