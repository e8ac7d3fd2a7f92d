# Fixture for the task layer's unit tests: a fixed arm by the shelf, a mobile one-arm
# robot that reaches the bin only from its second base pose.
name: fixture
robots:
  - {name: fixed, model: planar_arm, base_pose: {xyz: [0, 0, 0]}, arms: [{name: arm, root: base_link, tip: tool_link}]}
  - {name: rover, model: planar_arm, base_pose: {xyz: [1.0, 0, 0]}, mobile: true, arms: [{name: arm, root: base_link, tip: tool_link}]}
objects:
  - {name: cup, shape: cylinder, dimensions: [0.03, 0.1], pose: {xyz: [-0.3, 0.1, 0.55]}}
  - {name: box, shape: box, dimensions: [0.05, 0.05, 0.1], pose: {xyz: [-0.3, -0.1, 0.55]}}
locations:
  - {name: shelf, kind: surface, center: [-0.3, 0.0, 0.5], size: [0.3, 0.5]}
  - {name: bin, kind: container, center: [2.2, 0.0, 0.5], size: [0.3, 0.3]}
base_poses:
  - {name: rover_by_bin, robot: rover, pose: {xyz: [1.8, 0, 0]}}
goals: ["(in cup bin)", "(in box bin)"]
