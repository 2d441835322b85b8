#!/usr/bin/env bash
# End-to-end through the program: a run stopped with a checkpoint (--stop-at, and SIGINT) and
# resumed gives the same time series and observer files, bit for bit, as an uninterrupted run with
# the same seed (fixed and automatic transient); every observer file has the columns documented in
# docs/measurements.md; with every [measure] flag off the run still works and writes none of them;
# a bad config is refused before anything is written; an existing output is not overwritten.
set -euo pipefail
wetgran="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/tiny.toml" <<'TOML'
[system]
N = 150
seed = 3
[capillary]
Pstar = 1.0
[shear]
I = 0.3
strain = 0.6
transient = 0.2
[packing]
compression_rate = 0.1
tolerance = 1e-2
[output]
every = 0.02
checkpoint_every = 0.1
profile_every = 0.2
TOML
fail() { echo "FAIL: $*"; exit 1; }

# The files of the observers (all on by default) that a resumed run must reproduce exactly.
observer_files="stress_parts.csv profiles.csv profiles_t.csv coordination_h.csv lifetimes.csv clusters.csv
  distributions/normal_all_by_mean.csv distributions/normal_contact_by_mean.csv
  distributions/normal_distant_by_mean.csv distributions/normal_all_by_F0.csv
  distributions/normal_contact_by_F0.csv distributions/normal_distant_by_F0.csv
  distributions/normal_elastic_by_mean.csv"
same_outputs() {  # same_outputs DIR_A DIR_B WHAT
  cmp "$1/timeseries.csv" "$2/timeseries.csv" || fail "$3: time series differs"
  for f in $observer_files; do
    [ -f "$1/$f" ] || fail "$3: $f missing"
    cmp "$1/$f" "$2/$f" || fail "$3: $f differs"
  done
}

"$wetgran" run "$work/tiny.toml" --out "$work/straight" > /dev/null
"$wetgran" run "$work/tiny.toml" --out "$work/split" --stop-at 0.25 > /dev/null 2>&1
[ -f "$work/split/summary.json" ] && fail "a stopped run must not write its summary"
"$wetgran" run --resume "$work/split" > /dev/null
same_outputs "$work/straight" "$work/split" "stop-at/resume"
echo "stop-at/resume: time series and $(wc -w <<< "$observer_files") observer files identical ($(wc -l < "$work/straight/timeseries.csv") lines)"

# A resume compares the config by value: a reworded comment in config.toml (a newer version's key
# docs) is no reason to refuse it; a changed value is.
"$wetgran" run "$work/tiny.toml" --out "$work/cfg" --stop-at 0.25 > /dev/null 2>&1
sed -i 's/#.*$/# reworded/' "$work/cfg/config.toml"
cp -r "$work/cfg" "$work/cfg2"
"$wetgran" run --resume "$work/cfg" > /dev/null 2>&1 || fail "a reworded comment in config.toml refused the resume"
same_outputs "$work/straight" "$work/cfg" "resume after reworded comments"
sed -i 's/^mu = [0-9.]*/mu = 0.4/' "$work/cfg2/config.toml"
grep -q "^mu = 0.4" "$work/cfg2/config.toml" || fail "test setup: material.mu not found in config.toml"
set +e; msg=$("$wetgran" run --resume "$work/cfg2" 2>&1); code=$?; set -e
{ [ "$code" -eq 1 ] && grep -q "differs" <<< "$msg"; } || fail "a changed value must refuse the resume: exit $code: $msg"

# Two threads: every output the same bits as on one thread (each grain's force and every sum of
# the step are added in an order that does not depend on the threads, docs/architecture.md), and
# a run stopped on 2 threads resumes on 1, and one stopped on 1 resumes on 2, bit for bit.
"$wetgran" run "$work/tiny.toml" --out "$work/t2" --threads 2 > /dev/null
same_outputs "$work/straight" "$work/t2" "2 threads against 1"
"$wetgran" run "$work/tiny.toml" --out "$work/t2split" --threads 2 --stop-at 0.25 > /dev/null 2>&1
"$wetgran" run --resume "$work/t2split" --threads 1 > /dev/null
same_outputs "$work/straight" "$work/t2split" "stopped on 2 threads, resumed on 1"
"$wetgran" run "$work/tiny.toml" --out "$work/t1split" --threads 1 --stop-at 0.25 > /dev/null 2>&1
"$wetgran" run --resume "$work/t1split" --threads 2 > /dev/null
same_outputs "$work/straight" "$work/t1split" "stopped on 1 thread, resumed on 2"
echo "2 threads: the 1-thread outputs bit for bit, and resumes across thread counts"

# The automatic transient keeps per-block accumulators until the end: resume through them too.
"$wetgran" run "$work/tiny.toml" --set shear.transient=auto --out "$work/auto" > /dev/null
"$wetgran" run "$work/tiny.toml" --set shear.transient=auto --out "$work/auto_split" --stop-at 0.13 > /dev/null 2>&1
"$wetgran" run --resume "$work/auto_split" > /dev/null
same_outputs "$work/auto" "$work/auto_split" "auto transient, stop-at/resume"
echo "auto transient stop-at/resume: identical"

# Every file has the documented columns (docs/measurements.md).
header() { head -n 1 "$work/straight/$1"; }
expect_header() {  # expect_header FILE COLUMNS
  [ "$(header "$1")" = "$2" ] || fail "$1 columns: got '$(header "$1")', documented '$2'"
}
expect_header profiles.csv "slice,x2_over_L2,x2,v,v_error,v_affine,phi,phi_error"
expect_header profiles_t.csv "strain,slice,x2,v,phi"
expect_header coordination_h.csv "h,z,z_error,blocks"
expect_header lifetimes.csv "lower,upper,contact_count,contact_weight,contact_pdf,bridge_count,bridge_weight,bridge_pdf"
expect_header clusters.csv "tau_cl,S_m,S_m_error,blocks,percolating"
for f in "$work"/straight/distributions/*.csv; do
  expect_header "distributions/$(basename "$f")" "lower,upper,count,pdf"
done
parts=""
for part in total kin contact distant cap Ne Nv T; do
  for c in xx yy zz xy xz yz; do parts="$parts,sigma_${c}_$part"; done
done
expect_header stress_parts.csv "strain,time$parts"
[ "$(wc -l < "$work/straight/stress_parts.csv")" -eq "$(wc -l < "$work/straight/timeseries.csv")" ] ||
  fail "stress_parts.csv must have the rows of timeseries.csv"
[ "$(wc -l < "$work/straight/coordination_h.csv")" -eq 42 ] || fail "coordination_h.csv: 41 gaps expected"
[ "$(wc -l < "$work/straight/profiles.csv")" -eq 101 ] || fail "profiles.csv: 100 slices expected"
[ "$(wc -l < "$work/straight/profiles_t.csv")" -eq 401 ] || fail "profiles_t.csv: 4 instants x 100 slices expected"
for c in F_N_mean F_N_h_d_mean p_check_error beta sigma_xy_cap F_c_xx F_c_yz F_d_xx F_d_yz z_D0 z_d_ratio Delta; do
  tr ',' '\n' <<< "$(header timeseries.csv)" | grep -qx "$c" || fail "timeseries.csv has no column $c"
done
for k in observer_seconds observer_seconds_by contact_lifetime bridge_lifetime profiles distributions clusters coordination_h lifetimes; do
  grep -q "\"$k\"" "$work/straight/summary.json" || fail "summary.json has no $k"
done
echo "observer files: documented columns"

# Every [measure] flag off: the run works, the time series keeps its base columns, no observer file.
off=""
for m in stress_parts coordination profiles distributions lifetimes clusters fabric; do off="$off --set measure.$m=false"; done
# shellcheck disable=SC2086
"$wetgran" run "$work/tiny.toml" $off --set shear.strain=0.3 --out "$work/off" > /dev/null
for f in $observer_files; do [ -e "$work/off/$f" ] && fail "measure flags off: $f written"; done
for c in beta F_c_xx z_D0 Delta; do
  tr ',' '\n' <<< "$(head -n 1 "$work/off/timeseries.csv")" | grep -qx "$c" && fail "measure flags off: column $c present"
done
grep -q '"observer_seconds"' "$work/off/summary.json" || fail "measure flags off: no observer_seconds"
echo "measure flags off: base time series only"

# SIGINT: the run writes a checkpoint and exits 130; resuming finishes it identically.
"$wetgran" run "$work/tiny.toml" --out "$work/int" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do
  [ -f "$work/int/timeseries.csv" ] && [ "$(wc -l < "$work/int/timeseries.csv")" -gt 8 ] && break
  sleep 0.05
done
kill -INT "$pid" 2>/dev/null || true
set +e; wait "$pid"; code=$?; set -e
if [ "$code" -eq 130 ]; then
  "$wetgran" run --resume "$work/int" > /dev/null
  same_outputs "$work/straight" "$work/int" "SIGINT/resume"
  echo "SIGINT/resume: time series and observer files identical"
elif [ "$code" -ne 0 ]; then
  fail "interrupted run exited with $code"
fi

# In a pipe a run is quiet: one summary line on stdout, nothing on stderr.
"$wetgran" run "$work/tiny.toml" --out "$work/quiet" > "$work/quiet.out" 2> "$work/quiet.err"
[ "$(wc -l < "$work/quiet.out")" -eq 1 ] || fail "a piped run printed $(wc -l < "$work/quiet.out") lines"
[ -s "$work/quiet.err" ] && fail "a piped run wrote to stderr: $(head -c 300 "$work/quiet.err")"
grep -q "^wetgran: .*mu = " "$work/quiet.out" || fail "summary line: $(cat "$work/quiet.out")"

# A time step far too large blows up: exit 3, the message names the step, the grain and the
# likely cause, and the last good checkpoint stays.
set +e; msg=$("$wetgran" run "$work/tiny.toml" --set time_step.dt=0.05 --out "$work/blowup" 2>&1); code=$?; set -e
[ "$code" -eq 3 ] || fail "blow-up: exit $code"
grep -q "step [0-9]" <<< "$msg" && grep -q "grain [0-9]" <<< "$msg" && grep -q "time step" <<< "$msg" \
  || fail "blow-up message: $msg"
[ -f "$work/blowup/checkpoint.bin" ] || fail "blow-up: the last good checkpoint is gone"

# A checkpoint of another dynamics revision (engine/dynamics_revision.hpp; the 4 bytes after the
# config text in format 2) is refused: exit 1, a message naming both revisions; the run is left
# as it was. summary.json records the revision.
grep -q '"dynamics_revision": 1' "$work/straight/summary.json" || fail "summary.json lacks dynamics_revision"
cp -r "$work/split" "$work/other_revision"
/usr/bin/python3 - "$work/other_revision/checkpoint.bin" <<'PY' || fail "could not rewrite the checkpoint"
import struct, sys
path = sys.argv[1]
b = bytearray(open(path, "rb").read())
assert b[:8] == b"WGRNCKPT" and struct.unpack_from("<I", b, 8)[0] == 2
at = 20 + 8 + struct.unpack_from("<Q", b, 20)[0]  # header, then the config string's length and text
assert struct.unpack_from("<I", b, at)[0] == 1
struct.pack_into("<I", b, at, 7)
h = 1469598103934665603
for c in b[20:-8]:
    h = ((h ^ c) * 1099511628211) % 2**64
struct.pack_into("<Q", b, len(b) - 8, h)
open(path, "wb").write(b)
PY
before=$(md5sum "$work/other_revision/checkpoint.bin" "$work/other_revision/timeseries.csv")
set +e; msg=$("$wetgran" run --resume "$work/other_revision" 2>&1); code=$?; set -e
[ "$code" -eq 1 ] || fail "checkpoint of another dynamics revision: exit $code: $msg"
{ grep -q "dynamics revision 7" <<< "$msg" && grep -q "revision 1" <<< "$msg"; } || fail "revision message: $msg"
[ "$before" = "$(md5sum "$work/other_revision/checkpoint.bin" "$work/other_revision/timeseries.csv")" ] \
  || fail "a refused resume changed the run directory"

# A corrupt checkpoint is refused with a message, exit code 1.
printf 'garbage' > "$work/split/checkpoint.bin"
set +e; msg=$("$wetgran" run --resume "$work/split" 2>&1); code=$?; set -e
[ "$code" -eq 1 ] || fail "corrupt checkpoint: exit $code"
grep -q "magic" <<< "$msg" || fail "corrupt checkpoint message: $msg"

# Bad config: refused, names the key and the range, writes nothing.
set +e; msg=$("$wetgran" run "$work/tiny.toml" --set material.mu=-1 --out "$work/bad" 2>&1); code=$?; set -e
[ "$code" -eq 1 ] || fail "bad config: exit $code"
grep -q "material.mu" <<< "$msg" || fail "bad config message: $msg"
[ -e "$work/bad" ] && fail "a bad config must not create the output directory"

# An existing output directory is not overwritten without --force.
set +e; msg=$("$wetgran" run "$work/tiny.toml" --out "$work/straight" 2>&1); code=$?; set -e
[ "$code" -eq 1 ] || fail "existing output: exit $code"
grep -q -- "--force" <<< "$msg" || fail "existing output message: $msg"

# report reads the summary.
table=$("$wetgran" report "$work/straight")
grep -q "^mu " <<< "$table" || fail "report has no mu row"
json=$("$wetgran" report "$work/straight" --json)
grep -q '"particle_steps_per_second"' <<< "$json" || fail "report --json"
echo "1 passed, 0 failed"
