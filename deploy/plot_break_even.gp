# The break-even figure of a `clrvis experiment --mode break-even` (it runs this): final oracle
# return against the seconds one ranking costs. DRLHP at each budget sits at the seconds its
# comparisons of a round take (B x 3 s: at equal human time, what one ranking buys). CLRVis at
# each M is a horizontal line (its return does not depend on what a ranking costs) with its
# modelled seconds marked and labelled; where the line meets DRLHP's curve is the break-even time s*, drawn
# with its 95% bootstrap interval (an end beyond the budgets run is drawn at the budget it is
# bounded by). CLRVis wins at equal human time left of s*.
# gnuplot -e "dir='runs/break-even-reacher'; env='reacher'" deploy/plot_break_even.gp
#   -> dir/break_even.png
set terminal pngcairo size 960,600 font "DejaVu Sans,11"
set termoption noenhanced
set datafile separator ","
set datafile missing "nan"
budgets = dir."/drlhp_budgets.csv"
table = dir."/break_even.csv"
stats budgets every ::1 using 2 nooutput prefix "B"
stats table every ::1 using 5 nooutput prefix "T"
lo = B_min
hi = B_max
if (T_records > 0 && T_min < lo) lo = T_min
if (T_records > 0 && T_max > hi) hi = T_max
lo = lo / 1.6
hi = hi * 1.6
set output dir."/break_even.png"
set title env.": final return against the seconds one ranking costs (mean ± s.e. over seeds)"
set xlabel "seconds per ranking (DRLHP: its comparisons a round x 3 s)"
set ylabel "final oracle episode return"
set logscale x
set xrange [lo:hi]
set grid
set offsets 0, 0, graph 0.1, 0  # room above the highest point for its M label
set key bottom right box opaque
plot budgets every ::1 using 2:4:5 with yerrorlines pt 7 lw 2 lc rgb "#c0392b" title "DRLHP", \
     table every ::1 using (lo):3:(hi - lo):(0) with vectors nohead dt 3 lc rgb "#2c3e91" title "CLRVis at M (any cost)", \
     table every ::1 using 5:3:(sprintf("M=%d", $1)) with labels left rotate by 90 offset -1,0.5 tc rgb "#2c3e91" notitle, \
     table every ::1 using 5:3:4 with yerrorbars pt 9 ps 1.6 lc rgb "#2c3e91" title "CLRVis at its modelled seconds", \
     table every ::1 using (strcol(7) eq "" ? $6 : NaN):3:8:10 \
       with xerrorbars pt 6 ps 1.4 lw 2 lc rgb "#16a085" title "break-even s* (95% interval, cut at the budgets run)"
