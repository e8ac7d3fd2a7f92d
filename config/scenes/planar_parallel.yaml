# Thesis Fig. 3.5, Scheme 2: two objects carried at once by disjoint arm pairs:
# o1 [-0.2 0.8] -> [0.6 0.8] by r1, r2 and o2 [-0.2 -0.15] -> [0.6 -0.15] by r3, r4.
# A single-link arm holds an object at its link's length only: each arm stands 0.299 m
# from the point it handles, the pairs facing away from each other at home.
name: planar_parallel
frame: world
graph: {reach_model: sphere, weight: hops}
robots:
  - name: r1
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0.099, 0.79, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [1.5707963]}
  - name: r2
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0.301, 0.8, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [-1.5707963]}
  - name: r3
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0.099, -0.16, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [1.5707963]}
  - name: r4
    model: planar_arm
    args: {links: "0.3"}
    base_pose: {xyz: [0.301, -0.15, 0.0], rpy: [0, 0, 0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [-1.5707963]}
objects:
  - {name: o1, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [-0.2, 0.8, 0.0]}, mass: 0.05}
  - {name: o2, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [-0.2, -0.15, 0.0]}, mass: 0.05}
tasks:
  - {name: carry_o1, object: o1, goal: {xyz: [0.6, 0.8, 0.0]}}
  - {name: carry_o2, object: o2, goal: {xyz: [0.6, -0.15, 0.0]}}
cameras:
  - name: overhead
    parent: world
    pose: {xyz: [0.2, 0.3, 2.0], rpy: [3.141592653589793, 0, -1.5707963267948966]}
    width: 320
    height: 240
    fov: 1.2
    range: [0.3, 4.0]
    rate: 5
    noise: 0.002
