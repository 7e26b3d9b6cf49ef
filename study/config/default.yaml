# rbpf-study: the keys of a study file and their defaults (compiled into rbpf-study). A study
# is the matrix worlds x strategies x seeds; every cell is one rbpf-explore run. An unknown key
# is an error, and the whole file is checked (worlds loaded, strategies and overrides applied)
# before any run starts.

name: study              # names the study in the report
worldsDir: ../worlds     # a world given by NAME is WORLDSDIR/NAME/world.yaml (relative to the
                         # study file)
worlds: []               # each item: a world NAME, or a mapping
                         #   {name: NAME, path: FILE.yaml, maxDistance: M, maxTime: T,
                         #    set: [KEY=VALUE, ...]}   (every key but name optional)
strategies: []           # each item: a strategy (frontier | explore-lite | ig-map | ig), or a
                         # variant {label: LABEL, strategy: S, set: [KEY=VALUE, ...]}, e.g.
                         #   {label: ig-a20, strategy: ig, set: [explore.ig.alpha=20]}
seeds: []                # each item: a seed N or a range "A-B" (both ends included)
maxDistance: 600.0       # budget of every run: distance driven [m] (rbpf-explore --max-distance)
maxTime: 3600.0          # ... and simulated time [s] (rbpf-explore --max-time)
set: []                  # rbpf-explore --set overrides for every run: explore.KEY=V (loop),
                         # mapper.KEY=V (mapper), KEY=V (world); world and strategy items'
                         # set lists come after this one
