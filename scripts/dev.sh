#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Set-up, build and run on a fresh Debian 12 machine.
#   scripts/dev.sh main   install what is missing, build (Release), run the main job
#   scripts/dev.sh test   install what is missing, build (Release), run the whole test suite;
#                         then build it again with AddressSanitizer and UndefinedBehaviorSanitizer
#                         (RelWithDebInfo at -O1, in "<build>-asan") and run it there too
#                         (POLYVOL_SKIP_SANITIZE=1 skips that second pass)
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-main}
build=${POLYVOL_BUILD_DIR:-build}

packages=(
  cmake ninja-build g++ pkg-config
  libglm-dev libopenmesh-dev libtet1.5-dev zlib1g-dev libpng-dev
  libcli11-dev nlohmann-json3-dev libtbb-dev libexpat1-dev libdeflate-dev
  libgtest-dev libbenchmark-dev
  pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib python3-vtk9
  libboost1.81-dev libturbojpeg0-dev chromium chromium-driver python3-selenium python3-pil
  libcgns-dev cgns-convert libexodusii-dev netcdf-bin
  xvfb  # bench/vtk_compare.py and render_scale.py: VTK's ray caster needs an X server
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer's browser test (headless Chromium) runs in the Release pass.
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPOLYVOL_BROWSER_TESTS=ON
cmake --build "$build" --parallel "$(nproc)"

case "$mode" in
  main)
    # The NASA blunt fin: what it is, then rendered full and decimated (paper's features
    # strategy, 4 boundaries) with the shipped transfer function, to two PNG files.
    fin=examples/data/bluntfinxyz.bin+examples/data/bluntfinq.bin
    tf=examples/data/bluntfin_density_tf.json
    mkdir -p out
    "$build/cli/polyvol" info "$fin"
    "$build/cli/polyvol" render "$fin" --tf "$tf" --size 500x500 --out out/bluntfin_full.png
    "$build/cli/polyvol" render "$fin" --tf "$tf" --size 500x500 --decimate features --buckets 4 \
      --out out/bluntfin_decimated.png
    ;;
  test)
    ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" --timeout 600
    if [ "${POLYVOL_SKIP_SANITIZE:-0}" != 1 ]; then
      # The same suite under ASan + UBSan: any report fails its test (UBSan does not recover;
      # LeakSanitizer's suppressions, tests/lsan.supp, cover third-party code only).
      asan=${POLYVOL_ASAN_BUILD_DIR:-$build-asan}
      cmake -S . -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
        -DPOLYVOL_SANITIZE=ON -DPOLYVOL_BUILD_BENCH=OFF
      cmake --build "$asan" --parallel "$(nproc)"
      ASAN_OPTIONS=detect_leaks=1 \
        UBSAN_OPTIONS=print_stacktrace=1 \
        ctest --test-dir "$asan" --output-on-failure --parallel "$(nproc)" --timeout 900
    fi
    ;;
  *)
    echo "usage: scripts/dev.sh main|test" >&2
    exit 2
    ;;
esac
