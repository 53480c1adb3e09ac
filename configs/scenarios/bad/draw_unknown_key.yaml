# Bad: a misspelt key in a draw: block (colour for color).
name: draw_unknown_key
draw:
  duration: 60
  target: {classes: {bottle: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.0]}
  objects:
    bottle:
      shape: cylinder
      size: {radius: [0.03, 0.035], length: [0.2, 0.22]}
      mass: [0.3, 0.4]
      color: [[190, 25, 25], [210, 35, 35]]
      # the misspelt key follows
      # (line 14)
      colour: [[190, 25, 25], [210, 35, 35]]
