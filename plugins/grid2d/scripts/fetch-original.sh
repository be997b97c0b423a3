#!/usr/bin/env bash
# Downloads the original OPOF grid-world package (opof-grid2d 0.2.0, PyPI) and unpacks
# its instance files (RandomWalk2D and Maze2D, sizes 5 to 51, 1000 train and 1000 test
# instances each) into one folder, for RandomWalk2D[size, original=DIR] and
# Maze2D[size, original=DIR]. Nothing of it is installed: only the files are kept, and
# they are read as data (docs/original/grid2d.md §1.2), never unpickled by Python.
#
#   plugins/grid2d/scripts/fetch-original.sh [DIR]
#
# DIR defaults to ~/.cache/opof-rs/opof_grid2d-0.2.0; the script prints it when done
# and does nothing if it is already complete. Needs python3 with pip (Debian:
# python3-pip).
set -euo pipefail

version=0.2.0
dir=${1:-${XDG_CACHE_HOME:-$HOME/.cache}/opof-rs/opof_grid2d-$version}

complete() {
    for domain in random_walk2d maze2d; do
        for size in 5 11 15 21 25 31 35 41 45 51; do
            for split in train test; do
                [ -f "$dir/datasets/$domain/$size/$split/000999.pt" ] || return 1
            done
        done
    done
}

if ! complete; then
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    python3 -m pip download --quiet --no-deps --only-binary=:all: \
        --dest "$tmp" "opof-grid2d==$version"
    wheel=$(ls "$tmp"/opof_grid2d-$version-*.whl)
    mkdir -p "$dir"
    python3 - "$wheel" "$dir" <<'PY'
import os, shutil, sys, zipfile
wheel, out = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        if name.startswith("opof_grid2d/datasets/") and name.endswith(".pt"):
            target = os.path.join(out, name[len("opof_grid2d/"):])
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with z.open(name) as src, open(target, "wb") as dst:
                shutil.copyfileobj(src, dst)
PY
    complete || { echo "fetch-original.sh: $wheel lacks the expected files" >&2; exit 1; }
fi
echo "$dir"
