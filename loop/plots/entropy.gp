# rbpf-explore's entropy.png: the map entropy and the coverage against the distance driven, from
# entropy.csv (compiled into the library). The caller sets before it:
#   out   the PNG to write        data  entropy.csv        title  the run (world, strategy, seed)
set terminal pngcairo noenhanced size 900,520 font ',10'
set output out
set datafile separator ','
set key outside bottom center horizontal
set title title
set xlabel 'distance travelled [m]'
set ylabel 'map entropy [kbit]'
set y2label 'coverage'
set y2range [0:1]
set ytics nomirror
set y2tics 0.1
set grid
plot data every ::1 using 2:($3/1000) with lines lw 2 title 'map entropy', \
     '' every ::1 using 2:4 axes x1y2 with lines lw 2 title 'coverage'
