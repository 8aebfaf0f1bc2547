#!/usr/bin/env bash
# One entry point for the README's two commands (the project's contract):
#   bash tools/setup.sh render   install what is missing, build, render the default scene
#   bash tools/setup.sh test     install what is missing, build, run the whole test suite
# Installing is idempotent and fast when nothing is missing: only packages that dpkg does not
# report as installed are handed to apt-get.
set -euo pipefail

mode="${1:-render}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${PG_BUILD_DIR:-$root/build}"
jobs="$(nproc 2>/dev/null || echo 2)"

packages=(
  g++ cmake ninja-build pkg-config
  libembree-dev libtbb-dev libglm-dev libopenexr-dev libimath-dev libpugixml-dev
  libtinyobjloader-dev libgtest-dev libstb-dev zlib1g-dev
)

install_missing_packages() {
  local missing=()
  for package in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return
  fi
  echo "setup: installing missing Debian packages: ${missing[*]}" >&2
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" --parallel "$jobs"
}

case "$mode" in
  render)
    install_missing_packages
    build
    mkdir -p "$root/out"
    "$build_dir/render" --out "$root/out/cornell-box.exr" --png "$root/out/cornell-box.png" "${@:2}"
    ;;
  test)
    install_missing_packages
    build
    cd "$build_dir"
    ctest --output-on-failure --parallel "$jobs" "${@:2}"
    ;;
  *)
    echo "usage: bash tools/setup.sh render|test [extra arguments]" >&2
    exit 2
    ;;
esac
