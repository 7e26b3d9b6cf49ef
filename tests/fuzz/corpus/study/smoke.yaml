# The smoke study CI runs (a minute or two on 2 cores): two small worlds, the frontier baseline
# and the information-gain planner, two seeds, 10 particles. Keys: study/config/default.yaml.
name: smoke
worlds: [tiny, unreachable]
strategies: [frontier, ig-map]
seeds: [1-2]
maxDistance: 200
set: [mapper.particles=10]
