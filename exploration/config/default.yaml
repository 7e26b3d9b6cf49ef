# rbpf-explore: the exploration loop's keys and their defaults (compiled into the library).
# A --config file overrides any subset; an unknown key is an error; on the command line,
# --set explore.KEY=VALUE sets one of these (--set mapper.KEY=VALUE a mapper key, and
# --set KEY=VALUE a world key).

strategy: frontier       # frontier (Yamauchi 1997: nearest by path length) | explore-lite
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
  attempts: 30           # candidates tried in rank order per decision
  setAsideWindow: 1.0    # a failed goal returns when the map this wide around it changes [m]

replan:                  # a clearly better goal preempts the current one when its score beats
  hysteresis: 2.0        # the current goal's by hysteresis + ratio * |current score|
  ratio: 0.5             # (score units: metres of path or of frontier)

progressTimeout: 15.0    # frontier strategy: no progress toward the goal for this long = stuck [s]

exploreLite:             # explore_lite's parameters and defaults
  potentialScale: 0.001
  gainScale: 1.0
  progressTimeout: 30.0
