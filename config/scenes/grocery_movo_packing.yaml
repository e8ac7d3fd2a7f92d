# Thesis chapter 5, case study (i): the MOVO packs groceries from three tables into a
# bag. Four items, cans and boxes: the pringles and the tea box on table2, the cereal
# and the soup can on table3; the bag on table1, which only the right arm reaches. The
# left arm reaches table2 and the cereal, and hands to the right arm; the soup can, at
# table3's far end, is in reach only once the base has driven to movo_at_table3 (and
# back, to pack it). Goals: every item in the bag.
name: grocery_movo_packing
frame: world
graph: {reach_model: sphere, weight: obstacle_count}
robots:
  - name: movo
    model: movo
    base_pose: {xyz: [-0.30, 0.40, 0.0], rpy: [0, 0, -0.3]}
    mobile: true
    base_frame: movo/base_link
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
  # The bag: an open tray on table1, its walls 3 cm high.
  - {name: bag_bottom, shape: box, dimensions: [0.32, 0.26, 0.01], pose: {xyz: [0.3, -0.6, 0.845]}}
  - {name: bag_wall_n, shape: box, dimensions: [0.32, 0.01, 0.03], pose: {xyz: [0.3, -0.465, 0.865]}}
  - {name: bag_wall_s, shape: box, dimensions: [0.32, 0.01, 0.03], pose: {xyz: [0.3, -0.735, 0.865]}}
  - {name: bag_wall_e, shape: box, dimensions: [0.01, 0.26, 0.03], pose: {xyz: [0.465, -0.6, 0.865]}}
  - {name: bag_wall_w, shape: box, dimensions: [0.01, 0.26, 0.03], pose: {xyz: [0.135, -0.6, 0.865]}}
objects:
  - {name: pringles, shape: cylinder, dimensions: [0.035, 0.12], pose: {xyz: [0.9, 0.5, 0.80]}, mass: 0.1}
  - {name: tea_box, shape: box, dimensions: [0.07, 0.06, 0.12], pose: {xyz: [0.85, 0.15, 0.80]}, mass: 0.1}
  - {name: cereal, shape: box, dimensions: [0.06, 0.14, 0.20], pose: {xyz: [0.3, 1.0, 0.84]}, mass: 0.3}
  - {name: soup_can, shape: cylinder, dimensions: [0.035, 0.10], pose: {xyz: [0.6, 1.2, 0.79]}, mass: 0.3}
# One transfer the planners below the task layer can run by themselves (ssg_plan, run_task).
tasks:
  - {name: pack_pringles, object: pringles, goal: {xyz: [0.25, -0.6, 0.91]}}
locations:
  - {name: bag, kind: container, center: [0.3, -0.6, 0.85], size: [0.30, 0.24]}
  - {name: table2_top, kind: surface, center: [0.9, 0.0, 0.74], size: [0.8, 1.2]}
  - {name: table3_top, kind: surface, center: [0.5, 1.1, 0.74], size: [0.8, 0.5]}
base_poses:
  - {name: movo_at_table3, robot: movo, pose: {xyz: [0.2, 0.5, 0.0], rpy: [0, 0, 1.5707963267948966]}}
goals: ["(in pringles bag)", "(in tea_box bag)", "(in cereal bag)", "(in soup_can bag)"]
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
  - name: overhead_kinect
    parent: world
    pose: {xyz: [0.5, 1.05, 1.89], rpy: [3.141592653589793, 0, 0]}
    width: 640
    height: 480
    fov: 1.0122
    range: [0.4, 4.0]
    rate: 5
    noise: 0.002
