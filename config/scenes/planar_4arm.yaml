# Thesis chapter 3: four planar single-link arms on a 0.5 m square. Two routes of equal
# hop count lead from r1 to r3; a box in r2's workspace makes the obstacle-count weight
# (Defs. 4.2.5 and 4.2.7) choose r1 -> r4 -> r3.
# A single-link arm holds an object at its link's length only: objects and goals lie
# 0.299 m from the arm that handles them.
name: planar_4arm
frame: world
graph: {reach_model: sphere, weight: obstacle_count}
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
    base_pose: {xyz: [0.5, 0.5, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0]}
  - name: r4
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0.0, 0.5, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0]}
bodies:
  - {name: crate, shape: box, dimensions: [0.08, 0.08, 0.08], pose: {xyz: [0.6, -0.15, 0.0]}}
objects:
  - {name: puck, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [-0.267, -0.134, 0.0]}, mass: 0.05}
tasks:
  - {name: carry_puck, object: puck, goal: {xyz: [0.739, 0.679, 0.0]}}
cameras:
  - name: overhead
    parent: world
    pose: {xyz: [0.25, 0.25, 2.0], rpy: [3.141592653589793, 0, -1.5707963267948966]}
    width: 320
    height: 240
    fov: 1.2
    range: [0.3, 4.0]
    rate: 5
    noise: 0.002
