# Learning curve of `clrvis oracle`: oracle episode return against environment steps.
# gnuplot -e "dir='runs/oracle-reacher'; env='reacher'" deploy/plot_oracle.gp  ->  dir/curve.png
set terminal pngcairo size 900,540 font "DejaVu Sans,11"
set output dir."/curve.png"
set termoption noenhanced
set datafile separator ","
set key bottom right
set grid
set xlabel "environment steps"
set ylabel "oracle episode return"
set title "PPO on the oracle reward: ".env
set format x "%.0s%c"
plot dir."/episodes.csv" every ::1 using 1:2 with points pt 7 ps 0.3 lc rgb "#a0b4d8" title "training episodes", \
     dir."/curve.csv" every ::1 using 2:5 smooth bezier lw 2 lc rgb "#1f4e9e" title "mean per update (smoothed)"
