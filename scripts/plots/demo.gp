# make demo's picture: the bundled drive replayed through the governor.
# Top: the hill-crater terrain from above with the CG track coloured by
# the replayed cap; bottom: the cap over time, each tick's point coloured
# by its reason. dir (data) and png (output) are set by scripts/demo.sh.
load 'scripts/plots/common.gp'
set terminal pngcairo size 1300,1250 font "DejaVu Sans,13" linewidth 1.5 noenhanced
set datafile separator whitespace
load dir.'/demo_vars.gp'
set output png
set multiplot layout 2,1 title "fsa-replay of data/hill-crater/drive.lcmlog (data/governor.ini): the governor's speed cap"
set title "terrain (shading, -3 .. 3 m) and the CG track coloured by the replayed cap"
set xlabel 'x (east), m'
set ylabel 'y (north), m'
set size ratio -1
set xrange [0:60]
set yrange [0:40]
set cblabel 'cap, m/s'
set cbrange [0:10]
set palette defined (0 '#7f0000', 2.5 '#d7301f', 5 '#fc8d59', 7.5 '#fdd49e', 10 '#2b8cbe')
zlo = -3.0
zhi = 3.0
shade(z) = int(110 + 130 * ((z < zlo ? zlo : z > zhi ? zhi : z) - zlo) / (zhi - zlo))
set key top right box opaque
plot dir.'/hc_terrain.dat' using 1:2:(shade($3)):(shade($3)):(shade($3)) with rgbimage notitle, \
     dir.'/demo_track.dat' using 1:2:3 with lines lw 6 lc palette title 'CG track (colour: cap)'
set size noratio
unset colorbox
set title "the cap over time; each tick's point coloured by the reason the cap is what it is"
set xlabel 't, s'
set ylabel 'cap, m/s'
set autoscale x
set yrange [-0.3:10.8]
set key outside right top box opaque
colours = "#000000 #1f77b4 #2ca02c #9467bd #d62728 #8c564b #e377c2 #ff7f0e #bcbd22 #17becf #7f7f7f #aec7e8"
plot dir.'/demo_track.dat' using 4:3 with lines lc rgb '#999999' lw 1 title 'cap', \
     for [r in reasons] dir.'/demo_track.dat' using 4:($5 == r + 0 ? $3 : 1/0) with points pt 7 ps 0.6 \
         lc rgb word(colours, r + 1) title value('name'.r)
unset multiplot
