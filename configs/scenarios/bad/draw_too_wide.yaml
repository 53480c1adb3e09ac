# Bad: balls up to 0.09 m across cannot be grasped with the 2F-85's 85 mm stroke.
name: draw_too_wide
draw:
  duration: 60
  target: {classes: {ball: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.0]}
  objects:
    ball:
      shape: sphere
      # radius up to 4.5 cm
      # closing width up to 9 cm
      size: {radius: [0.03, 0.045]}
      mass: [0.1, 0.2]
      color: [[35, 170, 50], [45, 190, 70]]
