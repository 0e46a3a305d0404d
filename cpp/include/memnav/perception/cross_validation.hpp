#pragma once
// The two cross-checks of the paper's Sec. III-B between the LiDAR branch and the camera
// branch, after projecting the band points into every camera:
// - false-positive suppression: a circle-like candidate stays only when at least a
//   fraction `tau` of its points that some camera sees fall inside a person mask (a pillar
//   of a person's shape has none);
// - false-negative recovery: a mask that matches no kept candidate (a person the geometry
//   merged into a wall) adds p_image, its point whose pixel lies nearest the mask's pixel
//   centroid. The mask centroid, not the centroid of the points inside, because a mask that
//   bleeds past the person's outline takes in points far behind it.
// A mask shows the nearest person in it. Its points more than `mask_depth` behind the
// nearest candidate in it are not on that person: within the person's bearing extent the
// person hides them from the camera (the LiDAR saw them between the legs), and they count
// as seen by no camera; beside it the camera saw them past the edge the mask overhangs, and
// they count as seen and outside the mask.
// A recovered person is placed by a circle of `person_radius` through the mask's points
// near p_image (the arc the LiDAR saw of it). A mask whose width, at the depth of its
// p_image, is no person's adds nothing: too wide, p_image is on the wall behind a person
// the LiDAR could not see; too narrow (and not cut by the image's side), p_image is on
// something in front of them, such as the desk a person stands behind. Recovered detections of one person seen by two cameras (a seam) are merged.

#include <vector>

#include "memnav/perception/instance_mask.hpp"
#include "memnav/perception/lidar_detector.hpp"
#include "memnav/perception/pinhole_camera.hpp"

namespace memnav {

struct CrossCheckConfig {
  double tau = 0.5;
  int min_seen_points = 3;
  bool keep_unverified = true;  // safer than dropping a person
  int person_class = 0;
  int min_mask_points = 2;
  double match_distance = 0.6;
  double merge_distance = 0.6;
  double person_radius = 0.3;
  double mask_depth = 1.0;
  double min_person_width = 0.25;
  double max_person_width = 1.2;
  static const Settings<CrossCheckConfig>& settings();
  void validate() const;
};

inline const Settings<CrossCheckConfig>& CrossCheckConfig::settings() {
  static const auto table = Settings<CrossCheckConfig>("perception", "CrossCheckConfig")
      .real(MEMNAV_MEMBER(CrossCheckConfig, tau), "", Range().ge(0.0).le(1.0),
            "fraction of a candidate's seen points inside a person mask to keep it")
      .integer(MEMNAV_MEMBER(CrossCheckConfig, min_seen_points), "", Range().ge(1).le(10000),
               "a candidate fewer camera-seen points back is unverified")
      .flag(MEMNAV_MEMBER(CrossCheckConfig, keep_unverified), "keep candidates no camera sees (false: drop them)")
      .integer(MEMNAV_MEMBER(CrossCheckConfig, person_class), "", Range().ge(0).le(10000),
               "segmenter class id of a person (COCO: 0)")
      .integer(MEMNAV_MEMBER(CrossCheckConfig, min_mask_points), "", Range().ge(1).le(10000),
               "LiDAR points a mask needs inside it to give p_image")
      .real(MEMNAV_MEMBER(CrossCheckConfig, match_distance), "m", Range().gt(0.0).le(5.0),
            "p_image this close to a kept candidate is that candidate")
      .real(MEMNAV_MEMBER(CrossCheckConfig, merge_distance), "m", Range().ge(0.0).le(5.0),
            "recovered detections this close are one person (camera seams)")
      .real(MEMNAV_MEMBER(CrossCheckConfig, person_radius), "m", Range().gt(0.0).le(3.0),
            "radius of a person recovered from a mask")
      .real(MEMNAV_MEMBER(CrossCheckConfig, mask_depth), "m", Range().gt(0.0).le(100.0),
            "a mask's points farther than this behind the near side of the nearest candidate in it are not on that "
            "person: hidden by them from the camera (within their bearing extent) or seen past the mask's edge "
            "(beside them); a person's depth with the legs apart in a stride, and the circle fit's error")
      .real(MEMNAV_MEMBER(CrossCheckConfig, min_person_width), "m", Range().ge(0.0).le(10.0),
            "a mask narrower than this at its p_image's depth (and not cut by the image side) recovers no one",
            "< perception.max_person_width")
      .real(MEMNAV_MEMBER(CrossCheckConfig, max_person_width), "m", Range().gt(0.0).le(10.0), "nor one wider than this");
  return table;
}

enum class DetectionSource {
  Fused,       ///< circle candidate confirmed by a mask
  Unverified,  ///< circle candidate no camera saw (or LiDAR alone)
  Recovered,   ///< from a mask's p_image, geometry found no circle there
};

struct Detection {
  Vec2 position = Vec2::Zero();  ///< world xy [m]
  double radius = 0.3;           ///< [m]
  DetectionSource source = DetectionSource::Unverified;
  double mask_fraction = 0.0;    ///< of the candidate's seen points inside person masks
  int cluster = -1;              ///< LiDAR cluster, -1 for recovered detections
};

/// What became of one mask.
struct MaskOutcome {
  int points = 0;                 ///< band points projecting inside
  bool has_p_image = false;
  Vec3 p_image = Vec3::Zero();    ///< world [m]
  int detection = -1;             ///< the detection it confirmed or created, -1 none
  bool implausible = false;       ///< too wide or narrow for p_image's depth: no detection from it
};

struct CrossCheckResult {
  std::vector<Detection> detections;
  std::vector<MaskOutcome> masks;  ///< per input mask
  int suppressed = 0;              ///< circle candidates dropped as false positives
  int recovered = 0;               ///< detections added from masks
  int implausible = 0;             ///< masks too wide or narrow for the depth of their p_image
  int projected = 0;               ///< (point, camera) pairs landing inside an image
};

class CrossValidator {
 public:
  explicit CrossValidator(const CrossCheckConfig& config = CrossCheckConfig{});
  const CrossCheckConfig& config() const { return config_; }

  /// `points` the scan in the sensor frame and `lidar` the LiDAR branch's output for it;
  /// `masks[k].camera()` indexes `cameras`. With no cameras every candidate is unverified:
  /// the LiDAR-only fallback. Throws std::invalid_argument for a mask naming a missing
  /// camera or of a size other than its camera's image.
  CrossCheckResult run(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world, const LidarDetections& lidar,
                       const std::vector<PinholeCamera>& cameras, const std::vector<InstanceMask>& masks) const;

 private:
  CrossCheckConfig config_;
};

}  // namespace memnav
