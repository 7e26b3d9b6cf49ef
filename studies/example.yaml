# The example study: every shipped world x the four strategies x 10 seeds, default noise and
# parameters (30 particles), 600 m per run (office: 1000 m, as scripts/explore.sh gives it; the
# information-gain strategies and explore-lite need 650-900 m there). `scripts/study.sh` runs it
# and draws the report in docs/study/. Keys: study/config/default.yaml.
name: example
worlds: [tiny, house, unreachable, corridor-loop, cave, {name: office, maxDistance: 1000}, hall-poles]
strategies: [ig, ig-map, frontier, explore-lite]
seeds: [1-10]
maxDistance: 600
