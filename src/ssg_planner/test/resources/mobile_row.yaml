# Test scene for the dssg_node rostest: three single-link planar arms in a row; r2 is
# mobile and followed through tf (frame r2/base_link). Weights count obstacles.
name: mobile_row
frame: world
graph: {reach_model: sphere, weight: obstacle_count}
robots:
  - name: r1
    model: planar_arm
    base_pose: {xyz: [0.0, 0.0, 0.0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, home: [0.0]}
  - name: r2
    model: planar_arm
    base_pose: {xyz: [2.0, 0.0, 0.0]}
    mobile: true
    arms:
      - {name: arm, root: base_link, tip: tool_link, home: [0.0]}
  - name: r3
    model: planar_arm
    base_pose: {xyz: [1.0, 0.0, 0.0]}
    arms:
      - {name: arm, root: base_link, tip: tool_link, home: [0.0]}
objects:
  - {name: puck, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [-0.2, 0.0, 0.0]}}
tasks:
  - {name: carry, object: puck, goal: {xyz: [1.2, 0.0, 0.0]}}
