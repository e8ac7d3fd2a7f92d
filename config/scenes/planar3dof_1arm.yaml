# Thesis Fig. 3.6 (a): one planar 3-DOF arm, links [0.3 0.3 0.15] m, joints in
# [-pi, pi], base [0.1 -0.1] turned -0.5 rad; the desired pose is [0.3 0.3 pi].
name: planar3dof_1arm
frame: world
graph: {reach_model: sphere, weight: hops}
robots:
  - name: r1
    model: planar_arm
    args: {links: "0.3 0.3 0.15"}
    base_pose: {xyz: [0.1, -0.1, 0.0], rpy: [0, 0, -0.5]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [0.0, 0.0, 0.0]}
objects:
  - {name: puck, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [0.6, -0.3, 0.0]}, mass: 0.05}
tasks:
  - {name: to_desired_pose, object: puck, goal: {xyz: [0.3, 0.3, 0.0], rpy: [0, 0, 3.141592653589793]}}
cameras:
  - name: overhead
    parent: world
    pose: {xyz: [0.2, 0.0, 2.0], rpy: [3.141592653589793, 0, -1.5707963267948966]}
    width: 320
    height: 240
    fov: 1.2
    range: [0.3, 4.0]
    rate: 5
    noise: 0.002
