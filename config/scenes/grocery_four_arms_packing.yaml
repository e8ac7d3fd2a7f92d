# Thesis chapter 5, case study (ii): four arms pack groceries into a bag. Two fixed
# FANUC LR Mate 200iC on pedestals and the MOVO's two arms on its mobile base; five
# items (cans and boxes) on the shelf table, a bag on the bag table. fanuc_a reaches the
# shelf, fanuc_b the transfer region, the MOVO the bag only once its base has driven to
# movo_near_bag: the task layer plans the base move, the picks, the handovers along the
# D-SSG's edges and the places. Goals: every item in the bag.
name: grocery_four_arms_packing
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
  # The bag: an open tray, its walls 3 cm high (what a side grasp can lower an item past).
  - {name: bag_bottom, shape: box, dimensions: [0.44, 0.34, 0.01], pose: {xyz: [-0.15, 1.05, 0.705]}}
  - {name: bag_wall_n, shape: box, dimensions: [0.44, 0.01, 0.03], pose: {xyz: [-0.15, 1.215, 0.725]}}
  - {name: bag_wall_s, shape: box, dimensions: [0.44, 0.01, 0.03], pose: {xyz: [-0.15, 0.885, 0.725]}}
  - {name: bag_wall_e, shape: box, dimensions: [0.01, 0.34, 0.03], pose: {xyz: [0.065, 1.05, 0.725]}}
  - {name: bag_wall_w, shape: box, dimensions: [0.01, 0.34, 0.03], pose: {xyz: [-0.365, 1.05, 0.725]}}
objects:
  - {name: soup_can, shape: cylinder, dimensions: [0.035, 0.10], pose: {xyz: [-2.55, 0.0, 0.50]}, mass: 0.3}
  - {name: tea_box, shape: box, dimensions: [0.07, 0.06, 0.12], pose: {xyz: [-2.55, 0.2, 0.51]}, mass: 0.1}
  - {name: bean_can, shape: cylinder, dimensions: [0.035, 0.11], pose: {xyz: [-2.55, -0.2, 0.505]}, mass: 0.3}
  - {name: pasta_box, shape: box, dimensions: [0.06, 0.08, 0.14], pose: {xyz: [-2.45, 0.32, 0.52]}, mass: 0.2}
  - {name: juice_can, shape: cylinder, dimensions: [0.03, 0.12], pose: {xyz: [-2.45, -0.32, 0.51]}, mass: 0.2}
# One transfer the planners below the task layer can run by themselves (ssg_plan, run_task).
tasks:
  - {name: soup_to_transfer_table, object: soup_can, goal: {xyz: [-1.45, 0.55, 0.50]}}
locations:
  - {name: bag, kind: container, center: [-0.15, 1.05, 0.71], size: [0.42, 0.32]}
  - {name: shelf, kind: surface, center: [-2.55, 0.0, 0.45], size: [0.5, 0.8]}
  - {name: transfer_table_top, kind: surface, center: [-1.45, 0.55, 0.45], size: [0.4, 0.6]}
base_poses:
  - {name: movo_near_bag, robot: movo, pose: {xyz: [-0.3, 0.5, 0.0], rpy: [0, 0, 3.141592653589793]}}
goals: ["(in soup_can bag)", "(in tea_box bag)", "(in bean_can bag)", "(in pasta_box bag)", "(in juice_can bag)"]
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
