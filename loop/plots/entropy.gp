# rbpf-explore's entropy.png: above, the map entropy, the joint entropy (map + trajectory) and the
# coverage against the distance driven; below, the trajectory entropy; from entropy.csv
# (compiled into the library). The caller sets before it:
#   out   the PNG to write        data  entropy.csv        title  the run (world, strategy, seed)
set terminal pngcairo noenhanced size 900,760 font ',10'
set output out
set datafile separator ','
set multiplot layout 2,1 title title
set key outside bottom center horizontal
set lmargin 10
set rmargin 10
unset xlabel
set ylabel 'entropy [kbit]'
set y2label 'coverage'
set y2range [0:1]
set ytics nomirror
set y2tics 0.1
set grid
plot data every ::1 using 2:($3/1000) with lines lw 2 title 'map entropy', \
     '' every ::1 using 2:($7/1000) with lines lw 1 dt 2 title 'joint entropy', \
     '' every ::1 using 2:4 axes x1y2 with lines lw 2 title 'coverage'
set xlabel 'distance travelled [m]'
set ylabel 'trajectory entropy [bit]'
unset y2label
unset y2tics
set y2range [*:*]
plot data every ::1 using 2:6 with lines lw 2 lc rgb '#c03020' title 'trajectory entropy'
unset multiplot
