#!/usr/bin/env bash
# Submits a campaign to Slurm: a job array of N shard tasks, then one merge job that
# starts when all of them succeeded and writes OUT/results.csv, summary.json, report.md.
#   submit.sh CAMPAIGN.yaml OUT N [HOMING] [-- extra sbatch options, e.g. --partition=big]
# OUT must be on a file system every node sees (the shards write OUT/shard-K-of-N).
# Prints the two job ids; `squeue` follows them, `sacct -j ID` after.
set -euo pipefail
if [ "$#" -lt 3 ]; then
  echo "usage: $0 CAMPAIGN.yaml OUT N [HOMING] [-- sbatch options]" >&2
  exit 2
fi
campaign="$(realpath "$1")"
out="$(realpath -m "$2")"
n="$3"
shift 3
homing="homing"
if [ "$#" -gt 0 ] && [ "$1" != "--" ]; then homing="$(realpath "$1")"; shift; fi
[ "${1:-}" = "--" ] && shift
here="$(dirname "$(realpath "$0")")"
mkdir -p "$out"
array=$(sbatch --parsable --array="1-$n" --chdir="$out" "$@" "$here/campaign.sbatch" "$campaign" "$out" "$homing" "$n")
shards=()
for k in $(seq 1 "$n"); do shards+=("$out/shard-$k-of-$n"); done
merge=$(sbatch --parsable --dependency="afterok:$array" --chdir="$out" --job-name=homing-merge "$@" \
  --output="$out/merge-%j.log" --wrap="$homing merge ${shards[*]} --out $out")
echo "array $array merge $merge"
