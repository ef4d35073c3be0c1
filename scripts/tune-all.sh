#!/usr/bin/env bash
# Regenerate every measured subject's best configuration: `caster tune
# --subject NAME --write` for each (settings/<subject>.best.toml and
# docs/tuning/<subject>.md), then the engines table that shows them
# (docs/engines-table.md). Needs every subject installed, as .ci/run does:
#
#   eval "$(scripts/install-mujoco.sh --env)"; scripts/install-pybullet.sh
#   scripts/install-dart.sh; scripts/install-drake.sh; scripts/install-avian.sh
#   scripts/tune-all.sh            # or: scripts/tune-all.sh bullet dart
#
# Takes a few hours on two cores (docs/engines.md, "Defaults and best", has
# each search's cost); each search's trials stream to its log under
# target/tune/.
set -euo pipefail
cd "$(dirname "$0")/.."
subjects=("$@")
if [[ ${#subjects[@]} == 0 ]]; then
  subjects=(mujoco rapier-urdf-f32 rapier-impulse-joints avian bullet dart drake)
fi
eval "$(scripts/install-mujoco.sh --env)"
cargo build --release --features mujoco -p caster-cli
mkdir -p target/tune
for s in "${subjects[@]}"; do
  echo "== tuning $s (log: target/tune/$s.log)"
  target/release/caster tune --subject "$s" --write | tee "target/tune/$s.log"
done
target/release/caster validate --engines-table docs/engines-table.md > target/tune/validate.log
echo "== docs/engines-table.md regenerated"
