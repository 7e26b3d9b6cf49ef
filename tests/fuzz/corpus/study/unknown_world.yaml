name: bad
worldsDir: ../../../worlds
worlds: [tiny, atlantis]
strategies: [frontier]
seeds: [1]
