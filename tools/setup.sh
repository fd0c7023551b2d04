#!/usr/bin/env bash
# One-command set-up for a fresh Debian 12 machine: installs what is missing, builds, then runs
# the app (`run`), the tests (`test`) or the benchmarks (`bench`).
set -euo pipefail

usage() {
  cat <<'TXT'
usage: tools/setup.sh run [-- ARGS...]   install, build, start sorter (simulation by default)
       tools/setup.sh test               install, build with warnings as errors, run every test
       tools/setup.sh bench [-- ARGS...] install, build, run sorter-bench
       tools/setup.sh deps               install the Debian packages only
TXT
}

mode=${1:-}
[ $# -gt 0 ] && shift
[ "${1:-}" = "--" ] && shift
case "$mode" in
  run | test | bench | deps) ;;
  *) usage >&2; exit 2 ;;
esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="${SORTER_BUILD_DIR:-$root/build}"

# Everything the project builds, tests and runs with, all from Debian 12's archive.
packages=(
  build-essential cmake ninja-build pkg-config git
  qt6-base-dev qt6-base-dev-tools qt6-serialport-dev qt6-charts-dev libqt6sql6-sqlite
  libqt6opengl6-dev qt6-qpa-plugins
  libgl-dev libvulkan-dev libxkbcommon-dev
  libopencv-dev libeigen3-dev libbenchmark-dev libexif-dev
  xvfb xauth fonts-dejavu-core clang-format
  opencv-doc
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    sudo=()
  elif command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
  else
    echo "error: need root or sudo to install: ${missing[*]}" >&2
    exit 1
  fi
  echo "Installing ${#missing[@]} Debian packages: ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

[ "$mode" = deps ] && exit 0

jobs=$(nproc 2>/dev/null || echo 2)
werror=OFF
[ "$mode" = test ] && werror=ON
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSORTER_WERROR="$werror"
cmake --build "$build" --parallel "$jobs"

case "$mode" in
  run) exec "$build/app/sorter" "$@" ;;
  test) ctest --test-dir "$build" --output-on-failure --parallel "$jobs" ;;
  bench) exec "$build/bench/sorter-bench" "$@" ;;
esac
