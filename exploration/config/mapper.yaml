# rbpf-explore's mapper profile: the mapper keys exploration runs with, over the mapper's
# defaults (mapper/config/default.yaml, tuned for the real logs). Compiled into the library.
# --mapper-config M.yaml overrides any of these (and any other mapper key), --set mapper.KEY=V
# one key. Measured with scripts/sim-bench.sh (docs/experiments/2026-12-14-simulated-routes.md), against the defaults, on
# the routes of office, corridor-loop, cave and hall-poles; on FR079 they lose the loops (the
# real odometry is biased), hence not the mapper's defaults.

odometryCorrection:
  enabled: false         # the simulator's odometry does not slip, and the laser odometry
                         # mis-tracks the turns in place that exploration makes
proposal:
  modePrior: 1.0         # the mode search weighs the motion prior: a corridor seen lengthwise
                         # is degenerate along it, and the odometry then holds the pose
  xyRange: 0.01          # the sampled box around the mode; the likelihood is flat within a
  thetaRange: 0.005      # few cm, so the box bounds the noise each update adds to a particle
  minBeams: 6            # the open hall of hall-poles: the laser sees a few poles (2-4 beams each);
                         # with 20 every particle fell back there for tens of metres
  outsideMass: true      # ... and a particle that matched them must weigh as much as one that fell
                         # back would: with the box alone it weighed e^4-e^5 less, and resampling
                         # kept the particles that matched worst
  outsideMassMargin: 10.0  # counted only where the floor is within e^10 of the box's integral (a
                         # few beams hit): with e^20 and lsigma 0.01 the hall lost runs
lsigma: 0.01             # a sharp beam likelihood: the mode search climbs it, and a turn's small
                         # heading error shows. The example study against lsigma 0.02 with e^20
                         # (docs/experiments/2026-12-15-lsigma-0.01-with-*): complete >= 0.99 with 0 collisions in
                         # 70 of 70 frontier runs (64), 70 of 70 explore-lite (70), 69 of 70 ig (68)

odometryCalibration:      # the filter learns the odometry's systematic heading drift (the
  enabled: true            # simulator's 0.01 rad/m, which a zero-mean motion model cannot know)
                           # and removes it (docs/experiments/2026-12-17-odometry-*): frontier's ATE
                           # 0.60-0.89x on office, cave, corridor-loop, hall-poles and house; with
                           # it, ig at alpha 300 keeps hall-poles' maps (10 of 10 complete, ATE
                           # 0.137 m; 8 of 10 and 0.349 m without)

# The motion model calibrated to the simulated robot's odometry (sim/config/world_default.yaml,
# `odometry`): rbpf-sim measures its drift on the shipped routes at 0.036 m per metre and 1.2 deg
# (0.021 rad) per metre (odometry_rpe_*_per_m in its summary.json); these are about 1.4x that.
# The mapper's defaults (srr 0.1, str 0.2 rad per metre) are a real robot's, ten times the
# simulator's heading drift: where the scan is degenerate (the open hall of hall-poles, where the
# 8 m laser sees little but poles) the proposal falls back to the motion model, and its spread
# then decides the heading (route ATE 3.0-12.6 m with them, 0.08-0.27 m with these).
# The mapper's defaults for real logs (ogain 1, linearUpdate 0.75) are worse here: ogain 1 lost
# corridor-loop and office runs (docs/experiments/2026-12-15-untempered-*), so exploration keeps
# GMapping's.
ogain: 3.0
linearUpdate: 1.0

srr: 0.05                # translation std per metre of translation
srt: 0.02                # translation std per radian of rotation
str: 0.03                # rotation std [rad] per metre of translation
stt: 0.1                 # rotation std per radian of rotation

drift:                   # the drift covariance's rates for this profile, fitted as the mapper's
  xy: 0.01               # (scripts/fit-drift.sh, leave-one-out across the five routed worlds;
  match: 0.25            # docs/experiments/2026-12-25-drift-covariance.md)
