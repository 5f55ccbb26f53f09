# Recovery as subtrees: what a skill tries when its first choice is out of reach, written
# where a tree author can see, reorder or cut it. Each skill call tries each of its
# strategies once and fails with its reason; these subtrees chain the calls the library
# trees use. Include this file (`include: [common.yaml]`) and `call:` them.
subtrees:
  robust_grasp:
    # take the object by its part (default: its category's grasp part): look again and try once more where a grasp does not hold (the
    # object may have moved); the candidate sets in order: the part's own ranked
    # candidates, then a utensil's pinch turned 30 and 45 deg about its approach (all of
    # them again with each further pre-grasp back-off, where `pre_distance` lists several)
    params:
      object: object
      part: {type: any, default: null}
      hold: {type: str, default: any}
      held_box: {type: str, default: prior}
      order: {type: str, default: cost}
      pre_distance: {type: any, default: 0.08}
      depth: {type: float, default: 0.0}
    tree:
      retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp:
                object: "{object}"
                part: "{part}"
                hold: "{hold}"
                held_box: "{held_box}"
                order: "{order}"
                pre_distance: "{pre_distance}"
                depth: "{depth}"
                candidates: [primary, turned_30, turned_45]
                berths: [0.025, 0.0]

  robust_lift:
    # straight up; a held container kept upright to the goal found (joint line, then the
    # constrained RRT); a free RRT last (scenario "lift from a start touching seen points")
    params:
      height: {type: float, default: 0.15}
    tree:
      lift:
        height: "{height}"
        planners: [line, joint_line, upright_rrt, rrt]

  robust_pour:
    # the paper's H first, straight transports with a wide berth from the seen points and
    # then the usual one; then the slower constrained (upright) RRT to the first ten
    # candidates; only then higher H (the wrist above a neighbour standing between the
    # robot and the receiver)
    params:
      receiver: object
      mouth_lead: {type: float, default: 0.015}
      tilt_speed: {type: float, default: 0.45}
      return_speed: {type: float, default: 0.6}
      hold_s: {type: float, default: 3.0}
      flow_stop_s: {type: float, default: 0.5}
      transport_speed: {type: float, default: 1.0}
    tree:
      fallback:
        - pour:
            into: "{receiver}"
            mouth_lead: "{mouth_lead}"
            tilt_speed: "{tilt_speed}"
            return_speed: "{return_speed}"
            hold_s: "{hold_s}"
            flow_stop_s: "{flow_stop_s}"
            transport_speed: "{transport_speed}"
            heights: [0.15]
            berths: [0.025, 0.0]
            routes: [direct, over]
            planners: [line, joint_line]
        - pour:
            into: "{receiver}"
            mouth_lead: "{mouth_lead}"
            tilt_speed: "{tilt_speed}"
            return_speed: "{return_speed}"
            hold_s: "{hold_s}"
            flow_stop_s: "{flow_stop_s}"
            transport_speed: "{transport_speed}"
            heights: [0.15]
            berths: [0.0]
            routes: [direct]
            planners: [upright_rrt]
            planned_candidates: 10
        - pour:
            into: "{receiver}"
            mouth_lead: "{mouth_lead}"
            tilt_speed: "{tilt_speed}"
            return_speed: "{return_speed}"
            hold_s: "{hold_s}"
            flow_stop_s: "{flow_stop_s}"
            transport_speed: "{transport_speed}"
            heights: [0.19, 0.22]
            berths: [0.025, 0.0]
            routes: [direct, over]
            planners: [line, joint_line]

  robust_place:
    # put it down on fresh pictures where it was grasped, else 4 or 8 cm beside it (or, with
    # spots: [clear], where it stands in no other object's way); where the fresh cloud
    # leaves no way, plan with the one from before. It lifts `lift` m straight up first (a
    # spoon still over the bowl it stirred); 0 carries from where the hand is
    params:
      spots: {type: any, default: [grasp_spot, beside]}
      lift: {type: float, default: 0.08}
    tree:
      place:
        spots: "{spots}"
        lift: "{lift}"
        clouds: [fresh, before]

  robust_release:
    # open and back off along the approach axis, else straight up; where neither is free,
    # the hand stays where it let go and looks again (the next motion plans from there)
    tree:
      fallback:
        - release: {directions: [approach, up]}
        - release: {back_off: 0}
