#!/usr/bin/env bash
# A Dask distributed cluster on this machine, to try sweeps on a cluster and for the tests:
# a scheduler on 127.0.0.1:PORT and N workers of one thread each (a run is one single-threaded
# wbc_host process, so one thread per worker keeps N runs at a time). Runs in the foreground
# until ^C / SIGTERM, then stops them all.
#
#     tools/cluster/cluster_local.sh 2                 # scheduler tcp://127.0.0.1:8786, 2 workers
#     tools/cluster/cluster_local.sh 4 --port 8799 --dir /tmp/cluster
#     /usr/bin/python3 tools/sweep.py --scheduler tcp://127.0.0.1:8786 ...
#
# --dir DIR keeps the scheduler's and the workers' logs and scratch space (default: a temporary
# directory, removed at the end). "ready: tcp://127.0.0.1:PORT, N workers" on stdout once all
# workers have joined.
set -euo pipefail
usage() { echo "usage: $0 N [--port PORT] [--dir DIR]" >&2; exit 2; }
[ $# -ge 1 ] || usage
n=$1; shift
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "$0: N expects a positive number of workers, got '$n'" >&2; exit 2; }
port=8786
dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --port) [ $# -ge 2 ] || usage; port=$2; shift 2 ;;
    --dir) [ $# -ge 2 ] || usage; dir=$2; shift 2 ;;
    *) echo "$0: unknown option '$1'" >&2; usage ;;
  esac
done
[[ "$port" =~ ^[0-9]+$ ]] || { echo "$0: --port expects a number, got '$port'" >&2; exit 2; }
command -v dask-scheduler > /dev/null || { echo "$0: dask-scheduler not found (Debian: apt-get install python3-distributed)" >&2; exit 1; }
keep=1
if [ -z "$dir" ]; then dir=$(mktemp -d); keep=0; fi
mkdir -p "$dir"
address="tcp://127.0.0.1:$port"
pids=()
stop() {
  trap - EXIT INT TERM
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  [ "$keep" = 1 ] || rm -rf "$dir"
}
trap stop EXIT
trap 'exit 0' INT TERM
# Coarse housekeeping, one run per worker thread at a time (see the file).
export DASK_CONFIG="$(cd "$(dirname "$0")" && pwd)/dask"
dask-scheduler --host 127.0.0.1 --port "$port" --no-dashboard > "$dir/scheduler.log" 2>&1 &
pids+=($!)
for i in $(seq 1 "$n"); do
  dask-worker "$address" --nthreads 1 --name "local-$i" --no-dashboard --memory-limit 0 \
    --local-directory "$dir/worker-$i" > "$dir/worker-$i.log" 2>&1 &
  pids+=($!)
done
# Ready when the scheduler has seen all N workers join.
for _ in $(seq 1 600); do
  joined=$(grep -c "Register worker" "$dir/scheduler.log" 2> /dev/null || true)
  [ "${joined:-0}" -ge "$n" ] && break
  for p in "${pids[@]}"; do
    kill -0 "$p" 2> /dev/null || { echo "$0: a process exited at startup; its log:" >&2; tail -5 "$dir"/*.log >&2; exit 1; }
  done
  sleep 0.1
done
[ "${joined:-0}" -ge "$n" ] || { echo "$0: only ${joined:-0} of $n workers joined in 60 s" >&2; exit 1; }
echo "ready: $address, $n workers (logs in $dir)"
wait
