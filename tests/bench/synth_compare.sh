#!/usr/bin/env bash
# Synthesis before and after, in the same run: builds bench_synth of a base
# revision (BASE, default the last commit before this round's fidelity work)
# beside the current one and runs the two back to back, each on its own
# lexicon, then prints the ratios. Figures only; asserts nothing.
set -euo pipefail
cd "$(dirname "$0")/../.."
base=${BASE:-7ab409d}
dir=build/base-$base
if ! git cat-file -e "$base^{commit}" 2>/dev/null; then
  echo "synth_compare: revision $base is not in this clone; skipped"
  exit 0
fi
if [ ! -x "$dir/build/bench_synth" ]; then
  rm -rf "$dir" && mkdir -p "$dir"
  git archive "$base" | tar -x -C "$dir"
  make -s -C "$dir" build/bench_synth >/dev/null
fi
make -s build/bench_synth >/dev/null
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
(cd "$dir" && ./build/bench_synth) > build/synth-before.txt
./build/bench_synth > build/synth-after.txt
echo "== before ($base)"; cat build/synth-before.txt
echo "== after ($(git rev-parse --short HEAD))"; cat build/synth-after.txt
# the same keys side by side: "key before after after/before"
echo "== key before after ratio"
awk 'NR == FNR { v[$1] = $2; next } ($1 in v) && v[$1] + 0 > 0 {
       printf "%-28s %10s %10s %6.2fx\n", $1, v[$1], $2, $2 / v[$1] }' \
    build/synth-before.txt build/synth-after.txt
