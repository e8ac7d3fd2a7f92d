#pragma once
/// @file segmentation.h
/// Point clouds to objects on tables (thesis chapter 4), with PCL and no ROS: the robots'
/// own points removed (their links' shapes, padded), the workspace cropped, a voxel grid,
/// horizontal support planes by RANSAC, Euclidean clusters standing on them, each
/// classed as a cylinder or a box by which outline fits its top better, with its
/// dimensions and its pose on the support. World frame, metres.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ssg_core/geometry.h"

namespace ssg_perception
{
struct SegmentOptions
{
  Eigen::AlignedBox3d workspace{Eigen::Vector3d(-5, -5, 0.05), Eigen::Vector3d(5, 5, 2.5)};  ///< kept [m]
  double self_padding = 0.03;     ///< the robots' link shapes grown by this [m]
  double voxel = 0.01;            ///< voxel grid leaf [m]
  double plane_tolerance = 0.01;  ///< RANSAC inlier distance [m]
  double plane_tilt = 0.1;        ///< a support's normal within this of vertical [rad]
  int min_plane_points = 300;     ///< smaller planes are not supports
  double min_plane_fill = 0.3;    ///< nor those whose points fill less of their xy extent
  int max_planes = 4;
  double cluster_tolerance = 0.02;  ///< Euclidean clustering [m]
  int min_cluster_points = 30;
  double max_object_height = 0.5;   ///< above a support [m]
  double top_band = 0.012;          ///< the top face: within this of a cluster's highest point [m]
};

/// A horizontal support (a table top).
struct Support
{
  double height = 0.0;  ///< z of the plane [m]
  Eigen::AlignedBox2d extent;  ///< its inliers' xy extent
  int points = 0;
};

/// An object standing on a support.
struct DetectedObject
{
  ssg::Shape shape;  ///< CYLINDER (radius, length) or BOX (x, y, z sizes in its frame)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< its centre; z up, for a box x along its longer side
  int support = -1;                      ///< index into Segmentation::supports
  int points = 0;                        ///< in the cluster (after the voxel grid)
  double cylinder_rms = 0.0, box_rms = 0.0;  ///< how well each outline fits its top [m]
  std::vector<Eigen::Vector3f> cloud;        ///< its points (after the voxel grid)
};

/// The index of the first of @p models (the objects to be manipulated, known by their
/// shapes) that @p shape (a detection's) is: the same class, every dimension within
/// @p tolerance (a box's sides in either order); -1 if none.
int matchingModel(const ssg::Shape& shape, const std::vector<ssg::Shape>& models, double tolerance = 0.015);
/// The pose of @p model (a scene object's shape, its sides in the scene's order) that a
/// detection of it at @p detected (x along its longer side) shows: turned a quarter
/// about z where the model's x side is the shorter one.
Eigen::Isometry3d poseForModel(const Eigen::Isometry3d& detected, const ssg::Shape& model);

struct Segmentation
{
  std::vector<Support> supports;
  std::vector<DetectedObject> objects;
  /// What stands on no support (a box on the floor, something held up), in Euclidean
  /// clusters of min_cluster_points or more, each as its axis-aligned box (BOX, support
  /// -1): obstacles, with the supports' own sides among them.
  std::vector<DetectedObject> loose;
  /// Every point (after the voxel grid) that is not an object's: the supports', what
  /// stands above none, the clusters too small to be objects. The obstacles.
  std::vector<Eigen::Vector3f> rest;
  /// Every point that is not the robots' own, before the crop and the voxel grid: what
  /// the obstacle map's rays go to (they clear the workspace on their way to what lies
  /// beyond it).
  std::vector<Eigen::Vector3f> seen;
  int points_in = 0, after_self = 0, after_crop = 0, after_voxel = 0;
  /// Per stage [ms]: self filter and crop, voxel grid, planes, clusters, fits.
  double t_filter = 0, t_voxel = 0, t_planes = 0, t_clusters = 0, t_fit = 0;
};

/// Segments @p points (world frame; NaN points are skipped), with the robots' links as
/// @p self (their shapes at their current poses).
Segmentation segment(const std::vector<Eigen::Vector3f>& points, const std::vector<ssg::Obstacle>& self,
                     const SegmentOptions& options = SegmentOptions());

/// The fits on a cluster's top outline (xy), for tests: circle (centre, radius) and
/// smallest rectangle (centre, half sizes, angle of its first side), each with the RMS
/// distance of the outline to it.
struct OutlineFit
{
  Eigen::Vector2d circle_centre = Eigen::Vector2d::Zero();
  double radius = 0.0, circle_rms = 0.0;
  Eigen::Vector2d rect_centre = Eigen::Vector2d::Zero(), rect_half = Eigen::Vector2d::Zero();
  double rect_angle = 0.0, rect_rms = 0.0;
};
OutlineFit fitOutline(const std::vector<Eigen::Vector2d>& xy);
}  // namespace ssg_perception

#include <functional>
#include <optional>
#include <urdf_model/model.h>

#include "ssg_core/world.h"

namespace ssg_perception
{
/// Whether @p p lies within @p margin of @p shape (its bounding ball first: the self
/// filter's and the obstacles' test of a point against a link or a gripper's ball).
inline bool withinOf(const ssg::Obstacle& shape, const Eigen::Vector3d& p, double margin)
{
  return (p - shape.center()).norm() <= shape.shape.boundingRadius() + margin && shape.distance(p) <= margin;
}

/// A robot's links as shapes in the world, for the self filter: each link's collision
/// primitives at the pose @p link_pose gives it (by URDF link name; links it has no pose
/// for are left out).
std::vector<ssg::Obstacle> linkShapes(const urdf::ModelInterface& model, const std::string& robot,
                                      const std::function<std::optional<Eigen::Isometry3d>(const std::string&)>& link_pose);
/// Every robot of @p world's scene as linkShapes has it, @p frame_pose giving each link's
/// pose by its frame, "<robot>/<link>" (as the simulator's tf names them).
std::vector<ssg::Obstacle> robotShapes(
    const ssg::World& world, const std::function<std::optional<Eigen::Isometry3d>(const std::string&)>& frame_pose);
/// The arms' workspace: the box round their reach spheres, from 2 cm above the floor
/// (the floor is not an obstacle); empty for a world without arms.
Eigen::AlignedBox3d armsWorkspace(const ssg::World& world);
}  // namespace ssg_perception

namespace ssg_perception
{
/// Keeps each object's id from frame to frame: a detection takes the id of the nearest
/// object of the frame before of the same class within @p reach, else a new one
/// ("object_<n>", n counting up).
class ObjectTracker
{
public:
  explicit ObjectTracker(double reach = 0.05) : reach_(reach) {}
  /// The ids of @p objects, in their order.
  std::vector<std::string> update(const std::vector<DetectedObject>& objects);

private:
  struct Known
  {
    std::string id;
    ssg::Shape::Type type;
    Eigen::Vector3d position;
  };
  double reach_;
  std::vector<Known> known_;
  int next_ = 0;
};
}  // namespace ssg_perception
