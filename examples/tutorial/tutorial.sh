#!/bin/sh
# Every command of the tutorial (examples/tutorial/*.md), chapter by chapter; the
# chapters show these lines verbatim and examples/tutorial/check_tutorial.py runs them.
#
#   examples/tutorial/tutorial.sh CHAPTER...     (1 2 3 4 5 or all; from the repository root)
#   examples/tutorial/tutorial.sh build          (configure and build the programs it needs)
#
# Environment:
#   BUILD    the build directory (default: build)
#   OUT      where results go (default: tutorial-output)
#   FIGURES  where the figures go (default: examples/tutorial/figures, the committed ones)
#   QUICK    extra overrides for short runs, e.g. "--set run.duration=0.03" (default: none,
#            the full runs the figures were made from)
set -eu
BUILD=${BUILD:-build}
OUT=${OUT:-tutorial-output}
FIGURES=${FIGURES:-examples/tutorial/figures}
QUICK=${QUICK:-}
fm=$BUILD/plugin/cli/flexmech
plot="/usr/bin/python3 examples/flexmech_plot.py"
export MPLBACKEND=Agg

programs() {
# [tutorial:build]
cmake -S . -B $BUILD -DCMAKE_BUILD_TYPE=Release
cmake --build $BUILD -j2 --target flexmech_cli compare_models \
    tutorial_shaft_modes tutorial_overhung_rotor tutorial_sliding_joint
# [/tutorial:build]
}

chapter1() {
# [tutorial:ch1]
$BUILD/examples/tutorial/tutorial_shaft_modes $OUT/ch1
/usr/bin/python3 examples/tutorial/plot_shaft_modes.py $OUT/ch1/frequencies.csv $FIGURES
# [/tutorial:ch1]
# [tutorial:ch1-simbody]
$fm modes examples/tutorial/simply_supported_shaft.toml --speed 0 --count 8 -o $OUT/ch1/simbody
# [/tutorial:ch1-simbody]
}

chapter2() {
# [tutorial:ch2-disk]
$BUILD/examples/tutorial/tutorial_overhung_rotor $OUT/ch2/disk
$plot campbell $FIGURES/campbell_disk.png $OUT/ch2/disk/campbell.csv --orders 1
# [/tutorial:ch2-disk]
# [tutorial:ch2-modes]
$fm modes examples/scenes/paper_geared_rotor.toml --count 10 -o $OUT/ch2/modes
# [/tutorial:ch2-modes]
# [tutorial:ch2-campbell]
$fm campbell examples/scenes/paper_geared_rotor.toml \
    --set bearing.c=0 --set 'gear_pairs[0].mesh_damping=0' \
    --speeds 0:3000:31 --count 8 --orders 1 -o $OUT/ch2/campbell
$plot campbell $FIGURES/campbell.png $OUT/ch2/campbell/campbell.csv --orders 1
# [/tutorial:ch2-campbell]
}

chapter3() {
# [tutorial:ch3]
$fm run examples/scenes/paper_uncoupled.toml $QUICK -o $OUT/ch3/run
$BUILD/examples/tutorial/tutorial_sliding_joint examples/scenes/paper_uncoupled.toml $OUT/ch3/joint $QUICK
/usr/bin/python3 examples/tutorial/plot_sliding_joint.py $OUT/ch3/joint/joint.csv $FIGURES
$plot timeseries $FIGURES/uncoupled_tip.png $OUT/ch3/run/run.csv:uncoupled --y tip_v_m --y tip_gamma_rad
# [/tutorial:ch3]
# [tutorial:ch3-modes]
$fm modes examples/scenes/paper_uncoupled.toml --count 3 -o $OUT/ch3/modes
$fm modes examples/scenes/paper_uncoupled.toml --count 3 --set mechanism.rod.elements=10 -o $OUT/ch3/modes10
# [/tutorial:ch3-modes]
}

chapter4() {
# [tutorial:ch4]
$fm run examples/scenes/paper_coupled.toml $QUICK -o $OUT/ch4/nodes
$fm run examples/scenes/paper_coupled_modal.toml $QUICK -o $OUT/ch4/modal
$plot timeseries $FIGURES/coupled_node_vs_modal.png \
    $OUT/ch4/nodes/run.csv:nodes $OUT/ch4/modal/run.csv:modal $OUT/ch3/run/run.csv:uncoupled \
    --y tip_v_m --y tip_v_pin_m --y tip_w_m
# [/tutorial:ch4]
}

chapter5() {
# [tutorial:ch5]
$BUILD/validation/compare/compare_models examples/scenes/paper_uncoupled.toml $QUICK --no-plot -o $OUT/ch5/uncoupled
$BUILD/validation/compare/compare_models examples/scenes/paper_uncoupled.toml $QUICK \
    --set mechanism.rod.elements=12 --no-plot -o $OUT/ch5/uncoupled12
$BUILD/validation/compare/compare_models examples/scenes/paper_uncoupled.toml $QUICK \
    --set mechanism.rod.elements=12 --reference-mass rigid-half-elements --no-plot -o $OUT/ch5/uncoupled12_lumped
$BUILD/validation/compare/compare_models examples/scenes/paper_coupled.toml $QUICK --no-plot -o $OUT/ch5/coupled
$plot timeseries $FIGURES/reference_uncoupled.png \
    $OUT/ch5/uncoupled/simbody.csv:Simbody $OUT/ch5/uncoupled/reference.csv:reference --y tip_v_m --y tip_u_m
$plot timeseries $FIGURES/reference_difference.png $OUT/ch5/uncoupled/difference.csv:"6 elements" \
    $OUT/ch5/uncoupled12/difference.csv:"12 elements" \
    $OUT/ch5/uncoupled12_lumped/difference.csv:"12, reference with lumped mass" --y d_tip_v_m
$plot timeseries $FIGURES/reference_coupled.png $OUT/ch5/coupled/simbody.csv:Simbody \
    $OUT/ch5/coupled/reference.csv:reference --y tip_v_m --y tip_v_pin_m --y tip_w_m
# [/tutorial:ch5]
}

[ $# -gt 0 ] || { sed -n 2,13p "$0"; exit 2; }
mkdir -p "$OUT" "$FIGURES"
for c in "$@"; do
  case $c in
    build) programs ;;
    1|2|3|4|5) chapter$c ;;
    all) chapter1; chapter2; chapter3; chapter4; chapter5 ;;
    *) echo "tutorial.sh: no chapter '$c' (build, 1-5 or all)" >&2; exit 2 ;;
  esac
done
