#!/usr/bin/env bash
# Fits the drift covariance's rates (mapper/drift.h: drift.xy, drift.theta, drift.match) against
# simulator truth on the scripted routes, leave-one-out across worlds and seeds: for every world,
# the rates that fit the other worlds best on the fitting seeds (1-5) are scored on that world's
# scoring seeds (6-10), which no fit has seen. The loss of a set of rates on a world is
#   (ln(median NEES / 2.366))² + ((truth in 95 % − 0.95) / 0.15)²
# (2.366 is χ²₃'s median; medians over the seeds of each run's figures), summed over the
# training worlds. The rates fitted on all worlds (fitting seeds) are the defaults
# (mapper/config/default.yaml for the mapper's defaults, exploration/config/mapper.yaml for the
# exploration profile).
#   scripts/fit-drift.sh
#   WORLDS="office cave" PROFILES=exploration FIT_SEEDS="1 2" SCORE_SEEDS="3" scripts/fit-drift.sh
# Prints, per profile, the held-out scores of the leave-one-out fits and the all-world fit.
source "$(dirname "$0")/common.sh"
ensure_build rbpf-sim rbpf-slam
fit_seeds=${FIT_SEEDS:-"1 2 3 4 5"}
score_seeds=${SCORE_SEEDS:-"6 7 8 9 10"}
out="${OUT:-$ROOT/out/fit-drift}"
worlds=${WORLDS:-"office corridor-loop hall-poles cave warehouse"}
profiles=${PROFILES:-"defaults exploration"}
mkdir -p "$out"
echo "machine: $(nproc) cores, commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo none)"
for w in $worlds; do
  for seed in $fit_seeds $score_seeds; do
    d="$out/sim/$w-$seed"
    [ -f "$d/truth.txt" ] || "$BUILD_DIR/apps/rbpf-sim" --world "$ROOT/worlds/$w/world.yaml" \
      --route "$ROOT/worlds/$w/route.yaml" --seed "$seed" --out "$d" > /dev/null
  done
done
python3 - "$BUILD_DIR/apps/rbpf-slam" "$ROOT" "$out" "$worlds" "$profiles" "$fit_seeds" \
  "$score_seeds" <<'PY'
import concurrent.futures, itertools, json, math, os, statistics, subprocess, sys
slam, root, out, worlds, profiles, fit_seeds, score_seeds = sys.argv[1:8]
worlds, profiles = worlds.split(), profiles.split()
fit_seeds, score_seeds = fit_seeds.split(), score_seeds.split()
grid = [dict(xy=a, theta=b, match=c) for a in (0.0, 0.01, 0.02)
        for b in (0.0, 0.002) for c in (0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0)]

def run(profile, w, seed, rates):
    tag = "-".join(f"{k}{v:g}" for k, v in rates.items())
    d = f"{out}/runs/{profile}/{w}-{seed}/{tag}"
    stats = f"{d}/stats.json"
    if not os.path.exists(stats):
        cmd = [slam, "--log", f"{out}/sim/{w}-{seed}/log.clf", "--truth",
               f"{out}/sim/{w}-{seed}/truth.txt", "--seed", seed, "--out", d, "--threads", "1"]
        if profile == "exploration":
            cmd += ["--config", f"{root}/exploration/config/mapper.yaml"]
        for k, v in rates.items():
            cmd += ["--set", f"drift.{k}={v:g}"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for f in ("map.pgm", "map.png", "map.bt", "nees.png"):
            try: os.remove(f"{d}/{f}")
            except FileNotFoundError: pass
    st = json.load(open(stats))
    return st["nees_median"], st["truth_in_95"]

res = {}
def run_all(jobs):
    with concurrent.futures.ThreadPoolExecutor(os.cpu_count() or 2) as ex:
        res.update(zip(jobs, ex.map(lambda j: run(j[0], j[1], j[2], grid[j[3]]), jobs)))
run_all(list(itertools.product(profiles, worlds, fit_seeds, range(len(grid)))))

def figures(profile, w, g, seeds):
    rs = [res[(profile, w, s, g)] for s in seeds]
    return statistics.median(r[0] for r in rs), statistics.median(r[1] for r in rs)

def loss(profile, ws, g):
    total = 0.0
    for w in ws:
        m, c = figures(profile, w, g, fit_seeds)
        total += math.log(max(m, 1e-9) / 2.366) ** 2 + ((c - 0.95) / 0.15) ** 2
    return total

def best(profile, ws): return min(range(len(grid)), key=lambda g: loss(profile, ws, g))
# The held-out runs: each world's scoring seeds with its leave-one-out fit and the all-world fit.
run_all(sorted({(p, w, s, g) for p in profiles for w in worlds for s in score_seeds
                for g in (best(p, [x for x in worlds if x != w] or [w]), best(p, worlds))}))

def show(g): return ", ".join(f"drift.{k}={v:g}" for k, v in grid[g].items())
seeds_text = f"fitted on seeds {' '.join(fit_seeds)}, scored on seeds {' '.join(score_seeds)}"
for profile in profiles:
    print(f"\n### {profile}: {seeds_text}\n")
    print("| held-out world | rates fitted on the other worlds | NEES median | truth in 95 % |")
    print("|---|---|---|---|")
    for w in worlds:
        g = best(profile, [x for x in worlds if x != w] or [w])
        m, c = figures(profile, w, g, score_seeds)
        print(f"| {w} | {show(g)} | {m:.3g} | {c:.3f} |")
    g = best(profile, worlds)
    print(f"\nfitted on all worlds: {show(g)}\n")
    print("| world | NEES median (scoring seeds) | truth in 95 % |\n|---|---|---|")
    for w in worlds:
        m, c = figures(profile, w, g, score_seeds)
        print(f"| {w} | {m:.3g} | {c:.3f} |")
PY
