# Thesis Figs. 3.6 (b) and 3.7: two planar 3-DOF arms, links [0.3 0.3 0.15] m, bases
# [0.68 -0.65 pi/2] and [0.78 0.65 -pi/2]; o_init [0.85 0 0], o_goal [0.55 0 0].
# Note: both points lie within both arms' reach spheres (0.75 m), so the graph's
# shortest sequence is a single arm; the thesis's handoff comes from its motion layer.
name: planar3dof_2arm
frame: world
graph: {reach_model: sphere, weight: hops}
robots:
  - name: r1
    model: planar_arm
    args: {links: "0.3 0.3 0.15"}
    base_pose: {xyz: [0.68, -0.65, 0.0], rpy: [0, 0, 1.5707963267948966]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0, 0.0, 0.0]}
  - name: r2
    model: planar_arm
    args: {links: "0.3 0.3 0.15"}
    base_pose: {xyz: [0.78, 0.65, 0.0], rpy: [0, 0, -1.5707963267948966]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0, 0.0, 0.0]}
objects:
  - {name: puck, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [0.85, 0.0, 0.0]}, mass: 0.05}
tasks:
  - {name: carry_puck, object: puck, goal: {xyz: [0.55, 0.0, 0.0]}}
cameras:
  - name: overhead
    parent: world
    pose: {xyz: [0.7, 0.0, 2.0], rpy: [3.141592653589793, 0, -1.5707963267948966]}
    width: 320
    height: 240
    fov: 1.2
    range: [0.3, 4.0]
    rate: 5
    noise: 0.002
