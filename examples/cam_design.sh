#!/bin/sh
# The cam drive's design for each built-in lift law: the gear ratio, the stroke and the dispenser bore
# that deliver a 6 mL dose (within 1 %) in the least time, with the dispenser's peak pressure under
# 7.5 MPa, no cavitation and no stall. For each law: the log of every evaluation, the best design as a
# complete configuration file, and the study's report (docs/dosesim.md, "Optimisation").
#
#   sh examples/cam_design.sh [OUTDIR]        (BUDGET=300 evaluations a law, DOSESIM=build/dosesim)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
dosesim=${DOSESIM:-$here/../build/dosesim}
out=${1:-cam_design}
budget=${BUDGET:-300}
mkdir -p "$out"
printf '%-10s %10s %10s %10s %12s %10s\n' law gear.ratio stroke bore duration p_disp_max
for law in poly7 poly5 cycloidal harmonic; do
    "$dosesim" optimize --drive cam --set cam.law=$law --cycles 2 \
        --vary gear.ratio=5:30 --vary plunger.stroke=0.01:0.035 --vary dispenser.bore=0.015:0.035 \
        --minimize duration --target-dose 6e-6 \
        --subject-to 'dose_error <= 0.01' --subject-to 'p_disp_max <= 7.5e6' \
        --budget "$budget" --seed 1 \
        --log "$out/$law.csv" --best "$out/$law.ini" --report "$out/$law.html" > "$out/$law.txt"
    # the best design, reproduced from its file: its last cycle is the optimum's
    "$dosesim" run --config "$out/$law.ini" --cycles 2 --json > "$out/$law.json"
    awk -v law=$law '
        /^ *gear.ratio *=/ { ratio = $3 } /^ *plunger.stroke *=/ { stroke = $3 } /^ *dispenser.bore *=/ { bore = $3 }
        /"cycle": 2/ { match($0, /"duration": [^,]*/); d = substr($0, RSTART + 12, RLENGTH - 12)
                       match($0, /"p_disp_max": [^,]*/); p = substr($0, RSTART + 14, RLENGTH - 14) }
        END { printf "%-10s %10.4f %10.5f %10.5f %10.1f ms %7.3f MPa\n", law, ratio, stroke, bore, d * 1e3, p * 1e-6 }
    ' "$out/$law.txt" "$out/$law.json"
done
echo "reports: $out/*.html"
