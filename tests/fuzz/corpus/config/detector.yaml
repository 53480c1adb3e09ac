# Detector process (procs/detector) and libs/perception configuration.
# Colour profiles for the simulation's objects. Hue is in OpenCV units (degrees / 2, 0..180),
# saturation and value 0..255. The simulator shades with Lambert plus ambient, which scales a
# surface's RGB: hue and saturation stay close to the albedo's, value drops on the side away
# from the light, so value bounds are wide and saturation bounds keep grey ground and trunk out.
backend: color          # color | yolo (yolo needs the yolo section and your own ONNX model)
default_target: bottle

color:
  classes:
    - name: bottle      # red, RGB about [200, 30, 30]: hue 0, wraps through 180
      hue: [170, 10]
      saturation: [110, 255]
      value: [35, 255]
    - name: box         # blue, RGB about [30, 60, 200]: hue about 115
      hue: [103, 127]
      saturation: [110, 255]
      value: [35, 255]
    - name: ball        # green, RGB about [40, 180, 60]: hue about 64
      hue: [52, 78]
      saturation: [100, 255]
      value: [35, 255]
    - name: yellow_ball # yellow, RGB about [220, 200, 40]: hue about 27
      hue: [19, 35]
      saturation: [110, 255]
      value: [45, 255]
  morphology:
    open_kernel: 3      # removes single-pixel specks
    close_kernel: 5     # fills holes from specular-free shading steps and thin occluders
  min_area_px: 30
  full_confidence_area_px: 400
  max_detections_per_class: 5

# Learned backend (used only with backend: yolo). Paths are relative to this file.
# yolo:
#   model_path: models/yolov5s.onnx
#   class_names_path: models/coco.names
#   layout: auto        # auto | v5 | v8
#   input_width: 640
#   input_height: 640
#   confidence_threshold: 0.25
#   nms_iou_threshold: 0.45
#   max_detections: 100

tracker:
  gate_px: 60           # nearest-centre association radius per frame
  lost_after_frames: 15 # about 0.5 s at 30 Hz
  gate_m: 0.15          # m: or this close to the track's last world position (fast camera turns)
  nearer_area_ratio: 3.0  # without depth: a box of the class this much larger is a nearer object
  nearer_margin: 0.15   # m, with depth: one of the class nearer to the base by this takes the track

depth:
  core_fraction: 0.5    # median over the inner 50 % of the box
  min_valid_fraction: 0.1
  surface_to_centre: {bottle: 0.035, box: 0.03, ball: 0.04, yellow_ball: 0.04}
