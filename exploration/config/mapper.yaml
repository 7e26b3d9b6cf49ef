# rbpf-explore's mapper profile: the mapper keys exploration runs with, over the mapper's
# defaults (mapper/config/default.yaml, tuned for the real logs). Compiled into the library.
# --mapper-config M.yaml overrides any of these (and any other mapper key), --set mapper.KEY=V
# one key. Measured with scripts/sim-bench.sh (README, "Simulator"): on the office
# and corridor-loop routes these settings cut rbpf-slam's ATE 1.3-6.5x against the defaults;
# on FR079 they lose the loops (the real odometry is biased), hence not the mapper's defaults.

odometryCorrection:
  enabled: false         # the simulator's odometry does not slip, and the laser odometry
                         # mis-tracks the turns in place that exploration makes
proposal:
  modePrior: 1.0         # the mode search weighs the motion prior: a corridor seen lengthwise
                         # is degenerate along it, and the odometry then holds the pose
  xyRange: 0.01          # the sampled box around the mode; the likelihood is flat within a
  thetaRange: 0.005      # few cm, so the box bounds the noise each update adds to a particle
lsigma: 0.02             # a sharper beam likelihood: the mode search climbs it
unknownScore: 0.5        # endpoints in never-observed cells are half a hit, so that the search
                         # is not drawn back into the mapped area (the lag along corridors)
