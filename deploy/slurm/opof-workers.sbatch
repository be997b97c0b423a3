#!/usr/bin/env bash
# opof-rs workers as a Slurm job array: one worker per array task, each using the
# task's CPUs as slots. The learner (opof-host train --broker ...) runs elsewhere, for
# example on the login node or in a job of its own; workers can come and go while it
# runs (a call whose worker is preempted is delivered again after its lease).
#
#   sbatch --array=0-15 deploy/slurm/opof-workers.sbatch nats://broker-host:4222
#
#SBATCH --job-name=opof-workers
#SBATCH --cpus-per-task=8
#SBATCH --mem-per-cpu=2G
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120
set -euo pipefail
broker="${1:?usage: sbatch --array=0-N opof-workers.sbatch nats://HOST:PORT}"
# The workers' password (user "worker" of deploy/nats/opof.conf), from a file only
# you can read.
export OPOF_BROKER_PASSWORD="$(cat "$HOME/.config/opof/worker-password")"
# opof-host and its plugins, built (cargo build --release) or installed where every
# node sees them; plugins installed with opof-host plugin install are found too.
exec "${OPOF_HOST:-$HOME/opof-rs/target/release/opof-host}" --quiet worker \
    --broker "$broker" --user worker \
    --slots "${SLURM_CPUS_PER_TASK:-1}"
