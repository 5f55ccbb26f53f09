# Grasp a spoon and scoop from a bowl (paper: the scoop action), with the acfbt-scoop plugin.
name: scoop
task: ACF-Scoop-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    - select: {category: spoon, as: spoon}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{spoon}", part: stir}
    - lift: {height: 0.15}
    - scoop: {from: "{receiver}", tilt_deg: 45, lift: 0.12}
    - wait: {seconds: 1.0}
