# Thesis section 3.3, setup (ii): the Kinova MOVO between two tables. The object
# starts on table 2 (centre [1.1 0], top 0.74 m) near o_init [0.9 0.5 0.75] and goes to
# o_goal [0.4 -0.5 0.85] on table 1 (centre [0 -0.8], top 0.84 m). The object's centre
# sits on each table top at the thesis's x, y. The thesis has the left arm bring it
# to a meet point and the right arm take it to the goal.
name: movo_two_tables
frame: world
graph: {reach_model: sphere, weight: obstacle_count}
robots:
  - name: movo
    model: movo
    # The thesis gives no base pose; this one puts o_init in the left arm's reach only
    # and o_goal in the right arm's only (by 4.5 cm in the sphere model), as it describes.
    base_pose: {xyz: [-0.30, 0.40, 0.0], rpy: [0, 0, -0.3]}
    mobile: true
    base_frame: movo/base_link
    # The head turned to table2 (pan 0.3, tilt 0.5 rad), so that the Kinect sees the pringles.
    joints: {linear_joint: 0.35, pan_joint: 0.3, tilt_joint: 0.5}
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
objects:
  - {name: pringles, shape: cylinder, dimensions: [0.035, 0.12], pose: {xyz: [0.9, 0.5, 0.80]}, mass: 0.1}
tasks:
  - {name: handoff, object: pringles, goal: {xyz: [0.4, -0.5, 0.90]}}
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
