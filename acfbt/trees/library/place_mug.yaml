# Grasp a mug by its handle and put it down upright at a given spot.
name: place_mug
task: ACF-PlaceMug-v1
perception: oracle
blackboard:
  spot: [0.0, 0.15]
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: mug}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{mug}", part: handle}
    - lift: {height: 0.10}
    # scenario "a spot the grasp's heading cannot reach": turn the mug about its axis
    - place: {at: "{spot}", turns_deg: [0, 30, -30, 60, -60]}
    - release: {}
    - wait: {seconds: 1.0}
