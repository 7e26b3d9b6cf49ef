# rbpf-explore mapper: every parameter and its default, written once (this file is compiled
# into the library). A user config overrides any subset of these keys; an unknown key is an
# error. Any key can also be set on the command line: --set maxRange=49.9, --set proposal.samples=30.
# Names follow GMapping (Grisetti et al., T-RO 2007) where GMapping has the parameter.

particles: 30            # number of particles N
seed: 1                  # master seed; every particle gets its own stream derived from it
threads: 0               # worker threads over particles (0 = all cores); output never depends on it

# --- Grid ---
delta: 0.05              # cell size [m]
occupancy:               # log-odds update of a cell, given as probabilities (OctoMap's defaults)
  hit: 0.7               # P(occupied | beam ends in the cell)
  miss: 0.4              # P(occupied | beam passes through the cell)
  min: 0.12              # clamping bounds of the cell probability
  max: 0.97

# --- Laser ---
maxRange: 80.0           # a reading >= maxRange is "no return": never a hit (Intel 81.83, FR079 81.91)
maxUrange: 30.0          # usable range: free space is cleared up to it; longer beams are not hits
                         # and are not used for matching
rangeMargin: 1.0         # when the log states the sensor's maximum range (ROBOTLASER1, PARAM
                         # robot_front_laser_max), beams in its outer rangeMargin are mapped but
                         # not matched: the map ends there, and matching them drags the pose
                         # back toward the mapped area [m]
beamAngles: carmen       # carmen: beam i at -90deg + i*step;  symmetric: GMapping's layout about 0
laserOffset: auto        # laser x offset in the robot frame [m]; auto = PARAM robot_frontlaser_offset

# --- Scan matcher (likelihood field, see mapper/src/scan_matcher.cpp) ---
sigma: 0.05              # search score per beam: exp(-d^2 / sigma), d = distance to nearest hit [m]
kernelSize: 1            # cells searched around an endpoint; the field reaches kernelSize+1 cells
lstep: 0.05              # initial linear step of the hill climbing [m]
astep: 0.05              # initial angular step of the hill climbing [rad]
iterations: 5            # step halvings of the hill climbing
lsigma: 0.075            # beam log-likelihood: -d^2 / lsigma; -0.5 when no hit within the kernel
ogain: 1.0               # observation log-likelihood is divided by ogain, in the proposal and in
                         # the weights alike. 1 = the paper's p(z|m,x). GMapping's 3 flattens the
                         # weights: FR079 then loses its first loop on 8 of 20 seeds (0.68-0.89 m),
                         # and on none with 1 (docs/experiments/2026-12-15-*)
lskip: 0                 # use every (lskip+1)-th beam
minimumScore: 0.0        # a match scoring below this falls back to the motion model
unknownScore: 0.0        # score of an endpoint in a never-observed cell, as a fraction of a hit's
                         # (its likelihood moves from the no-hit value toward a hit's alike);
                         # 0 = GMapping

# --- Motion model (odometry; see mapper/src/motion_model.cpp for the exact formulas) ---
srr: 0.1                 # translation std per metre of translation
srt: 0.1                 # translation std per radian of rotation
str: 0.2                 # rotation std [rad] per metre of translation
stt: 0.2                 # rotation std per radian of rotation

# --- Improved proposal (Grisetti et al. 2007, eq. 16-18) ---
proposal:
  samples: 27            # K poses evaluated around the scan-match mode (mode + K-1 Halton points)
  xyRange: 0.03          # half-width of the sampled box in x and y [m]
  thetaRange: 0.02       # half-width in theta [rad]
  minBeams: 20           # fewer valid beams at the mode than this: fall back to the motion model
  startSpread: 0.3       # each particle's search starts from a draw of the motion model with its
                         # std scaled by this (0: all start at the prediction)
  modePrior: 0.0         # the mode search climbs log-likelihood / ogain + modePrior x log motion
                         # prior; 0 = GMapping's search on the scan score alone
  outsideMass: false     # the weight factor eta also counts the motion prior's mass outside the
                         # sampled box (estimated from `samples` draws of the prior) when the
                         # likelihood's floor (every beam "no hit") makes it count, i.e. when few
                         # beams hit: then a particle that matched is weighed on the same scale as
                         # one that fell back. Off: eta is the box's integral alone (the paper's);
                         # with the real logs' biased odometry the prior's draws mislead (with
                         # ogain 3, Intel scored 0.046-0.051 m instead of 0.045-0.047 m on
                         # seeds 1-5)
  outsideMassMargin: 20.0  # ... "makes it count": the floor is within e^outsideMassMargin of the
                         # box's integral

# --- Laser-corrected odometry (Haehnel, Burgard, Fox, Thrun, IROS 2003) ---
odometryCorrection:      # every incoming scan is matched once against a local map of the recent
                         # scans (MAP: likelihood x motion prior of that scan's step); each
                         # particle's scan-match search starts from this laser-odometry prediction,
                         # which keeps wheel slip between processed scans within the matcher's
                         # basin. The proposal's motion prior stays the raw-odometry model, and
                         # trajectory.txt still chains the raw odometry between processed scans.
  enabled: true
  window: 50             # scans per local map (two alternate, so matching sees the last 50-100)
  beamStride: 1          # match every beamStride-th usable beam
  iterations: 5          # step halvings of its hill climbing (as `iterations` for the particles)
  surfaceGap: 0.0        # > 0: the local maps also get the surface between neighbouring beams
                         # whose endpoints are closer than surfaceGap x range (0.25 removes most
                         # of the lag in long corridors seen lengthwise by a short-range laser;
                         # docs/experiments/2026-12-14-simulated-routes.md). 0: hits only
  minSigmaXy: 0.05       # floors of the motion prior's std for one scan's step [m] ...
  minSigmaTheta: 0.05    # ... and [rad]: real odometry slips far beyond the motion model

# --- Online odometry calibration (Roy, Thrun, ICRA 1999; mapper/odometry_calibration.h) ---
odometryCalibration:     # a systematic heading drift [rad/m] and translation scale of the odometry,
                         # estimated by weighted least squares from the filter's corrections (the
                         # weighted mean of the particles' proposal means against the odometry)
                         # and removed from each odometry increment before the motion model
  enabled: false
  window: 100.0          # the estimate forgets over this much travel [m] (exp(-d / window))
  prior: 10.0            # ... and starts from "no error", weighted as this much travel [m]
  scale: false           # also remove the translation scale error. Off: along a corridor seen
                         # lengthwise the matcher lags the robot and the estimate takes the lag for
                         # odometry error (corridor-loop replays: median ATE 0.131 m
                         # with it, 0.076 m without, 0.088 m with no calibration)

# --- Drift covariance beside the particle cloud (mapper/drift.h) ---
drift:                   # the pose uncertainty the filter reports (NEES, trajectory entropy, the
                         # planner) is the cloud's covariance plus this calibrated drift of the
                         # map frame: grown per metre, per radian and per scan match through
                         # unknown terrain, reset where the robot re-enters terrain it mapped
  enabled: true          # (the rates: scripts/fit-drift.sh, leave-one-out across the five routed
                         # worlds, fitted on seeds 1-5 with these settings; held-out scores in
                         # docs/experiments/2026-12-25-drift-covariance.md)
  xy: 0.02               # position drift [m per sqrt(m) driven]
  theta: 0.0             # heading drift [rad per sqrt(m) driven]
  thetaTurn: 0.0         # heading drift [rad per sqrt(rad) turned] (not fitted: 0)
  match: 1.0             # scale of the scan matches' covariance accumulated per update
  reentryRadius: 1.0     # a path pose within this distance [m] ...
  reentryPath: 5.0       # ... and more than this far back along the path [m] is mapped terrain
  keySpacing: 0.25       # path poses are kept every this many metres for that test

# --- Filter schedule ---
linearUpdate: 0.75       # process a scan after this much translation [m]. Between processed scans
                         # trajectory.txt chains the raw odometry (the scoring protocol), so this
                         # bounds how much of its drift every relation carries: 1.0 (GMapping's)
                         # scores Intel 0.041-0.045 m, 0.75 0.038-0.044 m, at 1.13x the time
angularUpdate: 0.5       # ... or this much rotation [rad]
temporalUpdate: -1.0     # ... or this much time [s] (negative: off)
resampleThreshold: 0.5   # resample when Neff < resampleThreshold * particles

# --- Input ---
maxOdometryStep: 5.0     # a laser line whose odometry moved more than this from the previous
                         # line's is malformed (a glitch or a reset); the odometry after it is
                         # re-based to go on from before the jump [m]

# --- Outputs ---
octomapHeight: 2.0       # occupied cells are extruded to this height in map.bt [m]
trajectoryEstimate: mean # the pose trajectory.txt and map.png give a processed scan: mean =
                         # the mean of the best particle's proposal there (eq. 17), the pose it
                         # drew without the draw's noise (Intel 0.043 m instead of 0.045 m at
                         # linearUpdate 1); sample = the drawn pose, its map was built from it
