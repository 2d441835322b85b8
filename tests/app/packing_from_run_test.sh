#!/usr/bin/env bash
# `wetgran packing --from RUN --out FILE`: a finished run's state becomes the packing of another
# run, which starts where the first ended (same cell, same solid fraction); bad arguments are
# refused with the name of the option, an existing file is not overwritten without --force.
set -euo pipefail
wetgran="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/tiny.toml" <<'TOML'
[system]
N = 150
seed = 5
[capillary]
Pstar = 1.0
[shear]
I = 0.3
strain = 0.3
transient = 0.1
[packing]
compression_rate = 0.1
tolerance = 1e-2
[output]
every = 0.02
checkpoint_every = 0.1
TOML
fail() { echo "FAIL: $*"; exit 1; }
column() {  # column CSV NAME ROW(1 = first data row, -1 = last)
  /usr/bin/python3 - "$@" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(rows[int(sys.argv[3]) - 1 if int(sys.argv[3]) > 0 else int(sys.argv[3])][sys.argv[2]])
PY
}

"$wetgran" run "$work/tiny.toml" --out "$work/first" > /dev/null 2>&1
msg=$("$wetgran" packing --from "$work/first" --out "$work/sheared.bin") || fail "packing --from a finished run: $msg"
grep -q "150 grains" <<< "$msg" || fail "packing: no grain count in '$msg'"

# The second run starts in the first one's final cell, at its final solid fraction. Its cell is
# then the servo's: compare the first row, before any step.
"$wetgran" run "$work/tiny.toml" --set packing.file="\"$work/sheared.bin\"" --out "$work/second" > /dev/null 2>&1
/usr/bin/python3 - "$(column "$work/first/timeseries.csv" L2 -1)" "$(column "$work/second/timeseries.csv" L2 1)" \
  "$(column "$work/first/timeseries.csv" phi -1)" "$(column "$work/second/timeseries.csv" phi 1)" <<'PY' ||
import sys
l2_end, l2_start, phi_end, phi_start = map(float, sys.argv[1:])
assert abs(l2_start - l2_end) <= 1e-12 * l2_end, (l2_end, l2_start)
assert abs(phi_start - phi_end) <= 1e-12, (phi_end, phi_start)
PY
  fail "the second run does not start where the first ended"
# The first run's packing was the isotropic one, denser than a sheared state at I = 0.3.
/usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) - 0.01 else 1)" \
  "$(column "$work/second/timeseries.csv" phi 1)" "$(column "$work/first/timeseries.csv" phi 1)" ||
  fail "the second run started from the isotropic packing, not from the sheared state"
echo "packing --from: the second run starts at the first one's end (L2, Phi)"

# Refusals: a missing run, an existing file, a packing of another N.
set +e; msg=$("$wetgran" packing --from "$work/nowhere" --out "$work/x.bin" 2>&1); code=$?; set -e
{ [ "$code" -eq 1 ] && grep -q -- "--from" <<< "$msg" && [ ! -e "$work/x.bin" ]; } || fail "missing run: exit $code: $msg"
set +e; msg=$("$wetgran" packing --from "$work/first" --out "$work/sheared.bin" 2>&1); code=$?; set -e
{ [ "$code" -eq 1 ] && grep -q -- "--force" <<< "$msg"; } || fail "existing --out: exit $code: $msg"
"$wetgran" packing --from "$work/first/checkpoint.bin" --out "$work/sheared.bin" --force > /dev/null ||
  fail "--force with a checkpoint file"
set +e
msg=$("$wetgran" run "$work/tiny.toml" --set system.N=200 --set packing.file="\"$work/sheared.bin\"" --out "$work/n200" 2>&1)
code=$?
set -e
{ [ "$code" -ne 0 ] && grep -q "system.N" <<< "$msg"; } || fail "a packing of 150 grains for N = 200: exit $code: $msg"
echo "packing --from: refusals name the option"
