#pragma once
/// @file perceived_obstacles.h
/// The obstacles perception adds to the scene's map (thesis chapter 4): the detections
/// that are none of the objects to be manipulated, none of the map's bodies and nothing
/// a robot holds or touches, kept steady so that the D-SSG's weights (Def. 4.2.5) change
/// when something comes or goes, not with each frame's noise. No ROS.

#include <map>
#include <string>
#include <vector>

#include "ssg_core/geometry.h"

namespace ssg_perception
{
struct PerceivedObstacleOptions
{
  double body_margin = 0.02;   ///< a detection whose centre is this near a map body is that body [m]
  double robot_margin = 0.10;  ///< one whose centre is this near a robot link is held or being taken [m]
  int frames_to_appear = 3;    ///< seen in this many frames running before it counts
  int frames_to_vanish = 5;    ///< missed in this many frames running before it goes
  double move_tolerance = 0.02;  ///< a counted obstacle's pose is renewed when it moves farther [m]
  double size_tolerance = 0.01;  ///< or when a dimension changes by more [m]
};

/// Whether @p detection (one that matches no object to be manipulated) is one of them
/// seen in part, an arm in the way: its centre within an object's bounding radius plus
/// @p margin of where that object was last found (@p known: the objects' model shapes
/// at those poses).
bool partOfKnownObject(const ssg::Obstacle& detection, const std::vector<ssg::Obstacle>& known, double margin = 0.03);

class PerceivedObstacles
{
public:
  explicit PerceivedObstacles(PerceivedObstacleOptions options = {}) : options_(options) {}

  /// Takes one frame's detections that match no object to be manipulated (with their
  /// tracker ids), the map's bodies and the robots' links at the frame's time.
  /// @return whether obstacles() changed.
  bool update(const std::vector<ssg::Obstacle>& detections, const std::vector<ssg::Obstacle>& map_bodies,
              const std::vector<ssg::Obstacle>& robot_links);
  /// The obstacles that count, by id.
  std::vector<ssg::Obstacle> obstacles() const;

private:
  struct Track
  {
    ssg::Obstacle shown;  ///< what obstacles() gives once it counts
    int seen = 0, missed = 0;
    bool counts = false;
  };
  bool differs(const ssg::Obstacle& a, const ssg::Obstacle& b) const;

  PerceivedObstacleOptions options_;
  std::map<std::string, Track> tracks_;
};
}  // namespace ssg_perception
