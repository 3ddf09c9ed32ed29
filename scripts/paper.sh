#!/usr/bin/env bash
# The main job on the paper's controller: check, simulate (the paper's Table 3 in both plants),
# tune, generate the firmware sources and verify them. Everything it writes goes under out/;
# the tuned spec and the sources are compared with the committed ones in tuning/ and generated/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
spec=specs/nguyen_vu_2021.yaml
paper=specs/scenarios/paper_60m.yaml
validation=specs/scenarios/s_curve_40m.yaml
out=out/nguyen_vu_2021
mkdir -p "$out"
step() { printf '\n== %s\n' "$*"; }

step "flcgen check $spec"
build/flcgen check "$spec"

step "flcgen simulate: ideal plant (the paper's simulation column)"
build/flcgen simulate "$spec" --scenario "$paper" --plot "$out/plots"
step "flcgen simulate: realistic plant, 30 trials (the paper's experiment column)"
build/flcgen simulate "$spec" --scenario "$paper" --plant realistic --trials 30

step "flcgen tune (budget: the spec's tuning.max_evals)"
build/flcgen tune "$spec" --scenario "$paper" --validation-scenario "$validation" \
  -o "$out/nguyen_vu_2021.tuned.yaml" --plot "$out/tune_plots"
tuned="$out/nguyen_vu_2021.tuned.yaml"
if cmp -s "$tuned" tuning/nguyen_vu_2021.tuned.yaml; then
  echo "tuned spec: byte-identical to the committed tuning/nguyen_vu_2021.tuned.yaml"
  tuned=tuning/nguyen_vu_2021.tuned.yaml  # the same bytes; its path is the one the banners name
else
  echo "tuned spec: differs from the committed tuning/nguyen_vu_2021.tuned.yaml (diff them)"
fi
step "flcgen simulate the tuned controller"
build/flcgen simulate "$tuned" --scenario "$paper"
build/flcgen simulate "$tuned" --scenario "$paper" --plant realistic --trials 30

step "flcgen export $tuned (MATLAB .fis, fuzzylite .fll, IEC 61131-7 .fcl: docs/interop.md)"
mkdir -p "$out/exported"
for format in fis fll fcl; do
  build/flcgen export "$tuned" -o "$out/exported/nguyen_vu_2021.tuned.$format"
done

step "flcgen generate $tuned"
build/flcgen generate "$tuned" -o "$out/generated"
build/flcgen generate "$tuned" --target verilog -o "$out/generated"  # nv_flc.v beside the C (docs/fpga.md)
if diff -r -q "$out/generated" generated/nguyen_vu_2021 > /dev/null; then
  echo "sources: byte-identical to the committed generated/nguyen_vu_2021/"
else
  echo "sources: differ from the committed generated/nguyen_vu_2021/"
fi

step "flcgen verify $tuned"
build/flcgen verify "$tuned" --scenario "$paper" --scenario "$validation" --report "$out/verify.json"
step "flcgen verify $tuned --target verilog (Verilator and Icarus Verilog against the host model)"
build/flcgen verify "$tuned" --target verilog --report "$out/verify_verilog.json"
echo
echo "outputs in $out/ (plots, tune_plots, tuned spec and report, exported .fis/.fll/.fcl, generated sources, verify.json, verify_verilog.json)"
