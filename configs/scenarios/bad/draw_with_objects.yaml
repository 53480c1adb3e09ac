# Bad: a drawn scenario's duration belongs in its draw: block.
name: draw_with_objects
draw:
  duration: 60
  target: {classes: {ball: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.0]}
  objects:
    ball: {shape: sphere, size: {radius: [0.03, 0.04]}, mass: [0.1, 0.2],
           color: [[35, 170, 50], [45, 190, 70]]}
duration: 60
