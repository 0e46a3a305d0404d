"""The four-camera rig: geometry consistent with its K and extrinsics, and the noise model."""

import numpy as np

from memnav import _core
from memnav.config import SimConfig
from memnav.raster import dilate
from memnav.sim.cameras import CameraRig
from memnav.vision.sim_segmenter import SimSegmenter
from memnav.sim.world import SimWorld

EMPTY = SimWorld.__new__(SimWorld)
EMPTY.geometry = _core.PolygonWorld([])



def rig_of(count, p_miss, p_false, p_bleed, bleed_px):
    """A rig of exact silhouettes through the given noise."""
    return CameraRig(SimConfig(cameras=count, camera_p_miss=p_miss, camera_p_false=p_false, camera_p_bleed=p_bleed,
                               camera_bleed_px=bleed_px, camera_masks="exact"))

def project(frame, point_world):
    T = np.linalg.inv(frame.camera_to_world)
    p = T[:3, :3] @ point_world + T[:3, 3]
    if p[2] <= 0:
        return None
    uvw = frame.K @ p
    return uvw[:2] / uvw[2]


def test_each_person_lands_in_the_camera_its_bearing_says_at_the_projected_pixel():
    rig = rig_of(4, 0.0, 0.0, 0.0, 0)
    people = [_core.Cylinder(np.array(c), 0.3, 1.7, k) for k, c in
              enumerate([(4.0, 0.5), (-0.5, 5.0), (-6.0, -1.0), (1.0, -3.0)])]
    frames = rig.render(EMPTY, people, 0.0, 0.0, 0.0, np.random.default_rng(0))
    assert [f.ids for f in frames] == [[0], [1], [2], [3]]  # front, left, back, right
    for f, p in zip(frames, people):
        u, v = project(f, np.array([p.center[0], p.center[1], 1.0]))  # a point on the axis, 1 m up
        assert f.masks[0][int(v), int(u)]
        assert np.isfinite(f.depth[int(v), int(u)])


def test_noise_model_misses_invents_and_bleeds():
    person = [_core.Cylinder(np.array([3.0, 0.0]), 0.3, 1.7, 7)]
    wall = SimWorld.__new__(SimWorld)
    wall.geometry = _core.PolygonWorld([_core.Prism(np.array([[6.0, -3], [6.5, -3], [6.5, 3], [6.0, 3]]), 0, 2.5)])
    rng = np.random.default_rng(1)
    missed = rig_of(1, 1.0, 0.0, 0.0, 3).render(
        wall, person, 0, 0, 0, rng)[0]
    assert missed.ids == [] and missed.truth_ids == [7]
    exact = rig_of(1, 0.0, 0.0, 0.0, 0).render(wall, person, 0, 0, 0, rng)[0]
    bled = rig_of(1, 0.0, 0.0, 1.0, 3).render(wall, person, 0, 0, 0, rng)[0]
    assert bled.masks[0].sum() > exact.masks[0].sum() and (bled.masks[0] | exact.masks[0]).sum() == bled.masks[0].sum()
    false = rig_of(1, 0.0, 1.0, 0.0, 0).render(wall, person, 0, 0, 0, rng)[0]
    assert false.ids == [7, -1]
    static = np.asarray(_core.Camera(_core.CameraConfig()).render(wall.geometry, person, np.zeros(2), 0.0).kind)
    assert np.all(static[false.masks[1]] == int(_core.HitKind.STATIC))
    assert false.rgb.dtype == np.uint8 and false.rgb.shape == (240, 320, 3)


def test_a_bled_mask_is_the_whole_pictures_silhouette_spread_onto_all_but_the_other_person():
    people = [_core.Cylinder(np.array([4.0, 0.1]), 0.3, 1.7, 2), _core.Cylinder(np.array([5.0, -0.5]), 0.3, 1.7, 5)]
    wall = SimWorld.__new__(SimWorld)
    wall.geometry = _core.PolygonWorld([_core.Prism(np.array([[8.0, -3], [8.5, -3], [8.5, 3], [8.0, 3]]), 0, 2.5)])
    frame = rig_of(1, 0.0, 0.0, 1.0, 4).render(wall, people, 0, 0, 0, np.random.default_rng(0))[0]
    person = frame.kind == int(_core.HitKind.PERSON)
    assert frame.ids == [2, 5]
    for pid, mask in zip(frame.ids, frame.masks):
        expected = dilate(person & (frame.object == pid), 4) & ~(person & (frame.object != pid))
        assert np.array_equal(mask, expected)
    # The two are this close in the image: the nearer one's spread would reach the other.
    assert (dilate(person & (frame.object == 2), 4) & person & (frame.object == 5)).any()


def detector_rig(**overrides):
    return CameraRig(SimConfig(cameras=1, camera_p_miss=0.0, camera_p_false=0.0, camera_p_bleed=0.0,
                               camera_masks="detector", **overrides))


def miss_rate(rig, world, person, frames=300, conf=0.25):
    rng = np.random.default_rng(3)
    segmenter = SimSegmenter(conf=conf)
    return np.mean([not segmenter.segment(rig.render(world, person, 0.0, 0.0, 0.0, rng)) for _ in range(frames)])


def test_detector_masks_miss_far_people_more_often():
    rig = detector_rig()
    rates = [miss_rate(rig, EMPTY, [_core.Cylinder(np.array([d, 0.0]), 0.3, 1.7, 0)]) for d in (3.0, 6.0, 9.0, 12.0, 16.0)]
    assert rates[0] < 0.01 and rates[-1] > 0.6
    assert all(b >= a - 0.03 for a, b in zip(rates, rates[1:])), rates
    # At the height that scores 0.5 (camera_score_height px tall, 1.7 m: 9 m here) a threshold
    # of 0.5 misses about half.
    at_half = miss_rate(rig, EMPTY, [_core.Cylinder(np.array([160 * 1.7 / 30, 0.0]), 0.3, 1.7, 0)], conf=0.5)
    assert 0.4 < at_half < 0.6
    # The exact silhouettes miss no one at any distance.
    exact = rig_of(1, 0.0, 0.0, 0.0, 0)
    assert miss_rate(exact, EMPTY, [_core.Cylinder(np.array([16.0, 0.0]), 0.3, 1.7, 0)]) == 0.0


def test_detector_masks_miss_a_mostly_hidden_person_and_jitter_the_edge():
    person = [_core.Cylinder(np.array([4.0, 0.0]), 0.3, 1.7, 0)]
    # A 1.28 m high counter 2 m ahead hides the person below 1.56 m: 8 % of it is seen.
    counter = SimWorld.__new__(SimWorld)
    counter.geometry = _core.PolygonWorld([_core.Prism(np.array([[2.0, -1], [2.3, -1], [2.3, 1], [2.0, 1]]), 0, 1.28)])
    rig = detector_rig()
    assert miss_rate(rig, EMPTY, person) < 0.01
    assert miss_rate(rig, counter, person) > 0.9
    # The jittered mask differs from the silhouette only within a pixel of its edge.
    rng = np.random.default_rng(0)
    ragged = rig.render(EMPTY, person, 0.0, 0.0, 0.0, rng)[0]
    exact = rig_of(1, 0.0, 0.0, 0.0, 0).render(EMPTY, person, 0.0, 0.0, 0.0, rng)[0].masks[0]
    changed = ragged.masks[0] ^ exact
    assert changed.any() and not (changed & ~(dilate(exact, 1) & dilate(~exact, 1))).any()
    assert 0.0 < ragged.scores[0] < 1.0


def test_jitter_with_the_masks_bounds_given_draws_the_same_edge_as_with_them_found():
    from memnav.sim.detector_masks import DetectorMasks

    detector = DetectorMasks.from_config(SimConfig(camera_masks="detector", camera_edge_jitter_px=2))
    mask = np.zeros((60, 80), dtype=bool)
    mask[10:31, 50:79] = True  # up to one column from the image's right edge
    mask[30, 40:50] = True
    found = detector.jitter(mask, np.random.default_rng(3))
    given = detector.jitter(mask, np.random.default_rng(3), bounds=(10, 31, 40, 79))
    assert np.array_equal(found, given) and not np.array_equal(found, mask)
