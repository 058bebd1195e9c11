# Success against tracking noise, for bench/robustness.sh:
#   gnuplot -e "data='points.dat'; out='robustness.png'; at='5 % dropouts, 1 % outliers; 96 demos'" bench/robustness.gp
# data: two blocks (index 0: symmetric spin off, index 1: on), columns
# noise_mm ours task_pred final_state limit_ours limit_task_pred limit_final_state.
set terminal pngcairo size 1200,520 font "DejaVu Sans,12" linewidth 1.5
set output out
set datafile missing "nan"
set multiplot layout 1,2 title sprintf("Goal recognition success against tracking noise (%s)", at) font ",13"
set xlabel "position noise (mm, per axis)"
set ylabel "success (recognized goal = true goal)"
set xrange [-0.5:15.5]
set yrange [0:1.05]
set xtics (0, 2, 5, 10, 15)
set ytics 0.1
set grid ytics lc rgb "#dddddd"
set key right center box opaque font ",11" spacing 1.1
# The limits are wide pale bands behind the measured lines, which often lie on them.
set style line 1 lc rgb "#1f77b4" lw 2.5 pt 7 ps 1.2
set style line 2 lc rgb "#2ca02c" lw 2 pt 5 ps 1.1
set style line 3 lc rgb "#d62728" lw 2 pt 9 ps 1.2
set style line 4 lc rgb "#801f77b4" lw 9
set style line 5 lc rgb "#a02ca02c" lw 9
set style line 6 lc rgb "#a0d62728" lw 9
do for [i=0:1] {
  set title (i == 0 ? "symmetric spin off" : "symmetric spin on (can and bowl turned at random every frame)")
  plot data index i using 1:5 with lines ls 4 title "limit: ours (exact costs, true segments)", \
       ""   index i using 1:6 with lines ls 5 title "limit: task predicates", \
       ""   index i using 1:7 with lines ls 6 title "limit: final state", \
       ""   index i using 1:2 with linespoints ls 1 title "ours", \
       ""   index i using 1:3 with linespoints ls 2 title "task predicates", \
       ""   index i using 1:4 with linespoints ls 3 title "final state"
}
unset multiplot
