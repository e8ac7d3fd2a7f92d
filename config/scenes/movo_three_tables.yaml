# Thesis chapter 4 (Fig. 4.6): the MOVO among three tables with cylinders and boxes
# (clutter). The reach is the sampled voxel volume and the weights the obstacle volume
# in each arm's workspace (the thesis's future work: volume, not count).
name: movo_three_tables
frame: world
graph: {reach_model: volume, weight: obstacle_volume, voxel_size: 0.05, samples: 200000}
robots:
  - name: movo
    model: movo
    # The thesis gives no base pose; this one puts o_init in the left arm's reach only
    # and o_goal in the right arm's only (by 4.5 cm in the sphere model), as it describes.
    base_pose: {xyz: [-0.30, 0.40, 0.0], rpy: [0, 0, -0.3]}
    mobile: true
    base_frame: movo/base_link
    # The head turned to table2 (pan 0.8, tilt 0.5 rad): the Kinect sees the pringles and
    # the clutter round it (the overhead camera below sees table3 and the cereal).
    joints: {linear_joint: 0.35, pan_joint: 0.8, tilt_joint: 0.5}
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
  - {name: table1, shape: box, dimensions: [1.0, 0.7, 0.84], pose: {xyz: [0.0, -0.8, 0.42]}}
  - {name: table2, shape: box, dimensions: [0.8, 1.2, 0.74], pose: {xyz: [1.1, 0.0, 0.37]}}
  - {name: table3, shape: box, dimensions: [0.8, 0.5, 0.74], pose: {xyz: [0.5, 1.15, 0.37]}}
  - {name: can1, shape: cylinder, dimensions: [0.035, 0.12], pose: {xyz: [1.0, -0.2, 0.80]}}
  - {name: can2, shape: cylinder, dimensions: [0.04, 0.15], pose: {xyz: [0.85, 0.15, 0.815]}}
  - {name: box1, shape: box, dimensions: [0.08, 0.12, 0.10], pose: {xyz: [1.2, 0.3, 0.79]}}
  - {name: box2, shape: box, dimensions: [0.10, 0.10, 0.16], pose: {xyz: [0.2, -0.7, 0.92]}}
  - {name: can3, shape: cylinder, dimensions: [0.03, 0.10], pose: {xyz: [0.7, 1.05, 0.79]}}
  - {name: box3, shape: box, dimensions: [0.12, 0.08, 0.08], pose: {xyz: [0.55, 1.25, 0.78]}}
objects:
  - {name: pringles, shape: cylinder, dimensions: [0.035, 0.12], pose: {xyz: [0.9, 0.5, 0.80]}, mass: 0.1}
  - {name: cereal, shape: box, dimensions: [0.06, 0.14, 0.20], pose: {xyz: [0.3, 1.0, 0.84]}, mass: 0.3}
tasks:
  - {name: pringles_to_table1, object: pringles, goal: {xyz: [0.4, -0.5, 0.90]}}
  - {name: cereal_to_table1, object: cereal, goal: {xyz: [0.32, -0.6, 0.94]}}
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
  # A Kinect on the ceiling, 1.15 m over table3, looking straight down (its optical z axis
  # the world's -z): the head's view cuts the cereal at the image's edge.
  - name: overhead_kinect
    parent: world
    pose: {xyz: [0.5, 1.05, 1.89], rpy: [3.141592653589793, 0, 0]}
    width: 640
    height: 480
    fov: 1.0122
    range: [0.4, 4.0]
    rate: 5
    noise: 0.002
