image: map.pgm
resolution: 0.05
resolution: 0.1
origin: [0, 0]
negate: 2
occupied_thresh: .nan
free_thresh: -1
extra: x
