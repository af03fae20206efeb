image: "a b.png"
mode: raw
resolution: 1
origin: [0, 0, 0]
negate: true
occupied_thresh: 0.5
free_thresh: 0.5
