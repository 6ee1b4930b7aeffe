#!/usr/bin/env bash
# Runs the same grid with two tetherdyn binaries, alternately, and prints each run's compute time
# (from summary.json): a ratio measured in one session on one machine.
#
#   bench/side_by_side.sh OLD_BINARY NEW_BINARY [REPEATS] [GRID FLAGS...]
#
# Default grid: the 101 x 101 log plot on one thread. To compare with the code before a change:
#   git worktree add /tmp/base <commit> && (cd /tmp/base && cargo build --release)
#   cargo build --release && bench/side_by_side.sh /tmp/base/target/release/tetherdyn target/release/tetherdyn
set -euo pipefail
old=$1
new=$2
reps=${3:-3}
shift $(( $# >= 3 ? 3 : $# ))
flags=("$@")
if [ ${#flags[@]} -eq 0 ]; then flags=(--log --points 101 --threads 1); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for i in $(seq "$reps"); do
  for b in "$old" "$new"; do
    d="$tmp/run-$i-$(basename "$(dirname "$(dirname "$(dirname "$b")")")")-$RANDOM"
    "$b" grid "${flags[@]}" --out "$d" > /dev/null 2>&1
    python3 -c "import json,sys; j=json.load(open('$d/summary.json')); print(f'{sys.argv[1]}\t{j[\"runtime_s\"]:.2f} s')" "$b"
  done
done
