# rbpf-explore's final.png: the estimated map with the paths, the particles and the frontiers
# left (drawn into `image` by the explorer), framed with metres on the axes, a title and a
# legend (compiled into the library). The caller sets before it:
#   out    the PNG to write       image  the drawn map (PNG, one pixel per cell)
#   title  the run                x0, y0 the map's lower-left corner [m]    res  metres per pixel
#   w, h   the image's size in pixels                tw, th  the picture's size in pixels
set terminal pngcairo noenhanced size tw,th font ',10'
set output out
set title title
set size ratio -1
set xlabel 'x [m]'
set ylabel 'y [m]'
set tics out nomirror
set key outside right top spacing 1.3
set xrange [x0:x0 + w * res]
set yrange [y0:y0 + h * res]
plot image binary filetype=png dx=res dy=res origin=(x0,y0) with rgbimage notitle, \
     NaN with lines lw 2 lc rgb '#285ae6' title 'true path', \
     NaN with lines lw 2 lc rgb '#dc1e1e' title 'estimated path (best particle)', \
     NaN with points pt 7 ps 0.6 lc rgb '#ff8c00' title 'particles', \
     NaN with points pt 5 ps 0.6 lc rgb '#e600e6' title 'frontiers left', \
     NaN with boxes fs solid border lc rgb '#808080' lc rgb '#fefefe' title 'free', \
     NaN with boxes fs solid lc rgb '#000000' title 'occupied', \
     NaN with boxes fs solid lc rgb '#cdcdcd' title 'unknown'
