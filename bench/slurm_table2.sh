#!/bin/bash
# Example SLURM job array for Table II: each array task runs one shard of the episodes into its
# own directory; a final step merges them and writes the tables. Adjust partition and paths.
#   sbatch --array=0-7 bench/slurm_table2.sh            # 8 shards
#   semsafe bench merge runs/shard_* --out runs/merged && semsafe bench table2 --out runs/merged
#SBATCH --job-name=semsafe-table2
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=runs/slurm_%A_%a.log
set -euo pipefail
SHARDS=${SLURM_ARRAY_TASK_COUNT:-8}
INDEX=${SLURM_ARRAY_TASK_ID:-0}
SEMSAFE=${SEMSAFE:-build/src/cli/semsafe}
mkdir -p runs
# Resumable: a requeued task skips the episodes it already finished.
"$SEMSAFE" bench table2 --config bench/configs/table2.json --jobs "${SLURM_CPUS_PER_TASK:-2}" \
  --shard "${INDEX}/${SHARDS}" --out "runs/shard_${INDEX}" || [ $? -eq 3 ]   # 3: shard done, others pending
