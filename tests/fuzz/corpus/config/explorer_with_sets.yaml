# rbpf-explore: the exploration loop's keys and their defaults (compiled into the library).
# A --config file overrides any subset; an unknown key is an error; on the command line,
# --set explore.KEY=VALUE sets one of these (--set mapper.KEY=VALUE a mapper key, and
# --set KEY=VALUE a world key).

strategy: frontier       # frontier (Yamauchi 1997: nearest by path length) | explore-lite |
                         # ig-map (expected map information gain, Stachniss et al. 2005) |
                         # ig (map + trajectory gain, with loop-closing and revisiting actions)
maxDistance: 1000.0      # budget: distance driven [m]
maxTime: 3600.0          # budget: simulated time [s]

frontier:
  minSize: 0.5           # clusters shorter than this are ignored [m] (explore_lite's default)
  reachExtra: 0.1        # a goal may be this far beyond the inflation from its frontier [m]
  clusterGap: 0.15       # frontier cells this close (Chebyshev) form one cluster [m]
  minUnknownArea: 0.25   # unknown regions smaller than this are holes, not frontiers [m^2]

safetyMargin: 0.15       # planning inflates the map by the robot radius plus this [m]

planner:                 # OMPL RRT-Connect for the path actually driven (then shortcut)
  maxIterations: 20000   # per attempt; only exact solutions are accepted
  guideTube: 1.0         # OMPL plans first within this distance of the wavefront's shortest grid
                         # path (its way around the obstacles), then anywhere; 0: anywhere [m]
  attempts: 30           # candidates tried in rank order per decision
  setAsideWindow: 1.0    # a failed goal returns when the map this wide around it changes [m]

replan:                  # a clearly better goal preempts the current one when its score beats
  hysteresis: 2.0        # the current goal's by hysteresis + ratio * |current score|
  ratio: 0.5             # (score units: metres of path or of frontier)

progressTimeout: 15.0    # frontier strategy: no progress toward the goal for this long = stuck [s]
retryFailed: 1           # when every remaining frontier was tried, the goals set aside after failures
                         # (no exact path, stuck, blocked, contact) come back for this many more
                         # rounds, whatever the map around them, before the run ends `complete`
viewMargin: 30.0         # at a goal the robot turns in place toward the goal's heading (a frontier
                         # goal faces the unknown) only until that heading is this far inside the
                         # laser's field of view [deg]; a 360-degree laser never turns. Turning
                         # all the way (a large margin) faces the walls beside a corridor, where
                         # the 180-degree scan cannot tell how far along it the robot is: the
                         # drift this causes is measured in docs/experiments/2026-12-14-exploration-*

exploreLite:             # explore_lite's parameters and defaults
  potentialScale: 0.001
  gainScale: 1.0
  progressTimeout: 30.0

ig:                      # information-gain planner (Stachniss, Grisetti, Burgard, RSS 2005)
  alpha: 300.0           # utility = expected gain [bits] - alpha * path length [m]. 50 drove
                         # across the map after larger gains (office seed 1 complete after 610 m
                         # with 50, 369 m with 200); with the profile's odometry calibration 300
                         # keeps hall-poles' maps and reaches 95 % within 1.1x frontier's distance
                         # on every world (docs/experiments/2026-12-17-odometry-calibration-*)
  beams: 61              # simulated beams per scan, evenly picked from the laser's
  pathStep: 1.0          # one simulated scan per this much path [m] (the mapper's linearUpdate)
  turnStep: 0.5          # ... and per this much turn at the goal [rad] (its angularUpdate)
  unknownFreePath: 3.0   # mean distance a simulated beam runs through unknown cells [m]
  particleMass: 0.9      # particles evaluated, heaviest first, until this weight is covered,
  maxParticles: 10       # but at most this many (weights renormalized over them)
  maxCandidates: 64      # actions evaluated per decision, shortest path first
  budget: 0.0            # > 0: past this wall time [s] a decision answers with the best so far
                         # (cheaper tier first); 0: no limit, and runs are reproducible
  trajectorySteps: 200   # ig: filter steps the trajectory entropy is evaluated on (evenly spaced)
  loopMin: 10.0          # ig: a loop-closing place lies at least this far back along the
  loopRatio: 0.5         # trajectory [m], and at most this fraction of that through the map
  maxLoopActions: 8      # ig: loop-closing actions per decision (cheapest first)
  maxRevisitActions: 4   # ig: place-revisiting actions per decision (cheapest first)
  revisitSpacing: 5.0    # ig: candidate places along the trajectory this far apart [m]
--set--
strategy=ig
ig.alpha=200
