# Fig. 13 analogue: DSM (top) and SSM (bottom) of each plane and of the
# vehicle along the hill-crater path. Marks: the hilltop (s_top), the
# crater U-turn (s_turn0..s_turn1), the bank (SSM = 0, s_bank0..s_bank1).
load 'scripts/plots/common.gp'
set terminal pngcairo size 1300,1000 font "DejaVu Sans,13" linewidth 1.5 noenhanced
set output out.'/fig13_margins.png'
set multiplot layout 2,1 title "Stability margins along the hill-crater path (default vehicle, v_max = 10 m/s)"
set xrange [0:s_end]
set key inside left bottom box opaque font ",11" spacing 0.9
set lmargin at screen 0.07
set rmargin at screen 0.98
marks = sprintf("set arrow 1 from %g, graph 0 to %g, graph 1 nohead dt 2 lc rgb '#666666'; \
  set label 1 'hilltop' at %g, graph 0.95 center front; \
  set object 2 rect from %g, graph 0 to %g, graph 1 fc rgb '#f4e1c1' fs solid 0.5 noborder behind; \
  set label 2 'crater U-turn' at %g, graph 0.95 center front; \
  set object 3 rect from %g, graph 0 to %g, graph 1 fc rgb '#f0c0c0' fs solid 0.5 noborder behind; \
  set label 3 'bank' at %g, graph 0.95 center front", \
  s_top, s_top, s_top, s_turn0, s_turn1, 0.5 * (s_turn0 + s_turn1), s_bank0, s_bank1, 0.5 * (s_bank0 + s_bank1))
eval marks
set ylabel 'DSM, m/s'
set yrange [0:14]
unset xlabel
plot dir.'/hc.csv' using 1:8 with lines lw 2 lc rgb c_pitch title 'pitch', \
     dir.'/hc_vmax40.csv' using 1:8 with lines lw 1 lc rgb c_pitch title 'pitch, v_max = 40 m/s', \
     dir.'/hc.csv' using 1:9 with lines lw 2 dt 3 lc rgb c_roll title 'roll', \
     '' using 1:10 with lines lw 2 dt 2 lc rgb c_yaw title 'yaw', \
     '' using 1:11 with lines lw 1.2 lc rgb c_total title 'total'
set ylabel 'SSM, m/s²'
set xlabel 's (3-D arc length of the CG path), m'
set yrange [0:10]
# roll: 'inf' everywhere (the roll plane does not bound sdd at rest)
plot dir.'/hc.csv' using 1:12 with lines lw 2 lc rgb c_pitch title 'pitch', \
     '' using 1:14 with lines lw 2 dt 2 lc rgb c_yaw title 'yaw', \
     '' using 1:15 with lines lw 1.2 lc rgb c_total title 'total', \
     NaN with lines lw 2 dt 3 lc rgb c_roll title 'roll: unbounded (inf)'
unset multiplot
