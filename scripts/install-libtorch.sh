#!/usr/bin/env bash
# Installs the CPU part of libtorch 2.13.0 for the GC plugin (tch 0.26.0 is built
# against exactly this version), from PyPI's torch wheel: no CUDA, about 700 MB.
#
#   scripts/install-libtorch.sh          the CPU build (the default)
#   scripts/install-libtorch.sh --cuda   the CUDA build of the same version, with the
#                                        NVIDIA runtime wheels it depends on (several
#                                        GB), for gc[device=cuda]
#
# Either replaces the other. After switching, rebuild the GC plugin against it:
# cargo clean -p torch-sys && cargo build --release.
#
# Idempotent: a second run finds the marker and does nothing. The directory defaults
# to .libtorch/ in the repository, which .cargo/config.toml points LIBTORCH at;
# set OPOF_LIBTORCH_DIR to install elsewhere (and LIBTORCH=$OPOF_LIBTORCH_DIR/torch).
set -euo pipefail

version=2.13.0
flavour=cpu
case "${1:-}" in
    "") ;;
    --cuda) flavour=cuda ;;
    *) echo "install-libtorch: unknown option $1 (use --cuda for the CUDA build)" >&2; exit 2 ;;
esac
root="$(cd "$(dirname "$0")/.." && pwd)"
dest="${OPOF_LIBTORCH_DIR:-$root/.libtorch}"
marker="$dest/.installed-torch-$version"
[ "$flavour" = cuda ] && marker="$marker-cuda"

if [ -f "$marker" ]; then
    echo "libtorch $version ($flavour) is installed in $dest/torch"
    exit 0
fi

python=${PYTHON:-python3}
if ! "$python" -m pip --version >/dev/null 2>&1; then
    echo "install-libtorch: $python has no pip; install python3-pip first" >&2
    exit 1
fi

staging="$dest.partial"
rm -rf "$staging"
# PyPI's Linux torch is a CUDA build. Without its dependencies (--no-deps) and with the
# CUDA libraries removed it is a CPU libtorch; the CUDA runtime and CUPTI stay because
# libtorch_cpu's profiler links them.
if [ "$flavour" = cuda ]; then
    # The whole wheel with its dependencies: the NVIDIA wheels land beside torch/, where
    # its libraries' RUNPATHs look for them.
    "$python" -m pip install --quiet --disable-pip-version-check --root-user-action=ignore --target "$staging" \
        "torch==$version"
else
    "$python" -m pip install --quiet --disable-pip-version-check --root-user-action=ignore --no-deps --target "$staging" \
        "torch==$version" nvidia-cuda-runtime==13.0.96 nvidia-cuda-cupti==13.0.85
    for lib in libtorch_cuda.so libtorch_cuda_linalg.so libc10_cuda.so libcaffe2_nvrtc.so libtorch_nvshmem.so; do
        rm -f "$staging/torch/lib/$lib"
    done
fi
# Python-only parts are not needed to build or run against libtorch.
rm -rf "$staging/bin" "$staging"/torch-*.dist-info/RECORD

rm -rf "$dest"
mv "$staging" "$dest"
touch "$marker"
echo "libtorch $version ($flavour) is installed in $dest/torch"
