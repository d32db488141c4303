# Finite wheels: the FSA's constant-speed limit (min over the path, away
# from kinks) and the simulated crest lift-off of rigid ball wheels (ODE),
# against the wheel radius, for both road bumps (scripts/wheels.sh).
load 'scripts/plots/common.gp'
set output out.'/fig21_wheels.png'
set title "Lift-off over a road bump vs wheel radius: FSA v_const (lines) and rigid-body simulation with ball wheels (points)\n(hollow: the simulated lift-off anywhere, the impact at the bump's toe included)"
set xlabel 'wheel radius r, m'
set ylabel 'speed, m/s'
set xrange [-0.02:0.32]
set yrange [0:5]
set key top left box opaque font ',12'
plot dir.'/wheels.csv' using ($1 == 0.5 ? $2 : NaN):4 every ::1 with linespoints lw 2 pt 7 lc rgb c_pitch title '0.1 x 0.5 m: FSA v_const (no kink)', \
     '' using ($1 == 0.5 ? $2 : NaN):6 every ::1 with points pt 9 ps 2 lc rgb c_pitch title '0.1 x 0.5 m: sim, crest', \
     '' using ($1 == 0.5 ? $2 : NaN):8 every ::1 with points pt 8 ps 2 lc rgb c_pitch title '0.1 x 0.5 m: sim, anywhere', \
     '' using ($1 == 1.5 ? $2 : NaN):4 every ::1 with linespoints lw 2 pt 5 lc rgb c_yaw title '0.1 x 1.5 m: FSA v_const (no kink)', \
     '' using ($1 == 1.5 ? $2 : NaN):6 every ::1 with points pt 13 ps 2 lc rgb c_yaw title '0.1 x 1.5 m: sim, crest', \
     '' using ($1 == 1.5 ? $2 : NaN):8 every ::1 with points pt 12 ps 2 lc rgb c_yaw title '0.1 x 1.5 m: sim, anywhere'
