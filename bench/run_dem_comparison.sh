#!/usr/bin/env bash
# Runs `vibrobed bench dem` and the LAMMPS reference (bench/lammps/in.chapter3, Debian package
# `lammps`, 2 MPI processes) on the same chapter-3 bed; prints particle-steps/s of both.
# Usage: bench/run_dem_comparison.sh [OUTDIR]   (needs a quiet machine: nothing else running)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/bench-dem}
mkdir -p "$out"
"$root/build/app/vibrobed" bench dem --threads 1,2 --csv "$out/vibrobed.csv" | tee "$out/vibrobed.txt"
if ! command -v lmp > /dev/null; then echo "lammps not installed (apt-get install lammps)"; exit 0; fi
cd "$out"
for skin in ${SKINS:-0.25e-3}; do
  mpirun --allow-run-as-root -np 2 lmp -in "$root/bench/lammps/in.chapter3" -var skin "$skin" -log "lammps_$skin.log" > /dev/null
  # the two timed runs: "Loop time of T on 2 procs for 20000 steps with 20000 atoms"
  awk -v skin="$skin" '/^Loop time/ { n++; t[n] = $4 } END {
    printf "lammps skin %s: static %.4g particle-steps/s, vibrated %.4g particle-steps/s\n",
      skin, 20000 * 20000 / t[2], 20000 * 20000 / t[4] }' "lammps_$skin.log" | tee -a lammps.txt
done
