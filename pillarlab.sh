#!/usr/bin/env bash
# One entry point for setting up PillarLab on Debian 12:
#   ./pillarlab.sh run    install missing packages (as root), build (Release), run the main job:
#                         the desktop app if there is a display, else a headless run and movie
#   ./pillarlab.sh test   install, build, run the whole test suite (Release: fast + slow), then
#                         build with AddressSanitizer + UBSan and run the fast tests again
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

PACKAGES=(build-essential cmake ninja-build pkg-config libeigen3-dev libhdf5-dev qt6-base-dev
  libqcustomplot-dev qt6-svg-dev fontconfig fonts-dejavu-core libgl-dev libosmesa6-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libqt6opengl6-dev
  xvfb xauth libgl1-mesa-dri)
# The tests also start a one-node Slurm cluster (tests/slurm/cluster.sh).
TEST_PACKAGES=(slurmctld slurmd slurm-client munge)
JOBS=$(nproc 2>/dev/null || echo 2)

# install_packages NAME...: those of them that are missing.
install_packages() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "missing Debian packages: ${missing[*]}" >&2
    echo "install them with: sudo apt-get install ${missing[*]}   (or run this script as root)" >&2
    exit 1
  fi
  echo "installing: ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# build DIR [cmake options...]
build() {
  local dir=$1
  shift
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" -j "$JOBS"
}

case "${1:-}" in
  run)
    install_packages "${PACKAGES[@]}"
    build build
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      # The desktop app on the study's N = 1000 pillar, if a window can open (a stale $DISPLAY,
      # with no X server behind it, is said and falls through to the headless job).
      if ./build/app/pillarlab --check-display; then
        exec ./build/app/pillarlab --n 1000 --seed 1
      fi
      echo "pillarlab.sh: so the headless main job runs instead" >&2
    fi
    # No display: the headless main job. The N = 1000 pillar to strain 0.05 (bar speed-up 100),
    # then a movie of it coloured by speed, rendered with the app's renderer through OSMesa.
    mkdir -p runs
    ./build/app/pillarlab-cli run --n 1000 --seed 1 --strain 0.05 --every 0.0005 \
      --speedup 100 --overwrite --out runs/pillar_n1000.h5
    exec ./build/app/pillarlab-cli render runs/pillar_n1000.h5 --field v \
      --movie runs/pillar_n1000.mp4
    ;;
  test)
    install_packages "${PACKAGES[@]}" "${TEST_PACKAGES[@]}"
    build build
    ctest --test-dir build --output-on-failure -j "$JOBS"
    build build-sanitize -DPILLAR_SANITIZE=ON
    LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp" \
      ctest --test-dir build-sanitize --output-on-failure -j "$JOBS" -L fast
    ;;
  *)
    echo "usage: $0 run|test" >&2
    exit 2
    ;;
esac
