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
    # a dip 1.8 cm below the bowl keypoint and a 6 cm sweep reach into the liquid
    - scoop: {from: "{receiver}", tilt_deg: 45, depth: 0.018, sweep: 0.06, lift: 0.12}
    - wait: {seconds: 1.0}
