#!/usr/bin/env bash
# Plots a teleop-slave run from its CSV log (--log) with gnuplot:
#   vehicle_speed_and_controls.png  speed, throttle, brake (the emergency brake flag on its
#                                   own axis), steering and the IMU's vertical specific force
#                                   against time; each stop marked with its cause
#   vehicle_path.png                the x-y path with the scenario's obstacles and bumps
# Usage: deploy/plot-vehicle.sh SLAVE_CSV SCENARIO_YAML OUT_DIR
# Without gnuplot it says so in one line and exits 0: the run's CSV and summaries stand alone.
# The path is dead reckoning from what the slave measures (its wheel-speed estimate and the
# IMU's yaw rate), from the scenario's start pose: what a real vehicle's log gives, not the
# simulator's truth. The obstacles are read from the scenario's one-line entries
# (obstacle_N: {shape: ...}, bump_N: {...}), as the shipped scenarios write them.
set -euo pipefail
if [[ $# -ne 3 ]]; then
  echo "usage: $0 SLAVE_CSV SCENARIO_YAML OUT_DIR" >&2
  exit 2
fi
csv=$1 scenario=$2 out=$3
for file in "$csv" "$scenario"; do
  [[ -r $file ]] || { echo "$0: cannot read $file" >&2; exit 2; }
done
if ! command -v gnuplot > /dev/null; then
  echo "$0: gnuplot is not installed (Debian package gnuplot-nox): vehicle plots skipped"
  exit 0
fi
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Column numbers by name from the CSV header.
col() {
  head -n 1 "$csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1
}
t=$(col t_s) v=$(col speed_mps) thr=$(col applied_throttle_fraction) brk=$(col brake_fraction)
steer=$(col SteeringFeedback.road_wheel_angle_rad) wz=$(col ImuAngularRate.w_z_radps)
fz=$(col ImuSpecificForce.f_z_mps2) cause=$(col stop_cause) ebrake=$(col BrakeCommand.emergency_brake)
for c in t v thr brk steer wz fz cause ebrake; do
  [[ -n ${!c} ]] || { echo "$0: $csv lacks a column ($c)" >&2; exit 2; }
done

# The start pose: start: {x_m: X, y_m: Y, yaw_deg: A}.
read -r x0 y0 yaw0 < <(awk '/^start:/ {
    s = $0; gsub(/[{},]/, " ", s); n = split(s, f, " ");
    for (i = 1; i < n; ++i) { if (f[i] == "x_m:") x = f[i+1]; if (f[i] == "y_m:") y = f[i+1];
                              if (f[i] == "yaw_deg:") a = f[i+1]; }
    print x, y, a }' "$scenario")

# Dead reckoning: x += v cos(yaw) dt, y += v sin(yaw) dt, yaw += w_z dt.
awk -F, -v t="$t" -v v="$v" -v wz="$wz" -v x="${x0:-0}" -v y="${y0:-0}" -v a="${yaw0:-0}" '
  NR == 1 { yaw = a * 3.141592653589793 / 180; next }
  { if (NR > 2) { dt = $t - tp; x += $v * cos(yaw) * dt; y += $v * sin(yaw) * dt;
                  yaw += $wz * dt }
    tp = $t; print x, y }' "$csv" > "$work/path.dat"

# Obstacles as polylines (one block per obstacle), bumps as their crest lines.
awk -v world="$work/world.dat" -v bumps="$work/bumps.dat" '
  function num(key,   i) { for (i = 1; i < n; ++i) if (f[i] == key) return f[i+1]; return "" }
  function pair(key,   i) { for (i = 1; i < n; ++i) if (f[i] == key) { px = f[i+1]; py = f[i+2] } }
  /^ *(obstacle|bump)_[0-9]+: *\{/ {
    s = $0; gsub(/[{}\[\],]/, " ", s); n = split(s, f, " ");
    if ($0 ~ /bump_/) { pair("from_m:"); print px, py > bumps; pair("to_m:");
                        print px, py > bumps; print "" > bumps; next }
    shape = num("shape:");
    if (shape == "segment") { pair("from_m:"); print px, py > world; pair("to_m:");
                              print px, py > world }
    else if (shape == "circle") { pair("center_m:"); r = num("radius_m:");
      for (k = 0; k <= 24; ++k) print px + r * cos(k * 6.283185 / 24), py + r * sin(k * 6.283185 / 24) > world }
    else if (shape == "box") { pair("center_m:"); cx = px; cy = py; pair("half_extents_m:");
      c = cos(num("yaw_deg:") * 3.141592653589793 / 180); s2 = sin(num("yaw_deg:") * 3.141592653589793 / 180);
      split("1 -1 -1 1 1", sx, " "); split("1 1 -1 -1 1", sy, " ");
      for (k = 1; k <= 5; ++k) print cx + c * sx[k] * px - s2 * sy[k] * py, cy + s2 * sx[k] * px + c * sy[k] * py > world }
    print "" > world }' "$scenario"
touch "$work/world.dat" "$work/bumps.dat"

# Each stop (stop_cause leaving none, or changing) as a red line with its cause on every panel.
awk -F, -v t="$t" -v c="$cause" '
  NR > 1 && $c != previous { if ($c != "none")
      printf "set arrow from %s, graph 0 to %s, graph 1 nohead front dt 2 lw 1.5 lc rgb \"red\"\n" \
             "set label \"stop: %s\" at %s, graph 0.95 left offset 0.5,0 front tc rgb \"red\"\n",
             $t, $t, $c, $t
    previous = $c }' "$csv" > "$work/stops.gp"

gnuplot <<GNUPLOT
set datafile separator ','
set terminal pngcairo noenhanced size 1200,1200
set output '$out/vehicle_speed_and_controls.png'
set multiplot layout 4,1 title 'teleop-slave: speed and controls'
set grid
set key outside right
# The same plot area on every panel, whatever the length of its key, so that times line up.
set lmargin at screen 0.08
set rmargin at screen 0.72
load '$work/stops.gp'
set xlabel 'time (s)'
set ylabel 'speed (m/s)'
plot '$csv' using $t:$v with lines lw 2 title 'speed (wheel speeds)'
set ylabel 'fraction'
set yrange [-0.05:1.05]
set y2range [-0.1:1.1]
set y2tics ('0' 0, '1' 1)
set y2label 'emergency brake'
set ytics nomirror
plot '$csv' using $t:$thr with lines lw 2 title 'throttle applied', \
     '$csv' using $t:$brk with lines lw 2 title 'brake', \
     '$csv' using $t:$ebrake axes x1y2 with steps lc rgb 'gray40' title 'emergency brake (right)'
unset y2tics
unset y2label
set ytics mirror
set autoscale y
set ylabel 'road-wheel angle (deg)'
plot '$csv' using $t:(\$$steer*180/pi) with lines lw 2 title 'steering (measured)'
set ylabel 'specific force z (m/s^2; a bump: the swing around g)'
plot '$csv' using $t:$fz with lines lw 1 title 'IMU, vertical'
unset multiplot
set datafile separator whitespace
set terminal pngcairo noenhanced size 900,1000
set output '$out/vehicle_path.png'
unset arrow
unset label
unset lmargin
unset rmargin
set title 'teleop-slave: path (dead reckoning from wheel speeds and yaw rate) and the world'
set xlabel 'x east (m)'
set ylabel 'y north (m)'
set size ratio -1
set grid
plot '$work/world.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'obstacles', \
     '$work/bumps.dat' using 1:2 with lines lw 6 lc rgb 'orange' title 'bumps', \
     '$work/path.dat' using 1:2 with lines lw 2 lc rgb 'blue' title 'vehicle (rear axle)'
GNUPLOT
