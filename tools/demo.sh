#!/bin/sh
# tools/demo.sh MVG OUTDIR - what `make demo` runs.
set -e
MVG=$1
OUT=${2:-build/demo}
mkdir -p "$OUT"
echo "== mvg demo: Hartley's Table 2 scene (15 views, 50 points, sigma 1 px), from uncalibrated tracks alone"
"$MVG" synth --table2 --noise 1 --seed 7 --out "$OUT/table2" >/dev/null
"$MVG" reconstruct "$OUT/table2/scene.tracks" --out "$OUT/table2"
echo "-- against the ground truth:"
"$MVG" eval "$OUT/table2/model.json" "$OUT/table2/truth.json"
HOUSE="${MVG_DATA:-../shared/data}/oxford-house"
if [ -f "$HOUSE/house.nview-corners" ]; then
  echo
  echo "== mvg demo: the Oxford house (10 real views, tracks with missing entries)"
  set +e
  "$MVG" reconstruct "$HOUSE/house.nview-corners" --out "$OUT/house"
  rc=$?
  set -e
  [ $rc -le 1 ] || exit $rc
else
  echo
  echo "== mvg demo: $HOUSE not found (set MVG_DATA): the Oxford house is skipped"
fi
echo
echo "pictures: $OUT/*/model.svg; models: $OUT/*/model.json, points.ply, COLMAP text"
