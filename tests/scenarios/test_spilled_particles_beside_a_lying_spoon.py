"""Scenario "spilled particles beside a lying spoon".

In a drink serve the pours come first, and a particle or two they spill may come to rest
on the table near the spoon's head, within the margin around its box where the depth
points seen of the spoon are taken as its own (``held.grow_to_seen``). Taken for the
spoon's, such a particle stretches the held box past the spoon's real end; the stir keeps
the end of that box ``tip_clearance`` above the table, so the spoon's head stops that much
too high above the bowl's keypoint and the bowl is not stirred. With the rule
(``held.SEEN_LINK``) only points joined to those inside the box by a chain of close points
count as the spoon's: the box ends where the spoon does. (That the spoon's own points
outside its prior box still grow it, with the rule in place, is scenario "scanned spoon
outside its prior box".)
"""

from __future__ import annotations

import numpy as np

from acfbt.skills.motion.held import (
    SEEN_BOX_MARGIN,
    SEEN_LINK,
    TABLE_FILTER_Z,
    grow_to_seen,
    held_box_in_tcp,
    reach_beyond,
)

from .test_scanned_spoon_outside_its_prior_box import TABLE_Z, beyond_box, pinched, scanned_spoon

PARTICLE_RADIUS = 0.0045  # the liquid's particles are 9 mm across


def particle_beside_the_head(acfs) -> np.ndarray:
    """Depth points on the top of a particle lying on the table diagonally off the spoon's
    head: 3.7 cm beyond the scoop keypoint along the spoon, 3.3 cm to its side."""
    along = acfs.part("stir").axis
    side = np.cross([0.0, 0.0, 1.0], along)
    centre = acfs.part("scoop").keypoint + 0.037 * along + 0.033 * side
    centre[2] = TABLE_Z + PARTICLE_RADIUS
    rng = np.random.default_rng(0)
    directions = rng.normal(size=(200, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    points = centre + PARTICLE_RADIUS * directions
    return points[points[:, 2] > TABLE_Z + TABLE_FILTER_Z]


def test_a_particle_beside_the_head_is_not_taken_for_the_spoon():
    vertices, acfs = scanned_spoon()
    spoon = vertices[vertices[:, 2] > TABLE_Z + TABLE_FILTER_Z]
    particle = particle_beside_the_head(acfs)
    real_end = float(np.max((vertices - acfs.part("scoop").keypoint) @ acfs.part("stir").axis))

    # the situation: the particle lies within the margin of the spoon's prior box, apart
    # from the spoon, and past its real end
    prior = pinched(acfs)
    gap = np.linalg.norm(particle[:, None] - spoon[None], axis=2).min()
    assert gap > SEEN_LINK
    assert np.any(beyond_box(prior, particle) < SEEN_BOX_MARGIN)
    pose, half = held_box_in_tcp(prior)
    box = prior.grasp_tcp_world @ pose
    assert np.max((particle - box[:3, 3]) @ box[:3, 0]) - half[0] > real_end - reach_beyond(
        prior, "scoop"
    )

    held = pinched(acfs)
    fitted = grow_to_seen(held, acfs, [spoon, particle], TABLE_Z)
    assert fitted == len(spoon)  # the spoon's own points, none of the particle's
    assert np.all(beyond_box(held, particle) > 0)
    assert abs(reach_beyond(held, "scoop") - real_end) < 0.004  # the box ends where it does
