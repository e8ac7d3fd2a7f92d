#include "ssg_perception/perception_node.h"

#include <ssg_msgs/OctomapBinary.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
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
/// Whether @p o's centre is within @p d of one of @p sent's: a thing two cameras see, again.
bool again(const ssg::Obstacle& o, const std::vector<ssg::Obstacle>& sent, double d)
{
  return std::any_of(sent.begin(), sent.end(), [&](const ssg::Obstacle& e) { return (e.center() - o.center()).norm() < d; });
}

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
  pnh_.param("supports_in_octree", supports_in_octree_, false);
  tip_clearance_ = positive(pnh_, "tip_clearance", 0.15);
  bool publish_obstacles = true;
  pnh_.param("publish_obstacles", publish_obstacles, true);
  map_bodies_ = world_.scene().obstacles();
  std::vector<std::string> clouds{"cloud"};
  pnh_.param("clouds", clouds, clouds);
  if (clouds.empty())
    throw std::runtime_error("parameter ~clouds must name at least one cloud topic");
  objects_pub_ = nh_.advertise<ssg_msgs::DetectedObjects>("detected_objects", 1, true);
  map_pub_ = nh_.advertise<ssg_msgs::OctomapBinary>("octomap", 1, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("perception_markers", 1, true);
  if (publish_obstacles)
  {
    obstacles_pub_ = nh_.advertise<ssg_msgs::ObstacleArray>("obstacles", 1, true);
    publishObstacles(ros::Time::now());  // the map, until something more is seen
  }
  std::string topics;
  for (std::size_t k = 0; k < clouds.size(); ++k)
  {
    View& v = views_.emplace_back();
    v.topic = nh_.resolveName(clouds[k]);
    v.sub = nh_.subscribe<sensor_msgs::PointCloud2>(
        clouds[k], 1, [this, k](const sensor_msgs::PointCloud2::ConstPtr& m) { onCloud(m, k); });
    topics += (k ? ", " : "") + v.topic;
  }
  ROS_INFO("perception: scene '%s', clouds %s, workspace [%.2f %.2f %.2f] .. [%.2f %.2f %.2f], voxel %.3f m, octree "
           "%.3f m",
           world_.scene().name.c_str(), topics.c_str(), seg_.workspace.min().x(), seg_.workspace.min().y(), seg_.workspace.min().z(),
           seg_.workspace.max().x(), seg_.workspace.max().y(), seg_.workspace.max().z(), seg_.voxel, mo.resolution);
}

void PerceptionNode::stale(const std_msgs::Header& header, std::size_t view, const std::string& why)
{
  const std::string says = views_.size() > 1 ? views_[view].topic + ": " + why : why;
  ROS_WARN_THROTTLE(5.0, "perception: cloud in '%s' at %.3f: %s; outputs stale", header.frame_id.c_str(),
                    header.stamp.toSec(), says.c_str());
  publishObjects(last_stamp_, true, says);
  publishMap(last_stamp_, true);
}

void PerceptionNode::publishObjects(const ros::Time& stamp, bool is_stale, const std::string& why)
{
  ssg_msgs::DetectedObjects out;
  out.header.stamp = stamp;
  out.header.frame_id = frame_;
  out.stale = is_stale;
  out.message = why;
  // the objects the scene names first: a thing two cameras see goes out once, by its name
  // when one of them knows it
  std::vector<std::pair<const ssg::Obstacle*, const std::string*>> all;
  for (int named = 1; named >= 0; --named)
    for (const auto& v : views_)
      for (std::size_t k = 0; k < v.objects.size(); ++k)
        if (v.models[k].empty() != static_cast<bool>(named))
          all.emplace_back(&v.objects[k], &v.models[k]);
  std::vector<ssg::Obstacle> sent;
  for (const auto& [o, model] : all)
  {
    if (again(*o, sent, 0.03))
      continue;
    sent.push_back(*o);
    out.objects.push_back(ssg::toMsg(*o));
    out.models.push_back(*model);
  }
  for (const auto& v : views_)
    for (double h : v.support_heights)
      if (std::none_of(out.support_heights.begin(), out.support_heights.end(),
                       [&](double e) { return std::abs(e - h) < 0.01; }))
        out.support_heights.push_back(h);
  objects_pub_.publish(out);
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

void PerceptionNode::publishObstacles(const ros::Time& stamp)
{
  ssg_msgs::ObstacleArray msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_;
  for (const auto& b : map_bodies_)
    msg.obstacles.push_back(ssg::toMsg(b));
  // (one that two cameras see, once)
  std::vector<ssg::Obstacle> sent;
  for (std::size_t k = 0; k < views_.size(); ++k)
    for (auto o : views_[k].perceived.obstacles())
    {
      if (again(o, sent, 0.05))
        continue;
      sent.push_back(o);
      o.id = "seen_" + (views_.size() > 1 ? "c" + std::to_string(k) + "/" : std::string()) + o.id;
      msg.obstacles.push_back(ssg::toMsg(o));
    }
  obstacles_pub_.publish(msg);
}

void PerceptionNode::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg, std::size_t view)
{
  View& v = views_[view];
  try
  {
    // ---- the cloud as it must be ----------------------------------------------------------
    if (msg->width == 0 || msg->height == 0)
      return stale(msg->header, view, "empty cloud");
    if (msg->height == 1)
      return stale(msg->header, view, "unorganised cloud (height 1): a camera's organised cloud is wanted");
    int off[3] = {-1, -1, -1};
    for (const auto& f : msg->fields)
      for (int k = 0; k < 3; ++k)
        if (f.name == std::string(1, "xyz"[k]) && f.datatype == sensor_msgs::PointField::FLOAT32 && f.count == 1)
          off[k] = static_cast<int>(f.offset);
    if (off[0] < 0 || off[1] < 0 || off[2] < 0)
      return stale(msg->header, view, "no x, y, z float32 fields");
    if (msg->is_bigendian || msg->point_step < 12 || msg->row_step < msg->point_step * msg->width ||
        msg->data.size() < static_cast<std::size_t>(msg->row_step) * msg->height)
      return stale(msg->header, view, "its data does not hold width x height points of point_step bytes");
    geometry_msgs::TransformStamped t;
    try
    {
      t = tf_.lookupTransform(frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(0.2));
    }
    catch (const tf2::TransformException& e)
    {
      return stale(msg->header, view, std::string("no tf from ") + frame_ + " to '" + msg->header.frame_id + "': " + e.what());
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
      return stale(msg->header, view, "no valid point (all NaN)");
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
    // (the objects and what stands on no support, tracked together: their ids differ)
    std::vector<DetectedObject> tracked = seg.objects;
    tracked.insert(tracked.end(), seg.loose.begin(), seg.loose.end());
    std::vector<std::string> ids = v.tracker.update(tracked);
    if (views_.size() > 1)
      for (auto& id : ids)
        id = "c" + std::to_string(view) + "/" + id;
    // the balls round the arms' tips (what a gripper may hold: the self filter has the
    // links only), then the detections sorted: the objects to move, the obstacles
    std::vector<ssg::Obstacle> tips;
    for (const auto& r : world_.scene().robots)
      for (const auto& a : r.arms)
        try
        {
          const auto t = tf_.lookupTransform(frame_, r.name + "/" + a.tip, msg->header.stamp, ros::Duration(0.05));
          tips.push_back(ssg::Obstacle{"", ssg::Shape{ssg::Shape::SPHERE, {tip_clearance_}}, ssg::fromMsg(t.transform)});
        }
        catch (const tf2::TransformException&)
        {
        }
    const SortedFrame sorted = sortFrame(seg, ids, world_.scene().objects, last_found_, self, tips);
    v.objects = sorted.objects;
    v.models = sorted.models;
    v.support_heights.clear();
    for (const auto& s : seg.supports)
      v.support_heights.push_back(s.height);
    last_stamp_ = msg->header.stamp;
    publishObjects(msg->header.stamp, false, "");
    // the octree: all but the objects to be manipulated and what the grippers hold; a box
    // that falls in stands on the table as an object would, and is one
    const MapPoints mp = mapPoints(seg, sorted.held_out, supports_in_octree_, map_->tree().getResolution(),
                                   seg_.cluster_tolerance);
    map_->insert(mp.marked, T.translation().cast<double>(), mp.clearing);
    if (obstacles_pub_ && v.perceived.update(sorted.obstacles, map_bodies_, self,
                                             [this](const ssg::Obstacle& o) { return map_->occupiedWithin(o); }))
      publishObstacles(msg->header.stamp);
    publishMap(msg->header.stamp, false);
    // markers: the objects, and the occupied voxels as one cube list
    std::vector<ssg::Obstacle> shown;
    for (const auto& w : views_)
      shown.insert(shown.end(), w.objects.begin(), w.objects.end());
    std_msgs::ColorRGBA green, grey;
    green.g = 0.9f, green.r = 0.2f, green.b = 0.2f, green.a = 0.8f;
    grey.r = grey.g = grey.b = 0.7f, grey.a = 0.5f;
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(ssg::deleteAll(frame_, msg->header.stamp));
    const auto objs = ssg::bodyMarkers(shown, "detected_objects", green, frame_, msg->header.stamp);
    markers.markers.insert(markers.markers.end(), objs.markers.begin(), objs.markers.end());
    visualization_msgs::Marker voxels;
    voxels.header.stamp = msg->header.stamp;
    voxels.header.frame_id = frame_;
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
    stale(msg->header, view, std::string("unexpected failure: ") + e.what());
  }
}
}  // namespace ssg_perception
