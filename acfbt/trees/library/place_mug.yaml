# Grasp a mug by its handle and put it down upright at a given spot.
name: place_mug
task: ACF-PlaceMug-v1
perception: oracle
blackboard:
  spot: [0.0, 0.15]
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: mug}
    - call: robust_grasp
      with: {object: "{mug}", part: handle}
    - call: robust_lift
      with: {height: 0.10}
    # scenario "a spot the grasp's heading cannot reach": turn the mug about its axis
    - place: {at: "{spot}", turns_deg: [0, 30, -30, 60, -60]}
    - call: robust_release
    - wait: {seconds: 1.0}
