# Shared settings of the figure scripts (loaded by each; dir and out are
# set by scripts/figures.sh).
set terminal pngcairo size 1200,800 font "DejaVu Sans,13" linewidth 1.5
set datafile separator ','
set grid lc rgb '#dddddd'
set key box opaque
set termoption noenhanced
c_pitch = '#1f77b4'
c_roll  = '#2ca02c'
c_yaw   = '#d62728'
c_total = '#000000'
