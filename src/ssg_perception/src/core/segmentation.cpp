#include "ssg_perception/segmentation.h"

#include "ssg_core/robot_model.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ssg_perception
{
namespace
{
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

/// Convex hull, counter-clockwise (Andrew's monotone chain).
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p)
{
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3)
    return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0)
      --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i)
  {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0)
      --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// @p n points evenly along the closed polygon @p poly.
std::vector<Eigen::Vector2d> perimeter(const std::vector<Eigen::Vector2d>& poly, int n)
{
  double length = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i)
    length += (poly[(i + 1) % poly.size()] - poly[i]).norm();
  std::vector<Eigen::Vector2d> out;
  if (length <= 0.0)
    return poly;
  const double step = length / n;
  double carried = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i)
  {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const double l = (b - a).norm();
    for (double s = carried; s < l; s += step)
      out.push_back(a + (b - a) * (s / l));
    carried = std::fmod(carried - l, step);
    if (carried < 0)
      carried += step;
  }
  return out;
}
}  // namespace

OutlineFit fitOutline(const std::vector<Eigen::Vector2d>& xy)
{
  OutlineFit f;
  const auto h = hull(xy);
  if (h.size() < 3)
    return f;
  const auto s = perimeter(h, 72);
  // circle: algebraic least squares, x^2 + y^2 + D x + E y + F = 0
  Eigen::MatrixXd A(s.size(), 3);
  Eigen::VectorXd b(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    A.row(i) << s[i].x(), s[i].y(), 1.0;
    b[i] = -s[i].squaredNorm();
  }
  const Eigen::Vector3d def = A.colPivHouseholderQr().solve(b);
  f.circle_centre = Eigen::Vector2d(-0.5 * def[0], -0.5 * def[1]);
  f.radius = std::sqrt(std::max(0.0, f.circle_centre.squaredNorm() - def[2]));
  double e = 0.0;
  for (const auto& p : s)
    e += std::pow((p - f.circle_centre).norm() - f.radius, 2);
  f.circle_rms = std::sqrt(e / s.size());
  // rectangle: the smallest of those with a side along a hull edge
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < h.size(); ++i)
  {
    const Eigen::Vector2d d = (h[(i + 1) % h.size()] - h[i]).normalized();
    const Eigen::Vector2d n(-d.y(), d.x());
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    for (const auto& p : h)
    {
      u0 = std::min(u0, p.dot(d)), u1 = std::max(u1, p.dot(d));
      v0 = std::min(v0, p.dot(n)), v1 = std::max(v1, p.dot(n));
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best)
    {
      best = area;
      f.rect_angle = std::atan2(d.y(), d.x());
      f.rect_half = Eigen::Vector2d(0.5 * (u1 - u0), 0.5 * (v1 - v0));
      f.rect_centre = 0.5 * (u0 + u1) * d + 0.5 * (v0 + v1) * n;
    }
  }
  const Eigen::Vector2d d(std::cos(f.rect_angle), std::sin(f.rect_angle)), n(-d.y(), d.x());
  e = 0.0;
  for (const auto& p : s)
  {
    const Eigen::Vector2d q((p - f.rect_centre).dot(d), (p - f.rect_centre).dot(n));
    const Eigen::Vector2d out = (q.cwiseAbs() - f.rect_half).cwiseMax(0.0);
    const double dist = out.squaredNorm() > 0 ? out.norm()
                                               : std::min(f.rect_half.x() - std::abs(q.x()), f.rect_half.y() - std::abs(q.y()));
    e += dist * dist;
  }
  f.rect_rms = std::sqrt(e / s.size());
  return f;
}

Segmentation segment(const std::vector<Eigen::Vector3f>& points, const std::vector<ssg::Obstacle>& self,
                     const SegmentOptions& o)
{
  Segmentation out;
  // (PCL says "RANSAC found no model" as an error each time no further plane is there,
  // which is how the search for supports ends)
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  auto t0 = Clock::now();
  // ---- the robots' own points, and the workspace -------------------------------------
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  // the box round every link (padded): a point outside it is no link's
  Eigen::AlignedBox3d near_self;
  for (const auto& s : self)
  {
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.shape.boundingRadius() + o.self_padding);
    near_self.extend(s.center() - r);
    near_self.extend(s.center() + r);
  }
  for (const auto& p : points)
  {
    if (!p.allFinite())
      continue;
    ++out.points_in;
    const Eigen::Vector3d q = p.cast<double>();
    bool mine = false;
    for (std::size_t k = 0; k < self.size() && near_self.contains(q); ++k)
    {
      const auto& s = self[k];
      if (withinOf(s, q, o.self_padding))
      {
        mine = true;
        break;
      }
    }
    if (mine)
      continue;
    ++out.after_self;
    out.seen.push_back(p);
    if (o.workspace.contains(q))
      cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  out.after_crop = static_cast<int>(cloud->size());
  auto t1 = Clock::now();
  out.t_filter = ms(t0, t1);
  // ---- voxel grid ----------------------------------------------------------------------
  Cloud::Ptr vox(new Cloud);
  if (!cloud->empty())
  {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    grid.setLeafSize(static_cast<float>(o.voxel), static_cast<float>(o.voxel), static_cast<float>(o.voxel));
    grid.filter(*vox);
  }
  out.after_voxel = static_cast<int>(vox->size());
  auto t2 = Clock::now();
  out.t_voxel = ms(t1, t2);
  // ---- support planes --------------------------------------------------------------------
  Cloud::Ptr left = vox;
  for (int k = 0; k < o.max_planes && static_cast<int>(left->size()) >= o.min_plane_points; ++k)
  {
    pcl::SACSegmentation<pcl::PointXYZ> seg;  // (deterministic: not random)
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setAxis(Eigen::Vector3f::UnitZ());
    seg.setEpsAngle(o.plane_tilt);
    seg.setDistanceThreshold(o.plane_tolerance);
    seg.setMaxIterations(200);
    seg.setInputCloud(left);
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coeffs;
    seg.segment(*inliers, coeffs);
    if (static_cast<int>(inliers->indices.size()) < o.min_plane_points || coeffs.values.size() < 4)
      break;
    Support s;
    s.points = static_cast<int>(inliers->indices.size());
    double z = 0.0;
    for (int i : inliers->indices)
    {
      const auto& p = (*left)[i];
      z += p.z;
      s.extent.extend(Eigen::Vector2d(p.x, p.y));
    }
    s.height = z / s.points;
    // a table top fills its extent; a slice through the sides of things standing apart
    // (as many points at one height) does not
    // (the largest plane left comes first: after a sparse one, no table is left)
    const Eigen::Vector2d size = s.extent.sizes();
    if (s.points * o.voxel * o.voxel < o.min_plane_fill * size.x() * size.y())
      break;
    out.supports.push_back(s);
    for (int i : inliers->indices)  // (a table is an obstacle too)
      out.rest.emplace_back((*left)[i].x, (*left)[i].y, (*left)[i].z);
    Cloud::Ptr rest(new Cloud);
    pcl::ExtractIndices<pcl::PointXYZ> ex;
    ex.setInputCloud(left);
    ex.setIndices(inliers);
    ex.setNegative(true);
    ex.filter(*rest);
    left = rest;
  }
  auto t3 = Clock::now();
  out.t_planes = ms(t2, t3);
  // ---- what stands on them, in clusters ----------------------------------------------------
  Cloud::Ptr above(new Cloud), unsupported(new Cloud);
  std::vector<int> on;
  for (const auto& p : *left)
  {
    int found = -1;
    for (std::size_t k = 0; k < out.supports.size() && found < 0; ++k)
    {
      const Support& s = out.supports[k];
      const double dz = p.z - s.height;
      if (dz > o.plane_tolerance && dz < o.max_object_height &&
          s.extent.exteriorDistance(Eigen::Vector2d(p.x, p.y)) < o.cluster_tolerance)
        found = static_cast<int>(k);
    }
    if (found < 0)
    {
      out.rest.emplace_back(p.x, p.y, p.z);
      unsupported->push_back(p);
    }
    else
      above->push_back(p);
  }
  const auto euclidean = [&](const Cloud::Ptr& cloud, int min_size) {
    std::vector<pcl::PointIndices> found;
    if (cloud->empty())
      return found;
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(o.cluster_tolerance);
    ec.setMinClusterSize(min_size);
    ec.setMaxClusterSize(1000000);
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    ec.extract(found);
    return found;
  };
  std::vector<pcl::PointIndices> clusters = euclidean(above, 1);
  for (const auto& c : euclidean(unsupported, o.min_cluster_points))
  {
    DetectedObject d;
    Eigen::AlignedBox3d b;
    for (int i : c.indices)
    {
      const auto& q = (*unsupported)[i];
      b.extend(Eigen::Vector3d(q.x, q.y, q.z));
      d.cloud.emplace_back(q.x, q.y, q.z);
    }
    const Eigen::Vector3d size = b.sizes().cwiseMax(Eigen::Vector3d::Constant(o.voxel));
    d.shape = ssg::Shape{ssg::Shape::BOX, {size.x(), size.y(), size.z()}};
    d.pose = Eigen::Translation3d(b.center());
    d.points = static_cast<int>(c.indices.size());
    out.loose.push_back(std::move(d));
  }
  // One thing seen in two pieces (a band of it hidden by something in front) is one:
  // clusters whose xy extents overlap by half the smaller's are merged.
  {
    const auto box = [&](const pcl::PointIndices& c) {
      Eigen::AlignedBox2d b;
      for (int i : c.indices)
        b.extend(Eigen::Vector2d((*above)[i].x, (*above)[i].y));
      return b;
    };
    for (bool merged = true; merged;)
    {
      merged = false;
      for (std::size_t a = 0; a < clusters.size() && !merged; ++a)
        for (std::size_t b = a + 1; b < clusters.size() && !merged; ++b)
        {
          const Eigen::AlignedBox2d ba = box(clusters[a]), bb = box(clusters[b]);
          const Eigen::AlignedBox2d both = ba.intersection(bb);
          if (both.isEmpty() || both.volume() < 0.5 * std::min(ba.volume(), bb.volume()))
            continue;
          clusters[a].indices.insert(clusters[a].indices.end(), clusters[b].indices.begin(), clusters[b].indices.end());
          clusters.erase(clusters.begin() + static_cast<long>(b));
          merged = true;
        }
    }
  }
  auto t4 = Clock::now();
  out.t_clusters = ms(t3, t4);
  // ---- each cluster: cylinder or box, its size and pose ------------------------------------
  for (const auto& c : clusters)
  {
    if (static_cast<int>(c.indices.size()) < o.min_cluster_points)
    {
      for (int i : c.indices)
        out.rest.emplace_back((*above)[i].x, (*above)[i].y, (*above)[i].z);
      continue;
    }
    float top = -1e9f, bottom = 1e9f;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i : c.indices)
    {
      top = std::max(top, (*above)[i].z);
      bottom = std::min(bottom, (*above)[i].z);
      mean += Eigen::Vector2d((*above)[i].x, (*above)[i].y);
    }
    mean /= static_cast<double>(c.indices.size());
    // the support under it: the highest below its lowest point that it stands within
    int support = -1;
    for (std::size_t k = 0; k < out.supports.size(); ++k)
    {
      const Support& s = out.supports[k];
      if (s.height < bottom && s.extent.exteriorDistance(mean) < o.cluster_tolerance &&
          (support < 0 || s.height > out.supports[support].height))
        support = static_cast<int>(k);
    }
    if (support < 0)
      continue;
    std::vector<Eigen::Vector2d> top_xy;
    for (int i : c.indices)
      if ((*above)[i].z >= top - o.top_band)
        top_xy.emplace_back((*above)[i].x, (*above)[i].y);
    const OutlineFit f = fitOutline(top_xy);
    DetectedObject d;
    d.support = support;
    d.points = static_cast<int>(c.indices.size());
    for (int i : c.indices)
      d.cloud.emplace_back((*above)[i].x, (*above)[i].y, (*above)[i].z);
    d.cylinder_rms = f.circle_rms;
    d.box_rms = f.rect_rms;
    const double height = top - out.supports[support].height;
    Eigen::Vector2d centre;
    if (f.circle_rms <= f.rect_rms)
    {
      d.shape = ssg::Shape{ssg::Shape::CYLINDER, {f.radius, height}};
      centre = f.circle_centre;
    }
    else
    {
      Eigen::Vector2d half = f.rect_half;
      double angle = f.rect_angle;
      if (half.y() > half.x())  // x along the longer side
      {
        std::swap(half.x(), half.y());
        angle += M_PI / 2;
      }
      d.shape = ssg::Shape{ssg::Shape::BOX, {2 * half.x(), 2 * half.y(), height}};
      d.pose.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      centre = f.rect_centre;
    }
    d.pose.translation() = Eigen::Vector3d(centre.x(), centre.y(), out.supports[support].height + 0.5 * height);
    out.objects.push_back(d);
  }
  out.t_fit = ms(t4, Clock::now());
  return out;
}
std::vector<ssg::Obstacle> linkShapes(const urdf::ModelInterface& model, const std::string& robot,
                                      const std::function<std::optional<Eigen::Isometry3d>(const std::string&)>& link_pose)
{
  std::vector<ssg::Obstacle> out;
  for (const auto& [name, link] : model.links_)
  {
    if (!link)
      continue;
    const auto pose = link_pose(name);
    if (!pose)
      continue;
    for (const auto& [shape, origin] : ssg::collisionShapes(*link))
      out.push_back(ssg::Obstacle{robot + "/" + name, shape, *pose * origin});
  }
  return out;
}
std::vector<ssg::Obstacle> robotShapes(
    const ssg::World& world, const std::function<std::optional<Eigen::Isometry3d>(const std::string&)>& frame_pose)
{
  std::vector<ssg::Obstacle> out;
  std::vector<bool> done(world.scene().robots.size(), false);
  for (const auto& arm : world.arms())
  {
    if (done[arm.robot])
      continue;
    done[arm.robot] = true;
    const std::string robot = world.scene().robots[arm.robot].name;
    const auto s = linkShapes(arm.model->urdfModel(), robot,
                              [&](const std::string& link) { return frame_pose(robot + "/" + link); });
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

Eigen::AlignedBox3d armsWorkspace(const ssg::World& world)
{
  Eigen::AlignedBox3d box;
  for (const auto& n : world.graph().nodes())
  {
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(n.arm.sphere.radius);
    box.extend(n.center - r);
    box.extend(n.center + r);
  }
  if (!box.isEmpty())
    box.min().z() = std::max(box.min().z(), 0.02);
  return box;
}

std::vector<std::string> ObjectTracker::update(const std::vector<DetectedObject>& objects)
{
  std::vector<std::string> ids(objects.size());
  std::vector<bool> taken(known_.size(), false);
  std::vector<Known> now;
  for (std::size_t k = 0; k < objects.size(); ++k)
  {
    const Eigen::Vector3d p = objects[k].pose.translation();
    int best = -1;
    for (std::size_t j = 0; j < known_.size(); ++j)
      if (!taken[j] && known_[j].type == objects[k].shape.type && (known_[j].position - p).norm() < reach_ &&
          (best < 0 || (known_[j].position - p).norm() < (known_[best].position - p).norm()))
        best = static_cast<int>(j);
    if (best >= 0)
    {
      taken[best] = true;
      ids[k] = known_[best].id;
    }
    else
      ids[k] = "object_" + std::to_string(next_++);
    now.push_back(Known{ids[k], objects[k].shape.type, p});
  }
  known_ = std::move(now);
  return ids;
}
int matchingModel(const ssg::Shape& shape, const std::vector<ssg::Shape>& models, double tolerance)
{
  for (std::size_t i = 0; i < models.size(); ++i)
  {
    const ssg::Shape& m = models[i];
    if (m.type != shape.type || m.dimensions.size() != shape.dimensions.size())
      continue;
    std::vector<double> a = m.dimensions;
    if (m.type == ssg::Shape::BOX && a.size() == 3 && a[1] > a[0])
      std::swap(a[0], a[1]);  // (detections have x along the longer side)
    bool ok = true;
    for (std::size_t k = 0; k < a.size(); ++k)
      ok = ok && std::abs(a[k] - shape.dimensions[k]) <= tolerance;
    if (ok)
      return static_cast<int>(i);
  }
  return -1;
}

Eigen::Isometry3d poseForModel(const Eigen::Isometry3d& detected, const ssg::Shape& model)
{
  if (model.type != ssg::Shape::BOX || model.dimensions.size() != 3 || model.dimensions[0] >= model.dimensions[1])
    return detected;
  return detected * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
}
}  // namespace ssg_perception
