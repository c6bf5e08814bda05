#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One acs_sim Monte Carlo campaign on a Slurm cluster (docs/campaigns.md, "Campaigns on a
# cluster"): a job array runs one shard per array task, a job that depends on the whole array
# (--dependency=afterok:<array>) merges the shards into campaign.json, campaign.csv and the
# histogram. sim/slurm/submit.sh submits both; by hand:
#
#   A=$(sbatch --parsable --array=1-M sim/slurm/campaign.sbatch shard ACS_SIM OUT M \
#         --scenario FILE --campaign N [campaign options...])
#   sbatch --dependency=afterok:$A sim/slurm/campaign.sbatch merge ACS_SIM OUT
#
#   shard ACS_SIM OUT M ARGS...  array task K = SLURM_ARRAY_TASK_ID (1..M): acs_sim ARGS
#                                --shard K/M --out OUT --jobs <the task's CPUs> --no-plots
#                                (writes OUT/campaign-shard-K-of-M.jsonl; exit 0 once written,
#                                whatever its cases' results)
#   merge ACS_SIM OUT            acs_sim --merge-campaign OUT --out OUT (exit 0: every counted
#                                case passed, 1: some failed, 2: shards refused)
#
# OUT must be on a filesystem every node sees (the shards are written there and merged from
# there). The #SBATCH lines are defaults: the command line's options override them
# (--partition, --time, --cpus-per-task, --mem, --output).
#SBATCH --job-name=acs-campaign
#SBATCH --time=01:00:00
#SBATCH --cpus-per-task=1
#SBATCH --output=acs-campaign-%A_%a.out
set -euo pipefail

usage() {
  echo "usage: campaign.sbatch shard ACS_SIM OUT M ARGS... | merge ACS_SIM OUT" >&2
  exit 2
}
[ $# -ge 3 ] || usage
mode=$1
acs_sim=$2
out=$3
shift 3
case "$mode" in
  shard)
    [ $# -ge 1 ] || usage
    m=$1
    shift
    k=${SLURM_ARRAY_TASK_ID:?"campaign.sbatch shard: not an array task (sbatch --array=1-$m)"}
    echo "acs-campaign: shard $k/$m on $(hostname) (job ${SLURM_JOB_ID:-?}, ${SLURM_CPUS_PER_TASK:-1} CPUs)"
    exec "$acs_sim" "$@" --shard "$k/$m" --out "$out" --jobs "${SLURM_CPUS_PER_TASK:-1}" --no-plots
    ;;
  merge)
    [ $# -eq 0 ] || usage
    echo "acs-campaign: merge of $out on $(hostname) (job ${SLURM_JOB_ID:-?})"
    exec "$acs_sim" --merge-campaign "$out" --out "$out"
    ;;
  *)
    usage
    ;;
esac
