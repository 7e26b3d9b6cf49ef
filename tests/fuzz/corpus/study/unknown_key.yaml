name: bad
worldsDir: ../../../worlds
worlds: [tiny]
strategies: [frontier]
seed: [1]
