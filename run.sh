#!/usr/bin/env bash
# The README's two commands:
#   bash run.sh main   install what is missing, build, run the paper's coupled scene (results/)
#   bash run.sh test   install what is missing, build, run the whole test suite
#                      (Release tree, then an AddressSanitizer/UBSan tree)
# Everything comes from Debian packages; nothing is downloaded at build time.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake make g++ libsimbody-dev libeigen3-dev libgtest-dev libbenchmark-dev libtoml11-dev libcli11-dev libopenmpi-dev openmpi-bin
          nlohmann-json3-dev python3 python3-dev python3-numpy python3-matplotlib python3-pil xvfb xauth
          pybind11-dev python3-pytest)
JOBS=$(nproc 2>/dev/null || echo 2)

install_missing() {
  local missing=() p
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "run.sh: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
}

build() {  # build DIR [cmake options...]
  local dir=$1; shift
  cmake -S . -B "$dir" "$@"
  cmake --build "$dir" -j"$JOBS"
}

run_main() {
  # The paper's coupled scene next to the uncoupled mechanism (Figs. 8-9), 0.2 s each.
  build build -DCMAKE_BUILD_TYPE=Release
  local fm=build/plugin/cli/flexmech out=results
  mkdir -p "$out"
  "$fm" run examples/scenes/paper_coupled.toml -o "$out/paper_coupled"
  "$fm" run examples/scenes/paper_uncoupled.toml -o "$out/paper_uncoupled"
  # The same coupled machine with modal shafts and rod (README: speed and accuracy).
  "$fm" run examples/scenes/paper_coupled_modal.toml -o "$out/paper_coupled_modal"
  /usr/bin/python3 examples/flexmech_plot.py timeseries "$out/tip_v_coupled_vs_uncoupled.png" \
    "$out/paper_coupled/run.csv:coupled" "$out/paper_uncoupled/run.csv:uncoupled" \
    "$out/paper_coupled_modal/run.csv:coupled, modal bodies" \
    --y tip_v_m --y tip_v_pin_m --y tip_w_m
  echo "run.sh: results in $out/ (run.csv and record.json per scene, tip_v_coupled_vs_uncoupled.png)"
}

run_tests() {
  build build -DCMAKE_BUILD_TYPE=Release
  ctest --test-dir build -j"$JOBS" --output-on-failure
  # Sanitizers: the whole suite again with ASan and UBSan (-O1; line tables only,
  # enough for the reports' file:line and lighter to compile than full -g).
  build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLEXMECH_SANITIZE=ON \
        -DFLEXMECH_BUILD_EXAMPLES=OFF -DFLEXMECH_BUILD_VALIDATION=OFF \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -j"$JOBS" --output-on-failure -LE no-sanitize
}

case "${1:-}" in
  main) install_missing; run_main ;;
  test) install_missing; run_tests ;;
  *) echo "usage: bash run.sh main|test" >&2; exit 2 ;;
esac
