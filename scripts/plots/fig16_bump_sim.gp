# Fig. 16 analogue: minimum normal force over the bump, normalised by its
# static value, as a function of the (constant) speed, from the rigid-body
# simulation; with the FSA's constant-speed limit and DSM.
load 'scripts/plots/common.gp'
set output out.'/fig16_bump_sim.png'
set title "Rigid tricycle over a road bump (ODE, no suspension): minimum normal force over the pass vs speed\n(dashed: FSA v_const, the constant-speed limit; dotted: FSA DSM)"
set xlabel 'constant CG path speed, m/s'
set ylabel 'min normal force / static normal force'
set xrange [0:5]
set yrange [-0.02:1.05]
set key top right box opaque font ',12'
set arrow 1 from vc_d, graph 0 to vc_d, graph 1 nohead dt 2 lc rgb c_pitch
set arrow 2 from dsm_d, graph 0 to dsm_d, graph 1 nohead dt 3 lc rgb c_pitch
set arrow 3 from vc_s, graph 0 to vc_s, graph 1 nohead dt 2 lc rgb c_yaw
set arrow 4 from dsm_s, graph 0 to dsm_s, graph 1 nohead dt 3 lc rgb c_yaw
set label 1 sprintf('FSA v_const %.3f', vc_d) at vc_d, graph 0.42 center rotate by 90 offset -0.6,0 tc rgb c_pitch
set label 2 sprintf('FSA DSM %.3f', dsm_d) at dsm_d, graph 0.42 center rotate by 90 offset 1.3,0 tc rgb c_pitch
set label 3 sprintf('FSA v_const %.3f', vc_s) at vc_s, graph 0.42 center rotate by 90 offset -0.6,0 tc rgb c_yaw
set label 4 sprintf('FSA DSM %.3f', dsm_s) at dsm_s, graph 0.42 center rotate by 90 offset 1.3,0 tc rgb c_yaw
plot dir.'/sim_default_sweep.csv' using 1:2 with linespoints pt 7 ps 0.6 lw 2 lc rgb c_pitch title sprintf('0.1 x 0.5 m: front (lift-off %.3f m/s)', lift_d), \
     '' using 1:3 every 2 with points pt 6 ps 1.4 lc rgb c_pitch title '0.1 x 0.5 m: rear (left = right)', \
     dir.'/sim_smooth_sweep.csv' using 1:2 with linespoints pt 5 ps 0.6 lw 2 lc rgb c_yaw title sprintf('0.1 x 1.5 m: front (lift-off %.3f m/s)', lift_s), \
     '' using 1:3 every 2 with points pt 4 ps 1.4 lc rgb c_yaw title '0.1 x 1.5 m: rear (left = right)'
