"""GPDF bias: its distance, and its clearance, against the true Euclidean distance for
standard shapes.

    .venv/bin/python bench/gpdf_bias.py        # prints the markdown table of docs/fields.md
"""

from __future__ import annotations

import numpy as np

import memnav
from memnav.reference.shapes import SHAPES, boundary_points, true_distance

DISTANCES = (0.05, 0.25, 0.5, 1.0, 2.0, 5.0)
# Where to leave each shape: a boundary point and the outward direction there.
PROBES = {
    "wall 3.2 m": ((0.0, 0.0), (0.0, 1.0)),
    "two parallel walls 3.2 m, 1 m apart": ((0.0, 0.5), (0.0, 1.0)),
    "L 2 x 2 m": ((1.0, 0.0), (0.0, -1.0)),
    "box 1 x 1 m": ((0.5, 0.0), (1.0, 0.0)),
    "circle r 0.5 m": ((0.5, 0.0), (1.0, 0.0)),
}


def main():
    rng = np.random.default_rng(1)
    print(f"GPDF distance [m] at true distances {', '.join(str(d) for d in DISTANCES)} m along the outward "
          "normal; L = 0.2 m, noise 1e-6, offset 0; n_s points spaced evenly along the outline.\n")
    head = " | ".join(f"{d} m" for d in DISTANCES)
    print(f"| shape | n_s | {head} | worst over-estimate beyond 0.2 m [m] |")
    print("|---|---|" + "---|" * len(DISTANCES) + "---|")
    for name, shape in SHAPES.items():
        for n_s in (100, 200, 400):
            field = memnav.Gpdf(boundary_points(shape, n_s))
            start, normal = (np.asarray(v, float) for v in PROBES[name])
            q = start + np.outer(DISTANCES, normal)
            cells = " | ".join(f"{v:.3f}" for v in field.distance(q))
            rand = rng.uniform(-8, 8, (20000, 2))
            d_true = true_distance(shape, rand)
            keep = d_true >= 0.2
            worst = np.max(field.distance(rand[keep]) - d_true[keep])
            print(f"| {name} | {n_s} | {cells} | {worst:+.4f} |")
    print_clearance_table()


def print_clearance_table():
    """The clearance (what barriers can be built on) at the same probes, and between two walls of
    one set, where the GPDF reads least."""
    print("\nClearance [m] at the same probes (n_s = 200), and in the middle of an aisle between two "
          "3.2 m walls of one set:\n")
    head = " | ".join(f"{d} m" for d in DISTANCES)
    print(f"| shape | {head} | largest gap [m] |")
    print("|---|" + "---|" * len(DISTANCES) + "---|")
    for name, shape in SHAPES.items():
        field = memnav.Gpdf(boundary_points(shape, 200))
        start, normal = (np.asarray(v, float) for v in PROBES[name])
        cells = " | ".join(f"{v:.3f}" for v in field.clearance(start + np.outer(DISTANCES, normal)))
        print(f"| {name} | {cells} | {field.largest_gap:.3f} |")
    print("\n| aisle width [m] | true half-width [m] | GPDF [m] | clearance [m] |")
    print("|---|---|---|---|")
    for width in (0.91, 1.2, 2.0):
        walls = [np.array([[-1.6, 0.0], [1.6, 0.0]]), np.array([[-1.6, width], [1.6, width]])]
        field = memnav.Gpdf(boundary_points(walls, 200))
        centre = np.array([0.0, width / 2])
        print(f"| {width:.2f} | {width / 2:.3f} | {field.distance(centre):.3f} | {field.clearance(centre):.3f} |")


if __name__ == "__main__":
    main()
