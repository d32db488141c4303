# Fig. 11 analogue: the FSA of each plane and their intersection at the
# hilltop (s = s_top), in the (sdd, sd^2) plane.
load 'scripts/plots/common.gp'
set datafile separator whitespace
set output out.'/fig11_fsa_hilltop.png'
set title sprintf("FSA at the hilltop of the hill-crater path (s = %.2f m)\nbox: sd² <= v_max² = 100, |sdd| <= 2 g0; the roll plane's FSA is the whole box here", s_top)
set xlabel 'path acceleration sdd, m/s²'
set ylabel 'squared path speed sd², m²/s²'
set xrange [-21:21]
set yrange [0:110]
set key top left
set style fill transparent solid 0.25 noborder
plot dir.'/hc_fsa_top.dat' index 3 using 1:2 with filledcurves closed lc rgb '#888888' title 'total (intersection)', \
     '' index 1 using 1:2 with lines lw 3 dt 3 lc rgb c_roll title 'roll plane', \
     '' index 2 using 1:2 with lines lw 3 dt 2 lc rgb c_yaw title 'yaw plane', \
     '' index 0 using 1:2 with lines lw 7 lc rgb c_pitch title 'pitch plane', \
     '' index 3 using 1:2 with lines lw 1.5 lc rgb c_total title 'total boundary'
