#!/usr/bin/env bash
# The Slurm test: an 8-run campaign submitted as a 4-task job array (submit.sh:
# the array, then the merge job after it) on a one-node cluster brought up on this
# machine (local_cluster.sh); the merged table must equal, byte for byte, a local
# `homing campaign --jobs 2` run of the same campaign. Skipped (exit 77, ctest's SKIP)
# with the reason where Slurm cannot start: not root, slurm-wlm or munge missing, or the
# daemons do not come up.
#   slurm_campaign_test.sh HOMING SOURCE_DIR
set -euo pipefail
homing="$1"
src="$2"
slurm="$src/scenarios/campaigns/slurm"
skip() { echo "SKIPPED: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "the local cluster needs root"
for b in munged slurmctld slurmd sbatch; do command -v "$b" >/dev/null || skip "$b is not installed (slurm-wlm, munge)"; done
work="$(mktemp -d /tmp/homing-slurm-test.XXXXXX)"
state="$work/state"
cleanup() { "$slurm/local_cluster.sh" stop "$state" >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT
env_line="$("$slurm/local_cluster.sh" start "$state")" || skip "Slurm did not start here: $(tail -3 "$state"/*.log 2>/dev/null | tr '\n' ' ')"
eval "$env_line"

cat >"$work/campaign.yaml" <<YAML
campaign: slurm_test
scenario: $src/scenarios/rendezvous/nominal.yaml
runs: 8
seed: 11
set: {max_frames: 4, render.supersampling: 1}
vary:
  - {field: initial_error.translation_pct, uniform: [0.0, 1.0]}
  - {field: initial_error.seed, index: true}
  - {field: "lighting[0].sun_irradiance", normal: [1.0, 0.1]}
metrics: {tracked: tracked_frames, z_pct_max: error.z_pct.max}
YAML

"$homing" campaign "$work/campaign.yaml" --out "$work/local" --jobs 2 --threads-per-run 1 --quiet

ids="$("$slurm/submit.sh" "$work/campaign.yaml" "$work/cluster" 4 "$homing")"
merge_id="${ids##* }"
echo "submitted: $ids"
for _ in $(seq 1 600); do
  [ -z "$(squeue -h -j "$merge_id" 2>/dev/null)" ] && break
  sleep 1
done
[ -f "$work/cluster/results.csv" ] || { cat "$work/cluster"/*.log >&2 || true; echo "FAIL: no merged table"; exit 1; }
for f in results.csv summary.json; do
  if ! cmp "$work/local/$f" "$work/cluster/$f"; then
    diff "$work/local/$f" "$work/cluster/$f" | head -20
    echo "FAIL: the merged $f differs from the local run's"
    exit 1
  fi
done
rows=$(($(wc -l <"$work/cluster/results.csv") - 1))
[ "$rows" = 8 ] || { echo "FAIL: $rows rows, not 8"; exit 1; }
echo "ok: 4 array tasks merged equal the local --jobs 2 run (8 rows)"
