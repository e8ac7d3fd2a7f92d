#pragma once
/// @file perceived_obstacles.h
/// The obstacles perception adds to the scene's map (thesis chapter 4): the detections
/// that are none of the objects to be manipulated, none of the map's bodies and nothing
/// a robot holds or touches, kept steady so that the D-SSG's weights (Def. 4.2.5) change
/// when something comes or goes, not with each frame's noise. No ROS.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ssg_core/geometry.h"
#include "ssg_core/scene.h"
#include "ssg_perception/segmentation.h"

namespace ssg_perception
{
struct PerceivedObstacleOptions
{
  double body_margin = 0.02;   ///< a detection whose centre is this near a map body is that body [m]
  double robot_margin = 0.10;  ///< one whose centre is this near a robot link is held or being taken [m]
  double match_margin = 0.05;  ///< a detection whose centre is this near an obstacle's shape is that one [m]
  int frames_to_appear = 3;    ///< seen in this many frames before it counts (not running: while it stays)
  int frames_to_vanish = 5;    ///< missed (and not still in the octree) this many frames running: it goes
  double size_tolerance = 0.01;  ///< a counted obstacle grows when frames_to_appear frames running show more of it than this [m]
};

/// Whether @p detection (one that matches no object to be manipulated) is one of them
/// seen in part, an arm in the way: its centre within an object's bounding radius plus
/// @p margin of where that object was last found (@p known: the objects' model shapes
/// at those poses).
bool partOfKnownObject(const ssg::Obstacle& detection, const std::vector<ssg::Obstacle>& known, double margin = 0.03);

/// Whether a point of @p cloud lies within @p margin of one of @p shapes (a cluster that
/// touches a robot's links, or what a gripper holds: no obstacle of its own).
bool touches(const std::vector<Eigen::Vector3f>& cloud, const std::vector<ssg::Obstacle>& shapes, double margin);

/// One frame's detections sorted (thesis chapter 4: the objects to move and the
/// obstacles, as the camera sees them).
struct SortedFrame
{
  std::vector<ssg::Obstacle> objects;  ///< every detection on a support; one of a scene object's shape as that model, posed so
  std::vector<std::string> models;     ///< per object: the scene object it is, or ""
  std::vector<ssg::Obstacle> obstacles;  ///< the obstacles seen (for PerceivedObstacles)
  std::vector<ssg::Obstacle> held_out;   ///< what the octree leaves out (mapPoints): the objects, what the grippers hold
};

/// Sorts @p seg's detections (@p ids: the tracker's, of its objects then its loose
/// clusters). A detection of a scene object's shape (matchingModel) is that object,
/// posed as its model (poseForModel), and is where it was last found from then on
/// (@p last_found, updated). One of no scene object's shape where one was found before is
/// that object seen in part (partOfKnownObject). The obstacles are the other detections
/// and the loose clusters, less what touches @p self (within 5 cm of a link) or lies in
/// one of @p tips (the balls round the arms' tips: what a gripper holds; a can held over
/// a table would stand on it from its top down).
SortedFrame sortFrame(const Segmentation& seg, const std::vector<std::string>& ids,
                      const std::vector<ssg::BodySpec>& scene_objects,
                      std::map<std::string, ssg::Obstacle>& last_found, const std::vector<ssg::Obstacle>& self,
                      const std::vector<ssg::Obstacle>& tips);

class PerceivedObstacles
{
public:
  explicit PerceivedObstacles(PerceivedObstacleOptions options = {}) : options_(options) {}

  /// Takes one frame's detections that match no object to be manipulated, the map's
  /// bodies and the robots' links at the frame's time. A detection is the obstacle its
  /// centre is near (match_margin), whatever its tracker id; an obstacle it misses stays
  /// while @p still_there says so (the octree still holds it: an arm in front of it
  /// hides it, it has not gone). @return whether obstacles() changed.
  bool update(const std::vector<ssg::Obstacle>& detections, const std::vector<ssg::Obstacle>& map_bodies,
              const std::vector<ssg::Obstacle>& robot_links,
              const std::function<bool(const ssg::Obstacle&)>& still_there = nullptr);
  /// The obstacles that count, ids "obstacle_<n>", each its own for as long as it stays:
  /// all that was seen of it (a box round its views once one showed more than the first).
  std::vector<ssg::Obstacle> obstacles() const;

private:
  struct Track
  {
    ssg::Obstacle shown;  ///< what obstacles() gives once it counts
    int seen = 0, missed = 0, changed = 0;
    bool counts = false;
  };

  PerceivedObstacleOptions options_;
  std::map<int, Track> tracks_;
  int next_ = 0;
};
}  // namespace ssg_perception
