# Grasp a jug made from a mesh file (jug.obj with its ACF sidecar) by its handle and lift it.
name: grasp_jug
perception: oracle
task:
  id: Grasp-Jug-v1
  scene:
    objects:
      - {mesh: jug.obj, acfs: jug.acf.yaml, as: jug, yaw: {facing_robot: 60}}
    distractors: 1
  goal:
    all:
      - lifted: {object: jug, height: 0.10, hold_s: 1.0}
      - held: {object: jug, part: handle}
  max_sim_time: 60
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: jug}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{jug}", part: handle}
    - lift: {height: 0.15}
    - wait: {seconds: 1.5}
