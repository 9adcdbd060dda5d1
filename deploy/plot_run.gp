# Figures of a `clrvis run`: the oracle episode return of the policy against the human seconds
# spent (the paper's axis) and against environment steps, with the oracle PPO baseline.
# gnuplot -e "dir='runs/clrvis-reacher'; oracle='runs/oracle-reacher'; env='reacher'" \
#   deploy/plot_run.gp  ->  dir/return_vs_human_seconds.png, dir/return_vs_env_steps.png
set terminal pngcairo size 900,540 font "DejaVu Sans,11"
set termoption noenhanced
set datafile separator ","
set datafile missing "nan"
set key bottom right
set grid

set output dir."/return_vs_human_seconds.png"
set title "CLRVis (simulated human) on ".env.": oracle return after each round of feedback"
set xlabel "human seconds"
set ylabel "oracle episode return (mean of the last episodes)"
plot dir."/metrics.csv" every ::1 using 2:4 with linespoints pt 7 lw 2 lc rgb "#c0392b" title "CLRVis"

set output dir."/return_vs_env_steps.png"
set title "CLRVis on ".env." against PPO on the oracle reward"
set xlabel "environment steps"
set format x "%.1s%c"
plot dir."/curve.csv" every ::1 using 2:5 smooth bezier lw 2 lc rgb "#c0392b" title "CLRVis (learned reward)", \
     oracle."/curve.csv" every ::1 using 2:5 smooth bezier lw 2 lc rgb "#1f4e9e" title "PPO on the oracle reward"
