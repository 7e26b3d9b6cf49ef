name: s
worldsDir: worlds
worlds:
  - {name: tiny, maxDistance: 50, set: [laser.noise=0.02]}
strategies:
  - frontier
  - {label: ig300, strategy: ig, set: [explore.ig.alpha=300]}
seeds: [1, 3-4]
