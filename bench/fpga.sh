#!/usr/bin/env bash
# The Verilog controller on a real iCE40 flow: for each spec and pipeline latency, flcgen generates
# <prefix>_flc.v, yosys synthesizes it (synth_ice40; -dsp on the UP5K, which has SB_MAC16 blocks)
# and nextpnr-ice40 places and routes it for an iCE40 UP5K (sg48) and an HX8K (ct256). Prints a
# markdown table: LUT4s, flip-flops, block RAMs and DSPs of the module alone (yosys), logic cells
# and Fmax of the placed design (nextpnr), latency, and steps per second = Fmax x 1 result per clock.
#
# Fmax is measured inside a bench wrapper (flc_bench_top.v, written here): an LFSR drives the
# inputs from flip-flops and the outputs are XOR-reduced into one flip-flop, so every path of the
# module is register to register and the design fits the UP5K's 39 pins. nextpnr runs with a fixed
# seed (NEXTPNR_SEEDS, default "1"; the best of the seeds is reported when several are given).
#
# Usage: bench/fpga.sh [SPEC...]   (default: the paper's tuned controller and the paper's spec)
# Environment: FLCGEN (default build/flcgen), LATENCIES (default "4 5 6"), DEVICES (default
# "up5k hx8k"), OUT (default out/fpga), NEXTPNR_SEEDS (default "1").
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
flcgen="${FLCGEN:-build/flcgen}"
out="${OUT:-out/fpga}"
latencies="${LATENCIES:-4 5 6}"
devices="${DEVICES:-up5k hx8k}"
seeds="${NEXTPNR_SEEDS:-1}"
specs=("$@")
[ ${#specs[@]} -gt 0 ] || specs=(tuning/nguyen_vu_2021.tuned.yaml specs/nguyen_vu_2021.yaml)
for tool in yosys nextpnr-ice40 "$flcgen"; do
  command -v "$tool" >/dev/null || { echo "bench/fpga.sh: $tool not found (scripts/setup.sh; build flcgen first)" >&2; exit 2; }
done

# flc_bench_top: the module between an LFSR and an XOR reduction.
write_wrapper() {  # module file, wrapper file
  local module="$1" wrapper="$2" top ports=() connections="" p i=0
  top="$(sed -n 's/^module \([a-z0-9_]*_flc\) (.*/\1/p' "$module")"
  mapfile -t ports < <(sed -n 's/^  input  wire signed \[15:0\] \([a-z0-9_]*\),$/\1/p' "$module")
  for p in "${ports[@]}"; do
    connections+="    .$p(lfsr[$((16 * i + 15)):$((16 * i))]),"$'\n'
    i=$((i + 1))
  done
  cat > "$wrapper" <<EOF
// Written by bench/fpga.sh: $top between an LFSR and an XOR reduction, for Fmax.
module flc_bench_top (input wire clk, input wire rst, input wire seed, output reg parity);
  reg [63:0] lfsr = 64'h0123456789abcdef;
  always @(posedge clk) lfsr <= {lfsr[62:0], lfsr[63] ^ lfsr[62] ^ lfsr[60] ^ lfsr[59] ^ seed};
  wire out_valid;
  wire [15:0] omega_q, wheel_left_q, wheel_right_q;
  $top dut (
    .clk(clk), .rst(rst), .in_valid(lfsr[63]),
$connections    .out_valid(out_valid), .omega_q(omega_q), .wheel_left_q(wheel_left_q), .wheel_right_q(wheel_right_q));
  always @(posedge clk) parity <= ^{out_valid, omega_q, wheel_left_q, wheel_right_q};
endmodule
EOF
}

count() {  # yosys stat log, cell-name pattern: the sum of the matching cells in the last report
  awk -v pattern="$2" '/^=== / { n = 0 } $1 ~ pattern && $2 ~ /^[0-9]+$/ { n += $2 } END { print n + 0 }' "$1"
}

# synth_ice40 -dsp maps every multiplier to SB_MAC16s, more than the UP5K's 8 for most
# controllers (a 17-bit operand takes two). This runs synth_ice40's coarse section by hand with
# the DSP mapping restricted to the multipliers with 40 or more result bits (the fractions'
# reciprocal products and the first input's blend): the rest stay in logic.
synth_script() {  # top, device, json output (empty: none)
  local top="$1" device="$2" json="$3" write=""
  [ -z "$json" ] || write="; write_json $json"
  if [ "$device" = hx8k ]; then
    echo "synth_ice40 -top $top$write"
    return
  fi
  cat <<EOF
synth_ice40 -top $top -run begin:coarse
opt_expr; opt_clean; check; opt -nodffe -nosdff; fsm; opt; wreduce; peepopt; opt_clean; share
techmap -map +/cmp2lut.v -D LUT_WIDTH=4; opt_expr; opt_clean; memory_dff; wreduce t:\$mul
techmap -map +/mul2dsp.v -map +/ice40/dsp_map.v -D DSP_A_MAXWIDTH=16 -D DSP_B_MAXWIDTH=16 -D DSP_A_MINWIDTH=2 -D DSP_B_MINWIDTH=2 -D DSP_Y_MINWIDTH=11 -D DSP_NAME=\$__MUL16X16 t:\$mul r:Y_WIDTH>=40 %i
select a:mul2dsp; setattr -unset mul2dsp; opt_expr -fine; wreduce; select -clear; ice40_dsp; chtype -set \$mul t:\$__soft_mul
alumacc; opt; memory -nomap; opt_clean
synth_ice40 -top $top -run map_ram:$write
EOF
}

echo "| controller | device | latency (clocks) | LUT4 | FF | BRAM | DSP | logic cells | Fmax (MHz) | steps/s | goal: 50 M/s at <= 4 clocks |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for spec in "${specs[@]}"; do
  name="$(basename "$spec" .yaml)"
  for latency in $latencies; do
    dir="$out/$name/latency$latency"
    mkdir -p "$dir"
    "$flcgen" generate "$spec" --target verilog --latency "$latency" -o "$dir" -q
    module="$(ls "$dir"/*_flc.v)"
    top="$(basename "$module" .v)"
    write_wrapper "$module" "$dir/flc_bench_top.v"
    for device in $devices; do
      case "$device" in
        up5k) pnr=(--up5k --package sg48) ;;
        hx8k) pnr=(--hx8k --package ct256) ;;
        *) echo "bench/fpga.sh: unknown device $device" >&2; exit 2 ;;
      esac
      log="$dir/$device"
      # The module alone, for its own cells.
      synth_script "$top" "$device" "" > "$log.module.ys"
      yosys -q -l "$log.module.log" -s "$log.module.ys" "$module" >/dev/null
      lut="$(count "$log.module.log" '^SB_LUT4$')"
      ff="$(count "$log.module.log" '^SB_DFF')"
      bram="$(count "$log.module.log" '^SB_RAM40_4K')"
      mac="$(count "$log.module.log" '^SB_MAC16$')"
      synth_script flc_bench_top "$device" "$log.json" > "$log.ys"
      yosys -q -l "$log.yosys.log" -s "$log.ys" "$dir/flc_bench_top.v" "$module" >/dev/null
      best=0 cells=""
      for seed in $seeds; do
        if ! nextpnr-ice40 "${pnr[@]}" --json "$log.json" --pcf-allow-unconstrained --freq 50 --timing-allow-fail \
          --seed "$seed" --report "$log.seed$seed.report.json" -l "$log.seed$seed.nextpnr.log" -q >/dev/null 2>&1; then
          echo "| $name | iCE40 ${device^^} | $latency | $lut | $ff | $bram | $mac | place and route failed (see $log.seed$seed.nextpnr.log) | | | not met |"
          continue 2
        fi
        # The clock of the design; with DSPs the packer also times their grounded clock pins as
        # a clock of their own, whose figure is not the design's.
        fmax="$(sed -n "s/.*Max frequency for clock *'clk[^']*': \([0-9.]*\) MHz.*/\1/p" "$log.seed$seed.nextpnr.log" | tail -1)"
        cells="$(sed -n 's/.*ICESTORM_LC: *\([0-9]*\)\/ *\([0-9]*\).*/\1 of \2/p' "$log.seed$seed.nextpnr.log" | tail -1)"
        best="$(awk -v a="$best" -v b="$fmax" 'BEGIN { print (b > a ? b : a) }')"
      done
      steps="$(awk -v f="$best" 'BEGIN { printf "%.1f M", f }')"
      goal="$(awk -v f="$best" -v l="$latency" 'BEGIN { print (f >= 50 && l <= 4 ? "met" : "not met") }')"
      echo "| $name | iCE40 ${device^^} | $latency | $lut | $ff | $bram | $mac | $cells | $best | $steps | $goal |"
    done
  done
done
