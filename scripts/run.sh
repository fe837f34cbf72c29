#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs the free fall of the 20-degree wedge
# (cases/wedge_drop_half.toml, the paper's validation wedge on the half domain: 4.6842 kg/m,
# 5.5 m/s at first contact, about 100 s on 2 cores) and analyzes it: a_zmax, t*, z*, v_z* and
# kappa beside von Karman's momentum theory (eq (1) with the paper's gamma), and two figures in
# runs/wedge_drop_half/analysis/: fig3a_az_history.png (a_z(t), its LOWESS curve, eq (1)'s a_zmax
# and t*) and peak_field_wedge_drop_half.png (the water and the pressure at the a_z peak).
# With arguments it runs `plunge` with them instead: scripts/run.sh run cases/default.toml
# (the dam break, the built-in default case of `plunge run`).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh"
cd "$root"
export OMP_PROC_BIND=${OMP_PROC_BIND:-spread} OMP_PLACES=${OMP_PLACES:-threads}
plunge=${PLUNGE_BUILD_DIR:-$root/build}/plunge
if [ $# -gt 0 ]; then exec "$plunge" "$@"; fi
"$plunge" run cases/wedge_drop_half.toml -o runs/wedge_drop_half
"$plunge" analyze runs/wedge_drop_half -o runs/wedge_drop_half/analysis
