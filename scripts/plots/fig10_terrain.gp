# Fig. 10 analogue: the hill-crater terrain from above (grey shading and
# 0.5 m contours) with the CG ground track coloured by the total DSM.
load 'scripts/plots/common.gp'
set terminal pngcairo size 1300,900 font "DejaVu Sans,13" linewidth 1.5 noenhanced
set datafile separator whitespace
# contour lines of the terrain into a table
set view map
unset surface
set contour base
# levels off 0 m: the terraces are at 0 and -3 m (flat up to ~1e-3 m)
set cntrparam levels incremental -2.75, 0.5, 3.25
set table dir.'/hc_contours.dat'
splot dir.'/hc_terrain.dat' using 1:2:3 with lines notitle
unset table
unset contour
set output out.'/fig10_terrain.png'
set title "Hill-crater scene from above: terrain (shading; contours every 0.5 m at ..., -0.25, 0.25, ...)\nand the CG ground track coloured by the total DSM (10 m/s = v_max: no limit below the top speed)"
set xlabel 'x (east), m'
set ylabel 'y (north), m'
set size ratio -1
set xrange [0:60]
set yrange [0:40]
set cblabel 'total DSM, m/s'
set cbrange [0:10]
set palette defined (0 '#7f0000', 2.5 '#d7301f', 5 '#fc8d59', 7.5 '#fdd49e', 10 '#2b8cbe')
zlo = -3.0
zhi = 3.0
shade(z) = int(110 + 130 * ((z < zlo ? zlo : z > zhi ? zhi : z) - zlo) / (zhi - zlo))
set key top right box opaque
set label 1 'hill (17, 28)' at 17, 30.5 center front
set label 2 'crater' at 43.5, 33 center front
set label 3 'bank (44.9 deg)' at 45, 9.5 center front
set label 4 'start' at 4, 35 center front
set label 5 'end' at 33.5, 3.5 center front
plot dir.'/hc_terrain.dat' using 1:2:(shade($3)):(shade($3)):(shade($3)) with rgbimage notitle, \
     dir.'/hc_contours.dat' using 1:2 with lines lc rgb '#555555' lw 0.6 notitle, \
     dir.'/hc_track.dat' using 1:2:3 with lines lw 6 lc palette title 'CG ground track (colour: total DSM)', \
     dir.'/hc_ssm0.dat' using 1:2 with points pt 2 ps 1.2 lc rgb 'black' title 'SSM = 0 (cannot stand)', \
     '+' using (17):(28) every ::0::0 with points pt 7 ps 1.5 lc rgb 'black' title 'hilltop'
