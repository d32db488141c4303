# Fig. 15 analogue: DSM and constant-speed limit v_const along the
# road-bump path, for the default bump (top) and the smoother one
# (bottom), with the simulated front-wheel lift-off speed.
load 'scripts/plots/common.gp'
set terminal pngcairo size 1200,1000 font "DejaVu Sans,13" linewidth 1.5 noenhanced
set output out.'/fig15_bump_dsm.png'
set multiplot layout 2,1 title "DSM along the road-bump path (CG x; bump centred at x = 0)"
set xrange [-2:2]
set key top center horizontal maxrows 2 box opaque width -2 font ',12'
set y2label 'terrain height at that x, m'
set y2tics
set ytics nomirror
set ylabel 'speed, m/s'
set yrange [0:13.5]
set ytics 0, 2, 10
set arrow 1 from -0.8, graph 0 to -0.8, graph 1 nohead dt 3 lc rgb '#888888'
set arrow 2 from 0.8, graph 0 to 0.8, graph 1 nohead dt 3 lc rgb '#888888'
set label 1 'front wheel on the crest' at -0.8, graph 0.62 right offset -0.5,0
set label 2 'rear wheels on the crest' at 0.8, graph 0.62 left offset 0.5,0
set title 'bump 0.1 m x 0.5 m'
set y2range [0:0.5]
set y2tics 0, 0.05, 0.2
unset xlabel
plot dir.'/rb_default.csv' using 2:11 with lines lw 2 lc rgb c_total title 'DSM (total)', \
     '' using 2:21 with lines lw 2 dt 2 lc rgb c_yaw title 'v_const (sdd = 0)', \
     lift_d with lines lw 1.5 dt 4 lc rgb '#9467bd' title sprintf('simulated front lift-off %.3f m/s', lift_d), \
     0.05 * (1 + cos(2 * pi * x / 0.5)) * (abs(x) < 0.25) axes x1y2 with filledcurves y=0 lc rgb '#bbbbbb' fs transparent solid 0.4 title 'bump profile z(x)'
set title 'bump 0.1 m x 1.5 m'
set xlabel 'CG x, m'
plot dir.'/rb_smooth.csv' using 2:11 with lines lw 2 lc rgb c_total title 'DSM (total)', \
     '' using 2:21 with lines lw 2 dt 2 lc rgb c_yaw title 'v_const (sdd = 0)', \
     lift_s with lines lw 1.5 dt 4 lc rgb '#9467bd' title sprintf('simulated front lift-off %.3f m/s', lift_s), \
     0.05 * (1 + cos(2 * pi * x / 1.5)) * (abs(x) < 0.75) axes x1y2 with filledcurves y=0 lc rgb '#bbbbbb' fs transparent solid 0.4 title 'bump profile z(x)'
unset multiplot
