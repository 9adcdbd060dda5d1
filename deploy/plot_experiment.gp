# Figures of a `clrvis experiment` (it runs this): mean oracle episode return over seeds with a
# standard-error band and each seed's run as a thin line (seeds.csv), against human seconds (the
# paper's axis; the oracle PPO line dashed) and against environment steps.
# gnuplot -e "dir='runs/experiment-reacher-short'; env='reacher'; methods='clrvis drlhp'" \
#   deploy/plot_experiment.gp  ->  dir/return_vs_human_seconds.png, dir/return_vs_env_steps.png
# mode='long' (the long-term figure, DRLHP with up to 50x CLRVis's human time) puts human
# seconds on a log scale.
set terminal pngcairo size 900,540 font "DejaVu Sans,11"
set termoption noenhanced
set datafile separator ","
set datafile missing "nan"
set key bottom right
set grid
is(m) = strcol(1) eq m
file = dir."/summary.csv"
seeds = dir."/seeds.csv"  # its header a comment; a blank line after each run

set output dir."/return_vs_human_seconds.png"
set title env.": oracle return after each round of feedback (mean ± s.e. over seeds; thin: each seed)"
set xlabel "human seconds"
set ylabel "oracle episode return"
logx = exists("mode") && mode eq "long"
if (logx) { set logscale x; set xlabel "human seconds (log scale)" }
# the x = 0 point (before any feedback) has no place on a log axis: the curves and their bands
# start at the first feedback there
hx(x) = logx && x <= 0 ? NaN : x
# the oracle PPO line where the experiment ran the oracle (oracle='0': it did not)
oracle_line = exists("oracle") && oracle eq "0" ? "" : \
  ", dir.'/oracle_line.csv' using 1:2 with lines dt 2 lw 2 lc rgb '#333333' title 'PPO on the oracle reward (final)'"
plot for [k = 1:words(methods)] seeds using (hx($4)):(is(word(methods, k)) ? $6 : NaN) \
       with lines lw 0.6 lc k dt 1 notitle, \
     for [k = 1:words(methods)] file every ::1 \
       using (hx($3)):(is(word(methods, k)) ? $5 - $6 : NaN):(is(word(methods, k)) ? $5 + $6 : NaN) \
       with filledcurves fs transparent solid 0.2 noborder lc k notitle, \
     for [k = 1:words(methods)] file every ::1 using (hx($3)):(is(word(methods, k)) ? $5 : NaN) \
       with linespoints pt 7 lw 2 lc k title word(methods, k) @oracle_line

set output dir."/return_vs_env_steps.png"
set title env.": oracle return against environment steps (mean ± s.e. over seeds; thin: each seed)"
set xlabel "environment steps"
unset logscale x
set format x "%.1s%c"
all = methods." oracle"
plot for [k = 1:words(all)] seeds using 5:(is(word(all, k)) ? $6 : NaN) \
       with lines lw 0.6 lc k notitle, \
     for [k = 1:words(all)] file every ::1 \
       using 4:(is(word(all, k)) ? $5 - $6 : NaN):(is(word(all, k)) ? $5 + $6 : NaN) \
       with filledcurves fs transparent solid 0.2 noborder lc k notitle, \
     for [k = 1:words(all)] file every ::1 using 4:(is(word(all, k)) ? $5 : NaN) \
       with lines lw 2 lc k title word(all, k)

# the t-SNE progression (the paper's figure): the maps a labeler saw at three rounds of the
# first CLRVis seed, each state coloured by its oracle reward (which the labeler never sees),
# titled with its neighbour reward gap ratio (mapgaps; report.md has every round)
if (exists("maps") && strlen(maps) > 0) {
  set output dir."/tsne_progression.png"
  set terminal pngcairo size 1500,520 font "DejaVu Sans,11"
  set multiplot layout 1, words(maps) title env.": the map at rounds ".maprounds." (colour: oracle reward)"
  unset key
  unset xlabel
  unset ylabel
  set format x ""
  set format y ""
  unset grid
  set palette defined (0 "#2c3e91", 0.5 "#f1c40f", 1 "#c0392b")
  do for [k = 1:words(maps)] {
    set title "round ".word(maprounds, k).(exists("mapgaps") ? " (neighbour reward gap ratio ".word(mapgaps, k).")" : "")
    plot word(maps, k) every ::1 using 2:3:4 with points pt 7 ps 0.4 lc palette
  }
  unset multiplot
}
