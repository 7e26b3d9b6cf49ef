# rbpf-study's distance_to_95.png: per world, the median distance driven to 95 % coverage of each
# strategy label, with the interquartile range as error bar, from data/distance_to_95.dat
# (compiled into the library). The caller sets before it:
#   out  the PNG to write     data  the data file     n  the number of labels
#   labels, colors            the labels and a colour per label, space-separated
#   empty                     defined when no median run reached 95 % (an empty frame says so)
# Columns: the world, then per label i (1-based) median, q1, q3 at 2 + 3 (i - 1).
set terminal pngcairo noenhanced size 1000,520 font ',10'
set output out
set datafile missing '?'
set grid
set title 'distance driven to 95 % coverage (median; error bar: IQR; no bar: median run never reached it)'
set ylabel 'distance [m]'
set yrange [0:*]
set style data histograms
set style histogram errorbars gap 2 lw 1
set style fill solid 0.7 border -1
set boxwidth 0.9
set key outside right top
set xtics nomirror
if (exists("empty")) {
  set label 1 'no median run of any strategy reached 95 % coverage' at graph 0.5, 0.5 center
  set xrange [0:1]
  set yrange [0:1]
  plot NaN notitle
} else {
  plot for [i=1:n] data using (column(2+3*(i-1))):(column(3+3*(i-1))):(column(4+3*(i-1))):xtic(1) \
       lc rgb word(colors,i) title word(labels,i)
}
