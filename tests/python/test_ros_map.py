"""ROS map_server import and export."""

import tracemalloc

import numpy as np
import pytest

import memnav
from memnav.io import grid_to_ros_map, load_ros_map, read_ros_map, save_ros_map, write_ros_map
from memnav.io.ros_map import RosMap
from memnav.sim.scenarios import load_world
from conftest import planar_scan, sensor_pose


def test_round_trip_keeps_occupancy(tmp_path, room_walls):
    grid = memnav.OccupancyGrid()
    for _ in range(6):
        grid.integrate(planar_scan((0.4, -0.2), room_walls, [((1.0, 1.0), 0.3)]), sensor_pose(0.4, -0.2))
    image = save_ros_map(grid, tmp_path / "room.yaml")
    assert image.name == "room.pgm" and image.read_bytes().startswith(b"P5")
    again = load_ros_map(tmp_path / "room.yaml")
    a, b = grid.to_array(), again.to_array(grid.bounds())
    occupied = a.logodds > grid.config.l_thr
    assert occupied.sum() > 400
    np.testing.assert_array_equal(b.logodds > grid.config.l_thr, occupied)
    free = a.known & (a.logodds < np.log(0.196 / 0.804))
    np.testing.assert_array_equal(b.logodds[free], grid.config.l_min)
    unknown = ~(occupied | free)
    assert np.all(b.logodds[unknown] == grid.config.l_init)


def test_packaged_hospital_map_loads_into_a_grid():
    world = load_world("hospital")
    rosmap = read_ros_map(world.map_yaml)
    assert rosmap.shape == (1182, 543) and rosmap.resolution == 0.05
    assert rosmap.origin == pytest.approx((-13.6, -36.1, 0.0))
    grid = load_ros_map(world.map_yaml)
    # Every occupied pixel becomes an occupied cell at the same place.
    rows, cols = np.nonzero(rosmap.occupied_mask())
    pick = np.random.default_rng(0).choice(len(rows), 300, replace=False)
    for r, c in zip(rows[pick], cols[pick]):
        x = -13.6 + (c + 0.5) * 0.05
        y = -36.1 + (r + 0.5) * 0.05
        assert grid.occupied(x, y)
    assert not grid.occupied(-1.6, -4.6)  # scenario H1's start is free


def test_import_resamples_other_resolutions_and_yaw(tmp_path):
    occ = np.zeros((20, 20), np.int8)
    occ[5:8, 10:12] = 100
    occ[15:, :] = -1
    write_ros_map(RosMap(occ, 0.1, (1.0, 2.0, 0.0)), tmp_path / "coarse.yaml")
    grid = load_ros_map(tmp_path / "coarse.yaml")  # grid resolution 0.05
    assert grid.occupied(1.0 + 1.05, 2.0 + 0.55) and grid.occupied(1.0 + 1.15, 2.0 + 0.75)
    assert not grid.occupied(1.0 + 0.5, 2.0 + 0.5)
    assert grid.logodds(1.5, 2.0 + 1.7) == grid.config.l_init  # unknown rows stay unknown
    # The same map rotated by 90 degrees about its origin.
    rotated = RosMap(occ, 0.1, (1.0, 2.0, np.pi / 2))
    write_ros_map(rotated, tmp_path / "rot.yaml")
    meta = (tmp_path / "rot.yaml").read_text()
    assert "1.5707963" in meta
    g2 = load_ros_map(tmp_path / "rot.yaml")
    # Map point (1.05, 0.55) in map axes lies at origin + R(90) (1.05, 0.55) = (1 - 0.55, 2 + 1.05).
    assert g2.occupied(1.0 - 0.55, 2.0 + 1.05)


def test_trinary_scale_and_raw_modes(tmp_path):
    pixels = np.array([[0, 100, 205, 254]], dtype=np.uint8)
    (tmp_path / "m.pgm").write_bytes(b"P5\n4 1\n255\n" + pixels.tobytes())
    # Pixel v means p = (255 - v) / 255; map_server's scale mode maps p between the
    # thresholds linearly onto 0..99, so 205 (p = 0.19608, just above free_thresh) is 0.
    for mode, expected in (("trinary", [100, -1, -1, 0]), ("scale", [100, 90, 0, 0]), ("raw", [0, 100, -1, -1])):
        (tmp_path / "m.yaml").write_text(f"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: {mode}\n"
                                         "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
        got = read_ros_map(tmp_path / "m.yaml").occupancy[0].tolist()
        assert got == expected, mode


def test_missing_and_malformed_files_say_what_is_wrong(tmp_path):
    with pytest.raises(FileNotFoundError, match="map file not found"):
        read_ros_map(tmp_path / "nope.yaml")
    (tmp_path / "a.yaml").write_text("image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    with pytest.raises(FileNotFoundError, match="image not found"):
        read_ros_map(tmp_path / "a.yaml")
    (tmp_path / "b.yaml").write_text("image: x.pgm\norigin: [0, 0, 0]\n")
    with pytest.raises(ValueError, match="missing key 'resolution'"):
        read_ros_map(tmp_path / "b.yaml")


def test_export_of_an_empty_grid_is_empty():
    rosmap = grid_to_ros_map(memnav.OccupancyGrid())
    assert rosmap.occupancy.size == 0


def _pgm(path, header: bytes, pixels: bytes = b"") -> None:
    path.write_bytes(header + pixels)


def _map_yaml(tmp_path, name="m", image="m.pgm", **keys):
    values = {"image": image, "resolution": 0.05, "origin": "[0, 0, 0]", **keys}
    (tmp_path / f"{name}.yaml").write_text("".join(f"{k}: {v}\n" for k, v in values.items()))
    return tmp_path / f"{name}.yaml"


@pytest.mark.parametrize("keys, message", [
    ({"resolution": ".inf"}, "resolution must be a finite number"),
    ({"resolution": ".nan"}, "resolution must be a finite number"),
    ({"resolution": "fine"}, "resolution must be a finite number"),
    ({"resolution": "-0.05"}, "resolution must be > 0"),
    ({"origin": "[.nan, 0, 0]"}, "x must be a finite number"),
    ({"origin": "[0, 0, .inf]"}, "yaw must be a finite number"),
    ({"origin": "[1]"}, r"origin must be \[x, y\] or \[x, y, yaw\]"),
    ({"origin": "here"}, r"origin must be \[x, y\] or \[x, y, yaw\]"),
    ({"negate": "2"}, "negate must be 0 or 1"),
    ({"free_thresh": "0.7"}, "free_thresh < occupied_thresh"),
    ({"occupied_thresh": ".nan"}, "occupied_thresh must be a finite number"),
    ({"mode": "fancy"}, "unknown mode 'fancy'"),
])
def test_malformed_map_values_name_the_file_and_the_key(tmp_path, keys, message):
    _pgm(tmp_path / "m.pgm", b"P5\n2 1\n255\n", bytes([0, 254]))
    path = _map_yaml(tmp_path, **keys)
    with pytest.raises(ValueError, match=message) as e:
        read_ros_map(path)
    assert str(path) in str(e.value)


@pytest.mark.parametrize("header, pixels, message", [
    (b"P5\n2 1\n0\n", bytes([0, 0]), "maxval 0 outside 1..65535"),
    (b"P5\n0 0\n255\n", b"", "0 x 0 pixels"),
    (b"P5\n3 0\n255\n", b"", "3 x 0 pixels"),
    (b"P5\n2 1", b"", "truncated PNM header"),
    (b"P5\n2 x\n255\n", bytes([0, 0]), "malformed PNM header"),
    (b"P5\n4 1\n255\n", bytes([0, 0]), r"truncated image \(2 of 4 pixels\)"),
    (b"P2\n2 1\n100\n", b"0 200", "exceeds the header's maxval 100"),
    (b"P6\n2 1\n255\n", bytes(6), "unsupported PNM type P6"),
])
def test_malformed_images_say_what_is_wrong(tmp_path, header, pixels, message):
    _pgm(tmp_path / "m.pgm", header, pixels)
    with pytest.raises(ValueError, match=message):
        read_ros_map(_map_yaml(tmp_path))


def test_sixteen_bit_and_ascii_images_read_as_their_eight_bit_twin(tmp_path):
    eight = np.array([[0, 100, 205, 254]], dtype=np.uint8)
    _pgm(tmp_path / "a.pgm", b"P5\n4 1\n255\n", eight.tobytes())
    _pgm(tmp_path / "b.pgm", b"P5\n4 1\n65535\n", (eight.astype(">u2") * 257).tobytes())
    _pgm(tmp_path / "c.pgm", b"P2\n# a comment\n4 1\n255\n", b"0 100 205 254\n")
    got = [read_ros_map(_map_yaml(tmp_path, n, f"{n}.pgm", mode="scale")).occupancy for n in "abc"]
    assert got[0].tolist() == [[100, 90, 0, 0]]
    np.testing.assert_array_equal(got[1], got[0])
    np.testing.assert_array_equal(got[2], got[0])


def test_a_large_map_loads_in_a_few_bytes_per_pixel(tmp_path):
    # A 20000 x 20000 map once needed about 100 bytes per pixel of temporaries (40 GB).
    n = 3000
    pixels = np.full((n, n), 254, dtype=np.uint8)
    pixels[::40] = 0
    _pgm(tmp_path / "m.pgm", b"P5\n%d %d\n255\n" % (n, n), pixels.tobytes())
    tracemalloc.start()
    try:
        grid = load_ros_map(_map_yaml(tmp_path))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 4 * n * n + 40e6  # the file, its occupancy and that in world order, and one band of cells
    assert grid.occupied(0.025, (n - 1) * 0.05 + 0.025) and not grid.occupied(0.025, (n - 2) * 0.05 + 0.025)
