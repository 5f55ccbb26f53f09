# A task file with a mesh object: the jug among procedural distractors. Used to render
# training views of it (`acfbt dataset generate --task examples/meshes/jug_on_table.yaml`).
id: JugOnTable-v1
description: lift the jug made from jug.obj by its handle.
scene:
  objects:
    - {mesh: jug.obj, acfs: jug.acf.yaml, as: jug, fill: 20}
  distractors: {uncluttered: [1, 2], cluttered: [3, 4], families: [bottle, bowl, spoon]}
goal:
  lifted: {object: jug}
