#!/usr/bin/env bash
# Run the LAMMPS peer of wetgran's dry benchmark workload and print one JSON line.
#
#   run_lammps.sh {granular|hertz_history} NRANKS [skin] [steps]
#
#   granular       -> in.granular.lmp       (pair_style granular, hertz/material + mindlin_rescale/force)
#   hertz_history  -> in.hertz_history.lmp  (pair_style gran/hertz/history)
#   NRANKS         1: plain serial run; >= 2: mpirun -np NRANKS (this LAMMPS has no OPENMP package,
#                  so MPI is the only way to use 2 cores; see README.md)
#   skin           neighbour skin in grain diameters (default 0.1)
#   steps          timed shear steps (default 20000)
#
# Environment (optional):
#   LMP            LAMMPS binary (default: lmp)
#   MPIRUN         MPI launcher (default: mpirun)
#   MPIRUN_FLAGS   extra launcher flags (e.g. "--bind-to none")
#   SEED           seed of the random initial gas (default 12345)
#   COMPRESS       untimed compression steps (default 5000)
#   WARMUP         untimed shear warm-up steps (default 5000)
#   N              number of grains (default 4000, the dry workload's)
#   KEEP_TMP=1     keep the temporary run directory (its path goes to stderr)
#
# Output (stdout, one line):
#   {"style": ..., "ranks": ..., "skin": ..., "steps": ..., "loop_seconds": ...,
#    "particle_steps_per_second": ..., "atoms": ..., "neighbor_builds": ..., "dangerous_builds": ...,
#    "cpu_use_percent": ..., "particle_steps_per_cpu_second": ..., "warmup_steps": ...,
#    "compress_steps": ..., "seed": ..., "load1_before": ..., "load1_after": ...,
#    "other_cpu_cores": ..., "cpus": ..., "lammps_version": ...}
# other_cpu_cores: mean number of cores that processes other than this LAMMPS run kept busy during
# the whole run (compression + warm-up + timed part); near 0 means the timing is uncontended.
# cpu_use_percent: LAMMPS's own "% CPU use" of the timed run (CPU time / wall time per rank).
# particle_steps_per_cpu_second = atoms * steps / (loop_seconds * cpu_use_percent / 100): for one
# rank, a rough contention-corrected figure; meaningless for several ranks (Open MPI busy-waits).
# particle_steps_per_second = atoms * steps / loop_seconds, from the "Loop time of X on P procs for
# S steps with A atoms" line of the timed (last) run.
set -euo pipefail

usage() { echo "usage: $0 {granular|hertz_history} NRANKS [skin] [steps]" >&2; exit 2; }
[[ $# -ge 2 && $# -le 4 ]] || usage

style=$1
ranks=$2
skin=${3:-0.1}
steps=${4:-20000}
ncpu=$(getconf _NPROCESSORS_ONLN 2>/dev/null || nproc --all)  # not nproc: it honours OMP_NUM_THREADS
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

case $style in
  granular) input=$here/in.granular.lmp ;;
  hertz_history) input=$here/in.hertz_history.lmp ;;
  *) usage ;;
esac
[[ $ranks =~ ^[1-9][0-9]*$ ]] || { echo "NRANKS must be a positive integer" >&2; exit 2; }
[[ $skin =~ ^([0-9]+([.][0-9]*)?|[.][0-9]+)([eE][-+]?[0-9]+)?$ ]] || { echo "skin must be a number" >&2; exit 2; }
[[ $steps =~ ^[1-9][0-9]*$ ]] || { echo "steps must be a positive integer" >&2; exit 2; }

LMP=${LMP:-lmp}
MPIRUN=${MPIRUN:-mpirun}
SEED=${SEED:-12345}
COMPRESS=${COMPRESS:-5000}
WARMUP=${WARMUP:-5000}
N=${N:-4000}
[[ $N =~ ^[1-9][0-9]*$ ]] || { echo "N must be a positive integer" >&2; exit 2; }
command -v "$LMP" >/dev/null || { echo "LAMMPS binary '$LMP' not found (apt-get install lammps)" >&2; exit 3; }

help=$("$LMP" -h 2>/dev/null || true)
version=$(printf '%s\n' "$help" | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -n1)

launch=("$LMP")
if (( ranks > 1 )); then
  # MPI build? A stubs build prints "MPI STUBS" instead of an MPI library version.
  if printf '%s\n' "$help" | grep -q '^MPI v' && command -v "$MPIRUN" >/dev/null; then
    flags=()
    [[ $(id -u) -eq 0 ]] && flags+=(--allow-run-as-root)
    (( ranks > ncpu )) && flags+=(--oversubscribe)
    # shellcheck disable=SC2206
    [[ -n ${MPIRUN_FLAGS:-} ]] && flags+=($MPIRUN_FLAGS)
    launch=("$MPIRUN" -np "$ranks" "${flags[@]}" "$LMP")
  elif printf '%s\n' "$help" | sed -n '/^Installed packages:/,/^List of individual/p' | grep -qw OPENMP; then
    # No MPI: threads instead (one MPI-less process, NRANKS OpenMP threads, /omp styles).
    export OMP_NUM_THREADS=$ranks
    launch=("$LMP" -sf omp -pk omp "$ranks")
  else
    echo "cannot run $ranks ranks: $LMP has neither MPI (with $MPIRUN) nor the OPENMP package" >&2
    exit 4
  fi
else
  export OMP_NUM_THREADS=1
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/wetgran_lammps.XXXXXX")
if [[ ${KEEP_TMP:-0} == 1 ]]; then echo "run directory: $tmp" >&2; else trap 'rm -rf "$tmp"' EXIT; fi

# Machine load: the 1-min load average before and after, and the CPU (in cores) that other
# processes used while LAMMPS ran = (busy jiffies of /proc/stat) - (CPU time of LAMMPS), per second.
cpu_jiffies() { awk '/^cpu /{t=0; for (i=2; i<=NF; i++) t+=$i; print t-$5-$6, t}' /proc/stat; }
load_before=$(cut -d' ' -f1 /proc/loadavg)
read -r busy0 total0 < <(cpu_jiffies)
rc=0
TIMEFORMAT='%R %U %S'
{ time (
  cd "$tmp"
  "${launch[@]}" -in "$input" -log log.lammps -screen none -nocite \
    -var skin "$skin" -var steps "$steps" -var seed "$SEED" \
    -var compress "$COMPRESS" -var warmup "$WARMUP" -var N "$N" >"$tmp/stdout" 2>"$tmp/stderr"
) ; } 2>"$tmp/time" || rc=$?
read -r busy1 total1 < <(cpu_jiffies)
load_after=$(cut -d' ' -f1 /proc/loadavg)
if (( rc != 0 )); then
  echo "LAMMPS failed (${launch[*]}); tail of its log:" >&2
  tail -n 20 "$tmp/log.lammps" "$tmp/stderr" >&2 2>/dev/null || true
  exit 5
fi
read -r wall user sys <"$tmp/time"
other=$(awk -v b0="$busy0" -v b1="$busy1" -v t0="$total0" -v t1="$total1" -v n="$ncpu" \
            -v w="$wall" -v u="$user" -v s="$sys" \
            'BEGIN { busy = (t1 > t0) ? (b1 - b0) / (t1 - t0) * n : 0; o = busy - (u + s) / w;
                     printf "%.2f", (o < 0 ? 0 : o) }')

# The timed run is the last "Loop time" of the log; its neighbour statistics follow it.
read -r loop procs nsteps natoms < <(awk '/^Loop time of /{l=$4; p=$6; s=$9; a=$12} END{print l, p, s, a}' "$tmp/log.lammps")
read -r builds dangerous cpuuse < <(awk '/^Loop time of /{b=""; d=""; c=""} /^Neighbor list builds =/{b=$5} /^Dangerous builds =/{d=$4} /% CPU use with/{c=$1; sub(/%/, "", c)} END{print (b==""?"null":b), (d==""?"null":d), (c==""?"null":c)}' "$tmp/log.lammps")
if [[ -z ${loop:-} || $nsteps != "$steps" || $procs != "$ranks" ]]; then
  echo "could not find 'Loop time ... on $ranks procs for $steps steps' in the log" >&2
  exit 6
fi

awk -v style="$style" -v ranks="$ranks" -v skin="$skin" -v steps="$steps" -v loop="$loop" \
    -v atoms="$natoms" -v builds="$builds" -v dangerous="$dangerous" -v cpuuse="$cpuuse" -v warmup="$WARMUP" \
    -v compress="$COMPRESS" -v seed="$SEED" -v l0="$load_before" -v l1="$load_after" \
    -v version="$version" -v other="$other" -v cpus="$ncpu" 'BEGIN {
  printf "{\"style\": \"%s\", \"ranks\": %d, \"skin\": %.6g, \"steps\": %d, \"loop_seconds\": %s, ", style, ranks, skin, steps, loop
  printf "\"particle_steps_per_second\": %.4g, \"atoms\": %d, \"neighbor_builds\": %s, ", atoms * steps / loop, atoms, builds
  printf "\"dangerous_builds\": %s, \"cpu_use_percent\": %s, ", dangerous, cpuuse
  if (cpuuse != "null" && cpuuse > 0) printf "\"particle_steps_per_cpu_second\": %.4g, ", atoms * steps / (loop * cpuuse / 100)
  printf "\"warmup_steps\": %d, \"compress_steps\": %d, \"seed\": %d, ", warmup, compress, seed
  printf "\"load1_before\": %s, \"load1_after\": %s, \"other_cpu_cores\": %s, \"cpus\": %d, ", l0, l1, other, cpus
  printf "\"lammps_version\": \"%s\"}\n", version
}'
