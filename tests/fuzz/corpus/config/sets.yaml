particles: 5
proposal: {samples: 9}
--set--
seed=3
srr=0.2
maxRange=49.95
