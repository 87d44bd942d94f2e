#!/usr/bin/env bash
# Installs the Debian packages csmfrac needs to build and test.
# Idempotent: says what is missing, installs only that, and does nothing when
# everything is present. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libtet1.5-dev nlohmann-json3-dev libcli11-dev libtinygltf-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # rendering and the viewer: OpenGL/EGL through glvnd, Mesa's software
  # rasterizer (llvmpipe) for machines without a GPU, stb's PNG writer,
  # GLFW and Dear ImGui; xvfb and xauth run the viewer's tests without a display
  libgl-dev libopengl-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libstb-dev
  libglfw3-dev libimgui-dev xvfb xauth
  # the GPU backend (src/gpu/, docs/gpu.md): the Vulkan headers and loader,
  # glslc for the compute shaders, and Mesa's lavapipe, a Vulkan driver on
  # the CPU, so that its tests run on machines without a GPU
  libvulkan-dev glslc mesa-vulkan-drivers
  # the code-shape check in the test suite (scripts/check-code-shape.py) and
  # the stress suite (scripts/stress.py)
  python3
  # the Python module (python/, docs/python.md) and its tests and example
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
# `--plot`: also what scripts/plot-bench.py needs (make bench).
# `--video`: also ffmpeg, for the MP4 of `csmfrac render` (PNGs and the
# contact sheet need nothing more).
# `--fuzz`: also clang with libFuzzer and its sanitizer runtimes, clang's
# OpenMP runtime (the library needs OpenMP whichever compiler builds it) and
# llvm-symbolizer for readable sanitizer stacks (make fuzz, make test-asan;
# gcc's own ASan/UBSan runtimes come with build-essential).
for flag in "$@"; do
  case "$flag" in
    --plot) packages+=(python3 python3-matplotlib) ;;
    --video) packages+=(ffmpeg) ;;
    --fuzz) packages+=(clang-14 libclang-rt-14-dev libomp-14-dev llvm-14) ;;
    *) echo "install-deps: unknown option $flag (known: --plot, --video, --fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "install-deps: not root and no sudo; install these yourself: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
