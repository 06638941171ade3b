#!/usr/bin/env bash
# Regenerates the pictures under docs/ from the current code, with the
# release binary: docs/table1_alpha1_dx3_contours.png, the README's and
# docs/paper.md's contour map of the paper's Table 1 case α₁ = 1°, Δx = 3
# (a 29 × 25 sweep, about 10 s on two CPU cores). Not run by CI: run it
# after a change to the plots or the model and commit the picture.
#
#   bash launch_scripts/docs_pictures.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
cargo build --release -p formation_drag_ros --bin formation-drag
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The command docs/paper.md prints under the picture.
target/release/formation-drag sweep config/scenes/table1_alpha1_dx3.yaml \
    --param dy --from 5 --to 12 --steps 29 \
    --param2 dz --from2 -1.7 --to2 1.3 --steps2 25 --out "$tmp"
cp "$tmp/sweep.png" docs/table1_alpha1_dx3_contours.png
echo "wrote docs/table1_alpha1_dx3_contours.png"
