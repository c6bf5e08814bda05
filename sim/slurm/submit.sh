#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Submits one acs_sim campaign to Slurm: the shard array and the dependent merge job
# (sim/slurm/campaign.sbatch; docs/campaigns.md, "Campaigns on a cluster").
#
#   sim/slurm/submit.sh --shards M --out DIR [--acs-sim PATH] [--cpus C] [--time T]
#                       [--partition P] [--merge-time T] [--sbatch-arg ARG]... \
#                       -- --scenario FILE --campaign N [campaign options...]
#
# DIR (created) must be on a filesystem shared by every node; the Slurm logs go there too
# (slurm-<array>_<task>.out, slurm-merge-<job>.out). Prints "array <id> merge <id>" on
# stdout (the job ids, for squeue / scontrol / sacct). --acs-sim defaults to the acs_sim on
# PATH, made absolute (the nodes run the same path).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

shards="" out="" acs_sim="" cpus=1 time_limit="" merge_time="00:30:00" partition=""
extra=()
usage() {
  sed -n '3,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --acs-sim) acs_sim=${2:?}; shift 2 ;;
    --cpus) cpus=${2:?}; shift 2 ;;
    --time) time_limit=${2:?}; shift 2 ;;
    --merge-time) merge_time=${2:?}; shift 2 ;;
    --partition) partition=${2:?}; shift 2 ;;
    --sbatch-arg) extra+=("${2:?}"); shift 2 ;;
    --) shift; break ;;
    -h|--help) usage ;;
    *) echo "submit.sh: unknown option $1" >&2; usage ;;
  esac
done
[ -n "$shards" ] && [ -n "$out" ] && [ $# -gt 0 ] || usage
case "$shards" in
  ''|*[!0-9]*|0) echo "submit.sh: --shards $shards: a whole number >= 1" >&2; exit 2 ;;
esac
if [ -z "$acs_sim" ]; then
  acs_sim=$(command -v acs_sim) || { echo "submit.sh: no acs_sim on PATH (--acs-sim PATH)" >&2; exit 2; }
fi
acs_sim=$(realpath "$acs_sim")
mkdir -p "$out"
out=$(realpath "$out")

common=()
[ -n "$partition" ] && common+=(--partition "$partition")
common+=("${extra[@]}")
array_opts=(--array "1-$shards" --cpus-per-task "$cpus" --output "$out/slurm-%A_%a.out")
[ -n "$time_limit" ] && array_opts+=(--time "$time_limit")

array=$(sbatch --parsable "${common[@]}" "${array_opts[@]}" \
  "$here/campaign.sbatch" shard "$acs_sim" "$out" "$shards" "$@")
array=${array%%;*}
merge=$(sbatch --parsable "${common[@]}" --dependency "afterok:$array" --kill-on-invalid-dep=yes \
  --job-name acs-campaign-merge --time "$merge_time" --output "$out/slurm-merge-%j.out" \
  "$here/campaign.sbatch" merge "$acs_sim" "$out")
merge=${merge%%;*}
echo "array $array merge $merge"
