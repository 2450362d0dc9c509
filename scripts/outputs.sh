#!/usr/bin/env bash
# Writes every user-visible output of a `dyngen` binary into a folder, for byte-identity checks
# across a refactoring: `generate` with each setting and `print` (text, LaTeX) for every file in
# robots/, `generate`, `print` and `eval` for the published chains of ../shared/urdf/, `--fma`
# variants, and the help and error texts of every subcommand.
#
# usage: scripts/outputs.sh PATH/TO/dyngen OUT_DIR
#   then: diff -r OUT_DIR_BEFORE OUT_DIR_AFTER
set -uo pipefail
exe=${1:?usage: outputs.sh PATH/TO/dyngen OUT_DIR}
out=${2:?usage: outputs.sh PATH/TO/dyngen OUT_DIR}
here=$(cd "$(dirname "$0")/.." && pwd)
urdf="$here/../shared/urdf"
mkdir -p "$out"
cd "$here"

run() { # name, args...
  local name=$1; shift
  "$exe" "$@" >"$out/$name.out" 2>"$out/$name.err"
  echo "exit $?" >>"$out/$name.err"
}

for f in robots/*.yaml; do
  r=$(basename "$f" .yaml)
  run "$r.gen.runtime" generate "$f" --runtime
  run "$r.gen.f32" generate "$f" --scalar f32
  run "$r.gen.generic" generate "$f" --scalar generic
  run "$r.gen.libm" generate "$f" --libm --runtime
  run "$r.print.text" print "$f"
  run "$r.print.latex" print "$f" --format latex
done
for r in puma560 panda planar2 stanford; do
  run "$r.gen.fma" generate "robots/$r.yaml" --fma
done

while read -r f tip root; do
  args=("$urdf/$f" --tip "$tip"); [ -n "${root:-}" ] && args+=(--root "$root")
  name="${f%.urdf}.$tip"
  run "$name.gen" generate "${args[@]}"
  run "$name.print" print "${args[@]}"
  n=$("$exe" eval "${args[@]}" --q 0 2>&1 | grep -o 'has [0-9]* joints' | grep -o '[0-9]*' | head -1)
  q=$(printf '0.3%.0s,' $(seq 1 "${n:-1}")); q=${q%,}
  run "$name.eval" eval "${args[@]}" --q "$q" --qd "$q" --qdd "$q"
done <<'LIST'
pr2.urdf r_gripper_palm_link
pr2.urdf l_gripper_palm_link torso_lift_link
tiago.urdf arm_tool_link
tiago.urdf arm_tool_link torso_lift_link
romeo_small.urdf l_wrist
romeo_small.urdf r_sole
icub_reduced.urdf l_hand chest
icub_reduced.urdf r_sole
allegro_right_hand.urdf link_3.0_tip
allegro_right_hand.urdf link_15.0_tip
solo12.urdf FL_FOOT
solo12.urdf HR_FOOT
ur5_gripper.urdf tool0
bluevolta_bravo7_gripper.urdf bravo_finger_jaws_base_link
LIST

for c in "" print eval excite identify generate simulate; do
  run "help.$c" $c --help
done
run "err.noargs" generate
run "err.nofile" print robots/nonexistent.yaml
run "err.badflag" generate robots/planar2.yaml --scalar f16
run "err.module" generate robots/planar2.yaml --module "9x"
run "eval.planar2" eval robots/planar2.yaml --q 0.1,0.2 --qd 0,1 --qdd 1,0 --set a1=1 --set a2=1 \
  --set l1=0.5 --set l2=0.5 --set m1=1 --set m2=1 --set I1=0.1 --set I2=0.1 --set g=9.81
run "eval.puma" eval robots/puma560.yaml --q 0.1,0.2,0.3,0.4,0.5,0.6 --qd 1,1,1,1,1,1 --qdd 1,0,1,0,1,0
ls "$out" | wc -l
