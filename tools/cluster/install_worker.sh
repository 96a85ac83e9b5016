#!/usr/bin/env bash
# Installs this checkout's build at PREFIX on the machine it runs on, for a Dask worker that does
# not share the submitter's file system: run it on every worker machine (e.g. over ssh, see the
# README, "Running sweeps on a cluster") with the same PREFIX, then sweep with
# --host PREFIX/bin/wbc_host. The installed wbc_host finds the graphs, scenes and robot in
# PREFIX/share/wbc; sweep.py refuses workers whose `wbc_host --version` is not its own.
#
#     tools/cluster/install_worker.sh /opt/wbc              # configure, build (Release), install
#     tools/cluster/install_worker.sh /opt/wbc build        # install an existing build directory
#
# Prints the installed build's version on the last line.
set -euo pipefail
[ $# -ge 1 ] && [ $# -le 2 ] || { echo "usage: $0 PREFIX [BUILD_DIR]" >&2; exit 2; }
prefix=$1
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${2:-"$src/build-worker"}
if [ ! -x "$build/bin/wbc_host" ]; then
  [ $# -eq 2 ] && { echo "$0: $build has no bin/wbc_host (build it first, or omit BUILD_DIR)" >&2; exit 2; }
  bash "$src/tools/install_deps.sh"
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" -j "$(nproc)" > /dev/null
fi
cmake --install "$build" --prefix "$prefix" > /dev/null
"$prefix/bin/wbc_host" --version
