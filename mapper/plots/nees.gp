# nees.png (rbpf-slam --truth, rbpf-explore): the pose error against the truth and the ±2σ band
# the filter claims (its particle cloud's alone darker inside), per axis, and the NEES against χ²₃'s 95 % bound, from consistency.csv
# (compiled into the library). The caller sets before it:
#   out   the PNG to write        data  consistency.csv        title  the run
set terminal pngcairo noenhanced size 900,900 font ',10'
set output out
set datafile separator ','
set multiplot layout 4,1 title title
set grid
set key top left horizontal
set lmargin 10
unset xlabel
set ylabel 'x error [m]'
plot data every ::1 using 1:(-2*$5):(2*$5) with filledcurves lc rgb '#c8d8f0' title '±2σ', \
     '' every ::1 using 1:(-2*$10):(2*$10) with filledcurves lc rgb '#90b0e0' title '±2σ of the cloud alone', \
     '' every ::1 using 1:2 with lines lw 1.5 lc rgb '#c03020' title 'error'
set ylabel 'y error [m]'
plot data every ::1 using 1:(-2*$6):(2*$6) with filledcurves lc rgb '#c8d8f0' notitle, \
     '' every ::1 using 1:(-2*$11):(2*$11) with filledcurves lc rgb '#90b0e0' notitle, \
     '' every ::1 using 1:3 with lines lw 1.5 lc rgb '#c03020' notitle
set ylabel 'θ error [rad]'
plot data every ::1 using 1:(-2*$7):(2*$7) with filledcurves lc rgb '#c8d8f0' notitle, \
     '' every ::1 using 1:(-2*$12):(2*$12) with filledcurves lc rgb '#90b0e0' notitle, \
     '' every ::1 using 1:4 with lines lw 1.5 lc rgb '#c03020' notitle
set xlabel 'time [s]'
set ylabel 'NEES (3 DOF)'
set logscale y
plot data every ::1 using 1:($8 > 1e-6 ? $8 : 1e-6) with lines lw 1 lc rgb '#303030' title 'NEES', \
     '' every ::1 using 1:($13 > 1e-6 ? $13 : 1e-6) with lines lw 1 lc rgb '#a0a0a0' title 'cloud alone', \
     7.8147 with lines dt 2 lw 1.5 lc rgb '#2060c0' title 'χ²₃ 95 %', \
     3 with lines dt 3 lw 1.5 lc rgb '#20a040' title 'consistent mean 3'
unset multiplot
