# The study the live-Slurm test submits (tests/study/slurm_test.sh), and a first study to try on
# a cluster: 8 short runs on `tiny`, the frontier baseline and the information-gain planner, four
# seeds, 10 particles (seconds each). Keys: study/config/default.yaml.
name: slurm-smoke
worlds: [tiny]
strategies: [frontier, ig-map]
seeds: [1-4]
maxDistance: 200
set: [mapper.particles=10]
