name: bad
worldsDir: ../../../worlds
worlds: [tiny]
strategies: [frontier, magic]
seeds: [1]
