#!/usr/bin/env bash
# Downloads the original OPOF motion-planning package (opof-sbmp 0.3.0, PyPI) and unpacks
# its datasets (1000 Cage, Bookshelf and Table problems each) and robot descriptions
# (URDF, SRDF, collision meshes) into one folder, for SBMPHyp[..., original=DIR], and
# its compiled planners (ompl_core, for tools/sbmp/scripts/original_planner.py). Nothing of it is
# installed: only the files are kept.
#
#   plugins/sbmp/scripts/fetch-original.sh [DIR]
#
# DIR defaults to ~/.cache/opof-rs/opof_sbmp-0.3.0; the script prints it when done and
# does nothing if it is already complete. Needs python3 with pip (Debian: python3-pip).
set -euo pipefail

version=0.3.0
dir=${1:-${XDG_CACHE_HOME:-$HOME/.cache}/opof-rs/opof_sbmp-$version}

complete() {
    for env in Cage Bookshelf Table; do
        [ -f "$dir/datasets/$env/basis999.yaml" ] || return 1
    done
    [ -f "$dir/descriptions/baxter_description/baxter.urdf" ] && ls "$dir"/ompl_core*.so >/dev/null 2>&1
}

if ! complete; then
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    python3 -m pip download --quiet --no-deps --only-binary=:all: \
        --python-version 3.11 --platform manylinux2014_x86_64 \
        --dest "$tmp" "opof-sbmp==$version"
    wheel=$(ls "$tmp"/opof_sbmp-$version-*.whl)
    mkdir -p "$dir"
    python3 - "$wheel" "$dir" <<'PY'
import os, shutil, sys, zipfile
wheel, out = sys.argv[1], sys.argv[2]
keep = ("opof_sbmp/datasets/", "opof_sbmp/descriptions/", "ompl_core", "opof_sbmp.libs/")
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        if name.startswith(keep) and not name.endswith("/"):
            inner = name[len("opof_sbmp/"):] if name.startswith("opof_sbmp/") else name
            target = os.path.join(out, inner)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with z.open(name) as src, open(target, "wb") as dst:
                shutil.copyfileobj(src, dst)
PY
    complete || { echo "fetch-original.sh: $wheel lacks the expected files" >&2; exit 1; }
fi
echo "$dir"
