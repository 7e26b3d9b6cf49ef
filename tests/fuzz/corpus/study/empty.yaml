name: bad
worldsDir: ../../../worlds
worlds: [tiny]
strategies: [frontier]
seeds: []
