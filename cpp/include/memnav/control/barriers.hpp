#pragma once
// Barriers: the environment clusters the robot cannot pass between, taken together. The
// stage's confinement indicator reads a barrier where the paper reads a cluster, because
// the grid and the clustering cut one wall into several clusters where rays graze it.

#include <vector>

#include "memnav/field/field_set.hpp"

namespace memnav {

/// The environment clusters the robot cannot pass between, as barriers: entries whose
/// points come closer than `gap` to each other share a barrier. A wall that the grid or the
/// clustering cut into pieces at a grazing ray is one barrier; the legs of a row of shelves,
/// the two walls of a corridor or the jambs of a door are not.
struct Barriers {
  std::vector<int> of_entry;  ///< the barrier of each FieldSet entry: its lowest entry index (-1: not environment)
};

/// Groups the environment entries of `fields` into barriers (see Barriers).
Barriers group_barriers(const FieldSet& fields, double gap);

/// The widest gap between two clusters that the robot of radius `robot_radius` [m] cannot
/// drive through with margin `margin` [m] (delta_normal): 2 (r + delta) [m].
double impassable_gap(double robot_radius, double margin);

}  // namespace memnav
