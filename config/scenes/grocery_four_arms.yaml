# Thesis chapters 4 and 5 (Figs. 4.2, 4.8): grocery packing with four arms: two fixed
# FANUC LR Mate 200iC on pedestals and the MOVO's two arms on its mobile base. Items go
# from the shelf table by fanuc_a, through fanuc_b, to the MOVO, which packs the bag.
# At t = 8 s the MOVO drives towards fanuc_a: the D-SSG gains the edges fanuc_a -- movo
# and the sequence becomes fanuc_a -> movo, one handoff fewer. At t = 12 s a box falls
# into the fanucs' workspaces and the weights change.
name: grocery_four_arms
frame: world
graph: {reach_model: sphere, weight: obstacle_count}
robots:
  - name: fanuc_a
    model: lrmate200ic
    base_pose: {xyz: [-2.0, 0.0, 0.4], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [0, 0, 1], home: [0.0, 0.0, 0.0, 0.0, -1.0, 0.0]}
  - name: fanuc_b
    model: lrmate200ic
    base_pose: {xyz: [-0.9, 0.0, 0.4], rpy: [0, 0, 3.141592653589793]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [0, 0, 1], home: [0.0, 0.0, 0.0, 0.0, -1.0, 0.0]}
  - name: movo
    model: movo
    base_pose: {xyz: [0.6, 0.0, 0.0], rpy: [0, 0, 3.141592653589793]}
    mobile: true
    base_frame: movo/base_link
    joints: {linear_joint: 0.35, pan_joint: 0.0, tilt_joint: 0.0}
    arms:
      # The thesis's movo_homed configuration.
      - name: right
        root: right_base_link
        tip: right_ee_link
        approach: [1, 0, 0]   # the KG-3 closes along the ee_link x axis
        home: [-1.5, -0.2, -0.15, -2.0, 2.0, -1.24, -1.1]
      - name: left
        root: left_base_link
        tip: left_ee_link
        approach: [1, 0, 0]
        home: [1.5, 0.2, 0.15, 2.0, -2.0, 1.24, 1.1]
bodies:
  - {name: pedestal_a, shape: box, dimensions: [0.3, 0.3, 0.4], pose: {xyz: [-2.0, 0.0, 0.2]}}
  - {name: pedestal_b, shape: box, dimensions: [0.3, 0.3, 0.4], pose: {xyz: [-0.9, 0.0, 0.2]}}
  - {name: shelf_table, shape: box, dimensions: [0.5, 0.8, 0.45], pose: {xyz: [-2.6, 0.0, 0.225]}}
  - {name: transfer_table, shape: box, dimensions: [0.4, 0.6, 0.45], pose: {xyz: [-1.45, 0.6, 0.225]}}
  - {name: bag_table, shape: box, dimensions: [0.5, 0.4, 0.70], pose: {xyz: [-0.15, 1.05, 0.35]}}
objects:
  - {name: soup_can, shape: cylinder, dimensions: [0.035, 0.10], pose: {xyz: [-2.55, 0.0, 0.50]}, mass: 0.3}
  - {name: tea_box, shape: box, dimensions: [0.07, 0.06, 0.12], pose: {xyz: [-2.55, 0.2, 0.51]}, mass: 0.1}   # standing up
tasks:
  - {name: pack_soup, object: soup_can, goal: {xyz: [-0.05, 0.9, 0.75]}}
  - {name: pack_tea, object: tea_box, goal: {xyz: [-0.20, 0.88, 0.76]}}   # 15 cm beside the soup can packed first
disturbances:
  - {t: 8.0, action: move_base, target: movo, pose: {xyz: [-0.3, 0.5, 0.0], rpy: [0, 0, 3.141592653589793]}}
  - t: 12.0
    action: add_obstacle
    body: {name: dropped_box, shape: box, dimensions: [0.2, 0.2, 0.2], pose: {xyz: [-1.3, 0.0, 0.8]}}
cameras:
  - name: head_kinect
    parent: movo/kinect_optical_frame
    pose: {xyz: [0, 0, 0]}
    width: 640
    height: 480
    fov: 1.0122
    range: [0.4, 4.0]
    rate: 5
    noise: 0.002
  # A Kinect on the ceiling over the shelf table and the fanucs, looking straight down (its
  # optical z axis the world's -z): the MOVO's head looks the other way.
  - name: overhead_kinect
    parent: world
    pose: {xyz: [-1.9, 0.1, 2.3], rpy: [3.141592653589793, 0, 0]}
    width: 640
    height: 480
    fov: 1.0122
    range: [0.4, 4.0]
    rate: 5
    noise: 0.002
