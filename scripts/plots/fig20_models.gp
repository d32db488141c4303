# The quasi-3D model (the paper's planes) against the exact 3-D rigid-body
# model (issue #7) along the hill-crater path: total DSM (top) and SSM
# (bottom); the exact model with the paper's 4-sided circumscribed friction
# pyramid and with the conservative inscribed 8-sided one.
load 'scripts/plots/common.gp'
set terminal pngcairo size 1300,1000 font "DejaVu Sans,13" linewidth 1.5 noenhanced
set output out.'/fig20_models.png'
set multiplot layout 2,1 title "Quasi-3D vs exact 3-D FSA along the hill-crater path (default vehicle, v_max = 40 m/s)"
set xrange [0:s_end]
set key inside left bottom box opaque font ",11" spacing 0.9
set lmargin at screen 0.07
set rmargin at screen 0.98
set datafile separator ','
set ylabel 'DSM, m/s'
set yrange [0:*]
unset xlabel
# columns of --model both: 11 dsm, 15 ssm (quasi3d), 18 dsm_exact3d, 19 ssm_exact3d
plot dir.'/models_c4.csv' using 1:11 with lines lw 2 lc rgb c_total title 'quasi-3D (the paper)', \
     '' using 1:18 with lines lw 2 dt 2 lc rgb c_roll title 'exact 3-D, circumscribed 4-sided pyramid', \
     dir.'/models_i8.csv' using 1:18 with lines lw 2 lc rgb c_pitch title 'exact 3-D, inscribed 8-sided pyramid'
set ylabel 'SSM, m/s²'
set xlabel 's (3-D arc length of the CG path), m'
set yrange [0:*]
plot dir.'/models_c4.csv' using 1:15 with lines lw 2 lc rgb c_total title 'quasi-3D (the paper)', \
     '' using 1:19 with lines lw 2 dt 2 lc rgb c_roll title 'exact 3-D, circumscribed 4-sided pyramid', \
     dir.'/models_i8.csv' using 1:19 with lines lw 2 lc rgb c_pitch title 'exact 3-D, inscribed 8-sided pyramid'
unset multiplot
