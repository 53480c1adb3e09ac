# A tiny benchmark for the tests of `batch --benchmark` and `batch --merge`
# (tools/run/test/batch_shards_test.cpp): every run ends in `timeout` after 3 s of sim time
# (the target out of sight behind or far to the side), so a batch of 4 takes about a minute.
# The stroke and colour profiles come from configs/ of the repository root.
name: tiny
objects:
  bottle:
    shape: cylinder
    size: {radius: [0.03, 0.035], length: [0.18, 0.22]}
    mass: [0.3, 0.4]
    color: [[190, 25, 25], [210, 35, 35]]
  box:
    shape: box
    size: {x: [0.05, 0.06], y: [0.06, 0.07], z: [0.10, 0.12]}
    mass: [0.2, 0.3]
    color: [[25, 55, 190], [35, 65, 210]]
categories:
  - name: bottle_behind
    share: 0.5
    duration: 3
    target: {classes: {bottle: 1}, bearing: [2.9, 3.4], distance: [2.0, 2.5]}
  - name: box_side
    share: 0.5
    duration: 3
    target: {classes: {box: 1}, bearing: [1.4, 1.7], distance: [2.0, 2.5]}
