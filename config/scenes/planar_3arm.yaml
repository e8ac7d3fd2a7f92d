# Thesis chapter 3: three planar single-link arms (link 0.3 m, joints in [-pi, pi]) in a
# row; the object must pass r1 -> r2 -> r3.
# A single-link arm holds an object at its link's length only: objects and goals lie
# 0.299 m from the arm that handles them.
name: planar_3arm
frame: world
graph: {reach_model: sphere, weight: hops}
robots:
  - name: r1
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0]}
  - name: r2
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0.5, 0.0, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0]}
  - name: r3
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [1.0, 0.0, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0]}
objects:
  - {name: puck, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [-0.299, 0.0, 0.0]}, mass: 0.05}
tasks:
  - {name: carry_puck, object: puck, goal: {xyz: [1.299, 0.0, 0.0]}}
cameras:
  - name: overhead
    parent: world
    pose: {xyz: [0.5, 0.0, 2.0], rpy: [3.141592653589793, 0, -1.5707963267948966]}
    width: 320
    height: 240
    fov: 1.2
    range: [0.3, 4.0]
    rate: 5
    noise: 0.002
