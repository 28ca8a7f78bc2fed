#!/bin/sh
# Runs the DEM reference problem in LAMMPS (lattice.in) and in mixlab (`mixlab bench dem`)
# one after the other on this machine and prints both throughputs and their ratio.
#
#   bench/lammps/run_side_by_side.sh [MIXLAB_EXE] [N] [STEPS]
#
# MIXLAB_EXE defaults to build/release/apps/mixlab (./mixlab builds it); N = 200, STEPS = 2000.
# Both single-threaded first (the goal: mixlab >= 5x LAMMPS), then mixlab with 2 OpenMP threads
# (goal: >= 1.8x its own 1-thread figure). Needs Debian's `lammps` package (lmp) and python3.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
exe=${1:-$here/../../build/release/apps/mixlab}
n=${2:-200}
steps=${3:-2000}
command -v lmp >/dev/null || { echo "run_side_by_side: lmp not found (apt-get install lammps)" >&2; exit 2; }
[ -x "$exe" ] || { echo "run_side_by_side: $exe is not an executable mixlab" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

OMP_NUM_THREADS=1 lmp -in "$here/lattice.in" -var n "$n" -var steps "$steps" -log none -echo none \
  > "$tmp/lammps.txt" 2>&1
OMP_NUM_THREADS=1 "$exe" bench dem --size "$n" --steps "$steps" --json > "$tmp/mixlab1.json"
OMP_NUM_THREADS=2 "$exe" bench dem --size "$n" --steps "$steps" --json > "$tmp/mixlab2.json"

python3 - "$tmp" "$n" "$steps" <<'PY'
import json, re, sys
tmp, n, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
text = open(f"{tmp}/lammps.txt").read()
m = re.search(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms", text)
if not m:
    sys.exit("run_side_by_side: no 'Loop time' line in the LAMMPS output:\n" + text[-2000:])
lammps_s, atoms = float(m.group(1)), int(m.group(3))
lammps_rate = atoms * steps / lammps_s
# On a shared machine wall time includes time the process waited for a core; LAMMPS reports the
# share it got ("NN.N% CPU use"), mixlab its CPU seconds; the CPU-time ratio is printed as well.
c = re.search(r"([0-9.]+)% CPU use", text)
lammps_cpu = lammps_s * float(c.group(1)) / 100.0 if c else float("nan")
one = json.load(open(f"{tmp}/mixlab1.json"))
two = json.load(open(f"{tmp}/mixlab2.json"))
print(f"problem: {n} x {n} lattice, {atoms} disks, {steps} steps")
print(f"LAMMPS  1 thread : {lammps_s:8.3f} s  {lammps_rate:10.3e} particle-steps/s")
print(f"mixlab  1 thread : {one['wall_s']:8.3f} s  {one['particle_steps_per_s']:10.3e} particle-steps/s")
print(f"mixlab  2 threads: {two['wall_s']:8.3f} s  {two['particle_steps_per_s']:10.3e} particle-steps/s")
print(f"ratio mixlab/LAMMPS (1 thread): {one['particle_steps_per_s'] / lammps_rate:.2f}   (goal >= 5)")
print(f"  by CPU time: LAMMPS {lammps_cpu:.3f} s, mixlab {one['cpu_s']:.3f} s, ratio {lammps_cpu / one['cpu_s']:.2f}")
print(f"speed-up mixlab 2/1 threads   : {two['particle_steps_per_s'] / one['particle_steps_per_s']:.2f}   (goal >= 1.8)")
PY
