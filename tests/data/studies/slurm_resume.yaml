# The live-Slurm resume test (tests/study/slurm_test.sh resume): 8 runs of a few seconds each on
# `house`, long enough to cancel an array task while one of its runs is in progress.
name: slurm-resume
worldsDir: ../../../worlds
worlds: [house]
strategies: [frontier, ig-map]
seeds: [1-4]
maxDistance: 40
set: [mapper.particles=20]
