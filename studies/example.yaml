# The example study: every shipped world x the four strategies x 10 seeds, default noise and
# parameters (30 particles), 600 m per run (office: 2500 m and 7200 s; frontier and the
# information-gain strategies end there after 400-650 m, explore-lite had not ended by 1000 m).
# `scripts/study.sh` runs it and draws the report in docs/study/. Keys:
# study/config/default.yaml.
name: example
worlds: [tiny, house, unreachable, corridor-loop, cave, {name: office, maxDistance: 2500, maxTime: 7200}, hall-poles]
strategies: [ig, ig-map, frontier, explore-lite]
seeds: [1-10]
maxDistance: 600
