#include "ssg_perception/perception_node.h"

#include <ssg_msgs/OctomapBinary.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "ssg_planner/conversions.h"
#include "ssg_planner/markers.h"
#include "ssg_planner/node_util.h"

namespace ssg_perception
{
namespace
{
double positive(const ros::NodeHandle& pnh, const std::string& name, double fallback)
{
  double v = fallback;
  pnh.param(name, v, fallback);
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::runtime_error("parameter ~" + name + " must be finite and > 0");
  return v;
}
}  // namespace

PerceptionNode::PerceptionNode(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), pnh_(pnh), world_(ssg::loadWorld(pnh))
{
  frame_ = world_.scene().frame;
  seg_.voxel = positive(pnh_, "voxel", seg_.voxel);
  seg_.self_padding = positive(pnh_, "self_padding", seg_.self_padding);
  ObstacleMapOptions mo;
  mo.resolution = positive(pnh_, "resolution", mo.resolution);
  mo.max_range = positive(pnh_, "max_range", mo.max_range);
  const Eigen::AlignedBox3d box = armsWorkspace(world_);
  if (!box.isEmpty())
  {
    seg_.workspace = box;
    mo.bounds = box;
  }
  map_ = std::make_unique<ObstacleMap>(mo);
  for (const auto& o : world_.scene().objects)
    models_.push_back(o.shape);
  pnh_.param("supports_in_octree", supports_in_octree_, false);
  last_.stale = true;
  last_.message = "no cloud yet";
  objects_pub_ = nh_.advertise<ssg_msgs::DetectedObjects>("detected_objects", 1, true);
  map_pub_ = nh_.advertise<ssg_msgs::OctomapBinary>("octomap", 1, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("perception_markers", 1, true);
  cloud_sub_ = nh_.subscribe("cloud", 1, &PerceptionNode::onCloud, this);
  ROS_INFO("perception: scene '%s', workspace [%.2f %.2f %.2f] .. [%.2f %.2f %.2f], voxel %.3f m, octree %.3f m",
           world_.scene().name.c_str(), seg_.workspace.min().x(), seg_.workspace.min().y(), seg_.workspace.min().z(),
           seg_.workspace.max().x(), seg_.workspace.max().y(), seg_.workspace.max().z(), seg_.voxel, mo.resolution);
}

void PerceptionNode::stale(const std_msgs::Header& header, const std::string& why)
{
  ROS_WARN_THROTTLE(5.0, "perception: cloud in '%s' at %.3f: %s; outputs stale", header.frame_id.c_str(),
                    header.stamp.toSec(), why.c_str());
  last_.stale = true;
  last_.message = why;
  objects_pub_.publish(last_);
  publishMap(last_.header.stamp, true);
}

void PerceptionNode::publishMap(const ros::Time& stamp, bool is_stale)
{
  ssg_msgs::OctomapBinary m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_;
  m.resolution = map_->tree().getResolution();
  const std::string bin = map_->binary();
  m.data.resize(bin.size());
  std::memcpy(m.data.data(), bin.data(), bin.size());
  m.stale = is_stale;
  map_pub_.publish(m);
}

void PerceptionNode::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg)
{
  try
  {
    // ---- the cloud as it must be ----------------------------------------------------------
    if (msg->width == 0 || msg->height == 0)
      return stale(msg->header, "empty cloud");
    if (msg->height == 1)
      return stale(msg->header, "unorganised cloud (height 1): a camera's organised cloud is wanted");
    int off[3] = {-1, -1, -1};
    for (const auto& f : msg->fields)
      for (int k = 0; k < 3; ++k)
        if (f.name == std::string(1, "xyz"[k]) && f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1)
          off[k] = static_cast<int>(f.offset);
    if (off[0] < 0 || off[1] < 0 || off[2] < 0)
      return stale(msg->header, "no x, y, z float32 fields");
    if (msg->is_bigendian || msg->point_step < 12 || msg->row_step < msg->point_step * msg->width ||
        msg->data.size() < static_cast<std::size_t>(msg->row_step) * msg->height)
      return stale(msg->header, "its data does not hold width x height points of point_step bytes");
    geometry_msgs::TransformStamped t;
    try
    {
      t = tf_.lookupTransform(frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(0.2));
    }
    catch (const tf2::TransformException& e)
    {
      return stale(msg->header, std::string("no tf from ") + frame_ + " to '" + msg->header.frame_id + "': " + e.what());
    }
    const Eigen::Isometry3f T = ssg::fromMsg(t.transform).cast<float>();
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(static_cast<std::size_t>(msg->width) * msg->height);
    for (std::uint32_t v = 0; v < msg->height; ++v)
      for (std::uint32_t u = 0; u < msg->width; ++u)
      {
        const std::uint8_t* p = &msg->data[v * msg->row_step + u * msg->point_step];
        float xyz[3];
        for (int k = 0; k < 3; ++k)
          std::memcpy(&xyz[k], p + off[k], 4);
        if (std::isfinite(xyz[0]) && std::isfinite(xyz[1]) && std::isfinite(xyz[2]))
          pts.push_back(T * Eigen::Vector3f(xyz[0], xyz[1], xyz[2]));
      }
    if (pts.empty())
      return stale(msg->header, "no valid point (all NaN)");
    // ---- the robots' links where tf has them -----------------------------------------------
    int missing = 0;
    const std::vector<ssg::Obstacle> self = robotShapes(world_, [&](const std::string& link_frame) {
      try
      {
        return std::optional<Eigen::Isometry3d>(
            ssg::fromMsg(tf_.lookupTransform(frame_, link_frame, msg->header.stamp, ros::Duration(0.05)).transform));
      }
      catch (const tf2::TransformException&)
      {
        ++missing;
        return std::optional<Eigen::Isometry3d>();
      }
    });
    if (missing > 0)
      ROS_WARN_THROTTLE(10.0, "perception: %d robot links not on tf; their points are not filtered out", missing);
    // ---- segment, track, map --------------------------------------------------------------
    const Segmentation seg = segment(pts, self, seg_);
    const auto ids = tracker_.update(seg.objects);
    ssg_msgs::DetectedObjects out;
    out.header.stamp = msg->header.stamp;
    out.header.frame_id = frame_;
    for (std::size_t k = 0; k < seg.objects.size(); ++k)
      out.objects.push_back(ssg::toMsg(ssg::Obstacle{ids[k], seg.objects[k].shape, seg.objects[k].pose}));
    for (const auto& s : seg.supports)
      out.support_heights.push_back(s.height);
    last_ = out;
    objects_pub_.publish(out);
    // the obstacles: all but the objects to be manipulated (the scene's, known by their
    // shapes); a box that falls in stands on the table as an object would, and is one
    std::vector<ssg::Obstacle> held_out;  // the objects to be manipulated, 1.5 cm larger
    for (const auto& d : seg.objects)
      if (matchesModel(d, models_))
        held_out.push_back(ssg::Obstacle{"", d.shape, d.pose});
    std::vector<Eigen::Vector3f> obstacles;
    obstacles.reserve(seg.seen.size());
    for (const auto& p : seg.seen)
    {
      bool object = false;
      for (const auto& h : held_out)
        object = object || h.distance(p.cast<double>()) <= 0.015;
      // a support's top is left out (without ~supports_in_octree): its voxels stand up to
      // a voxel above it, and an object resting there would be inside them; the tables
      // are the scene's bodies
      for (const auto& sup : seg.supports)
        object = object || (!supports_in_octree_ && std::abs(p.z() - sup.height) <= map_->tree().getResolution() &&
                            sup.extent.exteriorDistance(Eigen::Vector2d(p.x(), p.y())) <= seg_.cluster_tolerance);
      if (!object)
        obstacles.push_back(p);
    }
    map_->insert(obstacles, T.translation().cast<double>());
    publishMap(msg->header.stamp, false);
    // markers: the objects, and the occupied voxels as one cube list
    std::vector<ssg::Obstacle> shown;
    for (std::size_t k = 0; k < seg.objects.size(); ++k)
      shown.push_back(ssg::Obstacle{ids[k], seg.objects[k].shape, seg.objects[k].pose});
    std_msgs::ColorRGBA green, grey;
    green.g = 0.9f, green.r = 0.2f, green.b = 0.2f, green.a = 0.8f;
    grey.r = grey.g = grey.b = 0.7f, grey.a = 0.5f;
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(ssg::deleteAll(frame_, msg->header.stamp));
    const auto objs = ssg::bodyMarkers(shown, "detected_objects", green, frame_, msg->header.stamp);
    markers.markers.insert(markers.markers.end(), objs.markers.begin(), objs.markers.end());
    visualization_msgs::Marker voxels;
    voxels.header = out.header;
    voxels.ns = "occupied_voxels";
    voxels.type = visualization_msgs::Marker::CUBE_LIST;
    voxels.pose.orientation.w = 1.0;
    voxels.scale.x = voxels.scale.y = voxels.scale.z = map_->tree().getResolution();
    voxels.color = grey;
    for (const auto& c : map_->occupied())
      voxels.points.push_back(ssg::toMsg(c));
    markers.markers.push_back(voxels);
    markers_pub_.publish(markers);
  }
  catch (const std::exception& e)  // a node never dies on a bad message
  {
    stale(msg->header, std::string("unexpected failure: ") + e.what());
  }
}
}  // namespace ssg_perception
