#!/usr/bin/env bash
# Field files against the disk: the paper grid's revolving case (inputs/revolving_re100_a45.toml,
# L = 40, 328 MB per file) writes two field files in 12 steps on 2 ranks; the profile's
# "field files" line (seconds, MB/s) beside `dd conv=fdatasync` of 640 MB in the same minute and
# the same dd into the page cache alone (what this machine's memory allows before the disk).
# With BEFORE=<another build> both builds run in turn, REPEAT times (default 2), so that each
# pair shares the page cache's state. About 1 minute per run on the 2-core development machine;
# run it with nothing else running.
# Usage: jobs/bench_field_files.sh [OUT_DIR]      (WINGLBM=binary, BEFORE=binary, REPEAT=n)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/output/bench_field_files}
source "$root/jobs/bench_common.sh"
mkdir -p "$out"
for i in $(seq "${REPEAT:-2}"); do
  for b in "${bins[@]}"; do
    dir="$out/run"
    rm -rf "$dir"
    sync
    mpirun "${flags[@]}" -np 2 "$b" run "$root/inputs/revolving_re100_a45.toml" --out "$dir" \
      --set time.periods=0.002 --set output.fields_every_periods=0.001 \
      --set output.checkpoint_every_steps=0 --profile > "$out/run.log" 2>&1
    echo "repeat $i ($b): $(grep -E 'field files: ' "$out/run.log" | sed 's/^ *//')"
  done
  echo "repeat $i dd: $(dd if=/dev/zero of="$out/dd.bin" bs=16M count=40 conv=fdatasync 2>&1 | tail -1)"
  rm -f "$out/dd.bin"
  # The same 640 MB into the page cache only (no fdatasync), 15 s after the last free: on a VM
  # that hands freed memory back to its host (virtio-balloon free page reporting), fresh page
  # cache pages fault in the host first, which bounds what any write can reach before the disk.
  sync
  sleep 15
  echo "repeat $i dd into the page cache (cold memory): $(dd if=/dev/zero of="$out/dd.bin" bs=16M count=40 2>&1 | tail -1)"
  rm -f "$out/dd.bin"
done
rm -rf "$out/run"
