# rbpf-study's coverage_<world>.png and entropy_<world>.png: per strategy label, the median (line)
# and the interquartile range (band) of each run's curve against the distance driven, from
# data/<world>.curves.dat (compiled into the library). The caller sets before it:
#   out    the PNG to write         data    the curves file       world   the world's name
#   xmax   the longest run [m]      n       the number of labels
#   labels the labels, space-separated          colors  a colour per label, space-separated
#   plot_kind  'coverage' or 'entropy'
# The file holds, per label i (1-based), four quantities m = 0..3 (coverage, joint, map and
# trajectory entropy), each as median, first and third quartile: column 2 + 12 (i - 1) + 3 m.
set terminal pngcairo noenhanced size 900,(plot_kind eq 'coverage' ? 520 : 1000) font ',10'
set output out
set datafile missing '?'
set grid
set xrange [0:xmax]
col(i, m) = 2 + 12 * (i - 1) + 3 * m
band(m) = sprintf("for [i=1:%d] data using 1:(column(col(i,%d)+1)):(column(col(i,%d)+2)) with filledcurves lc rgb word(colors,i) fs transparent solid 0.2 noborder notitle, for [i=1:%d] data using 1:(column(col(i,%d))) with lines lw 2 lc rgb word(colors,i) title word(labels,i)", n, m, m, n, m)
if (plot_kind eq 'coverage') {
  set key outside right top
  set title world . ': coverage (median, IQR band)'
  set xlabel 'distance driven [m]'
  set ylabel 'coverage'
  set yrange [0:1.02]
  eval('plot ' . band(0))
} else {
  set multiplot layout 3,1 title world . ': entropy of the filter (median, IQR band)'
  set key outside right top
  set ylabel 'joint entropy [kbit]'
  eval('plot ' . band(1))
  set ylabel 'map entropy [kbit]'
  eval('plot ' . band(2))
  set ylabel 'trajectory entropy [bit]'
  set xlabel 'distance driven [m]'
  eval('plot ' . band(3))
  unset multiplot
}
