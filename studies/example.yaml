# The example study: every shipped world x the four strategies x 10 seeds, default noise and
# parameters (30 particles), 600 m per run. `scripts/study.sh` runs it and draws the report
# in docs/study/. Keys: study/config/default.yaml.
name: example
worlds: [tiny, house, unreachable, corridor-loop, cave, office, hall-poles]
strategies: [ig, ig-map, frontier, explore-lite]
seeds: [1-10]
maxDistance: 600
