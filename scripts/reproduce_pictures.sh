#!/usr/bin/env bash
# The paper's pictures as ready figures, from the four SPH runs of `scripts/reproduce.sh fig3`
# (out/reproduce/fig3/<w>w/: streams and series; made first when missing):
#   fig2: three Fig. 2 panels, 0.4, 0.8 and 1.6 w_c (the paper's well below, below and above
#         w_c), at the same phase of the field (the last phase all three runs reach), the SPH
#         field with flow lines in the chain's frame -> out/reproduce/fig2/fig2.png
#   fig3: theta(t) of the four runs on one chart with theta_c and pi/4, from their series
#         -> out/reproduce/fig3/fig3.png (+ fig3.csv, the chart's series)
#   fig4: the five Fig. 4 frames A-E of the 1.6 w_c run as a strip: A and B before the
#         breakup (a quarter and 60 % of the way to it), C the last sample with the chain
#         whole, D the first sample of the breakup, E a tenth of a field rotation later
#         -> out/reproduce/fig4/fig4.png
# Usage: scripts/reproduce_pictures.sh fig2|fig3|fig4 [RUNS_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
figure="${1:-}"
runs="${2:-out/reproduce/fig3}"
case "$figure" in fig2 | fig3 | fig4) ;; *)
  echo "usage: scripts/reproduce_pictures.sh fig2|fig3|fig4 [RUNS_DIR]" >&2
  exit 2
  ;;
esac
bin=build/app/magchain
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
case "$figure" in fig2) needed="0.4 0.8 1.6" ;; fig3) needed="0.4 0.8 1.6 3.2" ;; fig4) needed="1.6" ;; esac
for w in $needed; do
  if [ ! -f "$runs/${w}w/summary.json" ]; then
    echo "$runs/${w}w: no run; running scripts/reproduce.sh fig3 first (about 30 minutes on 2 cores)" >&2
    bash scripts/reproduce.sh fig3
    break
  fi
done
[ -x "$bin" ] || bash scripts/build.sh >/dev/null

# The field's phase psi = omega t of a run's last sample, and t of a phase.
omega_of() { "$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["omega"])' "$1/summary.json"; }

case "$figure" in
fig2)
  out=out/reproduce/fig2
  mkdir -p "$out"
  psi=$("$py" - "$runs" <<'PY'
import csv, json, sys
runs = sys.argv[1]
last = []
for w in ("0.4", "0.8", "1.6"):
    s = json.load(open(f"{runs}/{w}w/summary.json"))
    last.append(s["omega"] * s["t"])
print(min(last))
PY
)
  inputs=()
  for w in 0.4 0.8 1.6; do
    t=$("$py" -c 'import sys; print(float(sys.argv[1]) / float(sys.argv[2]))' "$psi" "$(omega_of "$runs/${w}w")")
    rm -rf "$out/${w}w"
    "$bin" play "$runs/${w}w/run.mcs" --out "$out/${w}w" --time "$t" --size 1200x900 \
      --set render.flow_lines=true --set render.overlay.time=false --set render.overlay.omega=false \
      --set render.overlay.angle=false --set render.overlay.fragments=false \
      --set render.overlay.speed=false --set render.overlay.plot=false >/dev/null
    inputs+=(-i "$(ls "$out/${w}w"/frame_*.png | head -1)")
  done
  ffmpeg -loglevel error -y "${inputs[@]}" -filter_complex \
    "[0]drawtext=fontfile=$font:text='0.4 w_c':x=20:y=h-60:fontsize=40:fontcolor=white[a];[1]drawtext=fontfile=$font:text='0.8 w_c':x=20:y=h-60:fontsize=40:fontcolor=white[b];[2]drawtext=fontfile=$font:text='1.6 w_c':x=20:y=h-60:fontsize=40:fontcolor=white[c];[a][b][c]hstack=inputs=3" \
    "$out/fig2.png"
  echo "fig2: $out/fig2.png (field phase $("$py" -c 'import math,sys; print(round(math.degrees(float(sys.argv[1])), 1))' "$psi") deg in all three panels)"
  ;;
fig3)
  out=out/reproduce/fig3
  mkdir -p "$out"
  "$py" - "$runs" "$out/fig3.csv" <<'PY'
import csv, math, sys
runs, dest = sys.argv[1], sys.argv[2]
deg = 180 / math.pi
tmax = 0
with open(dest, "w") as f:
    f.write("# theta(t) of the N = 7 SPH runs (scripts/reproduce.sh fig3), drawn while the chain is whole\n")
    f.write("series,style,x,y,y_low,y_high\n")
    for w in ("0.4", "0.8", "1.6", "3.2"):
        for r in csv.DictReader(open(f"{runs}/{w}w/series.csv")):
            t = float(r["t"])
            tmax = max(tmax, t)
            th = float(r["central_angle"] or "nan")  # empty: undefined (the chain broken)
            whole = r["fragments"] == "1" and math.isfinite(th)
            f.write(f"{w} w_c,line,{t},{deg * abs(th) if whole else 'nan'},,\n")
    for label, y in (("theta_c", math.degrees(math.acos(1 / math.sqrt(3)))), ("pi/4", 45.0)):
        f.write(f"{label},line,0,{y},,\n{label},line,{tmax},{y},,\n")
PY
  "$bin" chart "$out/fig3.csv" --plot "$out/fig3.png" --plot-size 2400x1500 \
    --title "Fig. 3: central angle of the N = 7 chain (SPH, 20 x 8 x 20 at dx = a/2)" \
    --x-label "t" --y-label "theta [deg]" --y-top 70
  echo "fig3: $out/fig3.png, its series in $out/fig3.csv"
  ;;
fig4)
  out=out/reproduce/fig4
  mkdir -p "$out"
  run="$runs/1.6w"
  mapfile -t times < <("$py" - "$run" <<'PY'
import csv, json, math, sys
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
if not s["broke"]:
    sys.exit("the 1.6 w_c run did not break: no Fig. 4")
rows = list(csv.DictReader(open(run + "/series.csv")))
tb = s["first_breakup_time"]
before = [float(r["t"]) for r in rows if float(r["t"]) < tb]
after = [float(r["t"]) for r in rows if float(r["t"]) >= tb]
period = 2 * math.pi / s["omega"]
for t in (0.25 * tb, 0.6 * tb, before[-1], after[0], after[0] + 0.1 * period):
    print(t)
PY
)
  inputs=()
  filters=""
  labels=(A B C D E)
  for k in 0 1 2 3 4; do
    rm -rf "$out/${labels[$k]}"
    "$bin" play "$run/run.mcs" --out "$out/${labels[$k]}" --time "${times[$k]}" --view fig4 --size 900x900 \
      --no-overlay >/dev/null
    inputs+=(-i "$(ls "$out/${labels[$k]}"/frame_*.png | head -1)")
    filters+="[$k]drawtext=fontfile=$font:text='${labels[$k]}  t = $(printf %.0f "${times[$k]}")':x=30:y=30:fontsize=44:fontcolor=black[p$k];"
  done
  ffmpeg -loglevel error -y "${inputs[@]}" -filter_complex "${filters}[p0][p1][p2][p3][p4]hstack=inputs=5" "$out/fig4.png"
  echo "fig4: $out/fig4.png (A-E at t = ${times[*]})"
  ;;
esac
