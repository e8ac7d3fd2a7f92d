// Benchmark of perception: the MOVO head Kinect's 640x480 cloud of a scene (from the
// simulator, the head turned to the tables) to supports and objects, with the time of
// each stage (self filter and crop, voxel grid, RANSAC planes, Euclidean clusters and
// merges, outline fits), then the obstacle map's update with every point not the
// robot's (2 cm OctoMap, ray casting from the camera within the arms' workspace, one
// ray per voxel the points fall in; the node marks all but the objects to be manipulated
// and the supports' tops, whose rays only clear) and its insertion throughput in the cloud's points per second. Medians
// of --runs runs, one thread.
// Usage: bench_perception [--runs N] SCENE.yaml:PAN:TILT...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "ssg_perception/obstacle_map.h"
#include "ssg_perception/segmentation.h"
#include "ssg_sim/camera.h"
#include "ssg_sim/sim_world.h"

namespace
{
double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv)
{
  try
  {
    int runs = 21;
    std::vector<std::string> views, found;  // (found: each view's objects, listed after the table)
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a == "--runs" && i + 1 < argc)
        runs = std::stoi(argv[++i]);
      else if (a.rfind("--", 0) == 0)
        throw std::invalid_argument("unknown option or missing value: " + a);
      else
        views.push_back(a);
    }
    std::printf("A depth camera's cloud to objects and an obstacle map update (medians of %d runs, one thread) [ms].\n\n",
                runs);
    std::printf("| scene | pan, tilt [rad] | points | after self filter and crop | after voxel grid | supports | objects | "
                "filter and crop | voxel grid | planes | clusters | fits | segmentation | octree voxels hit | octree update | "
                "cloud to objects and octree | octree insertion [points/s] |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& v : views)
    {
      const auto c1 = v.find(':'), c2 = v.find(':', c1 + 1);
      if (c1 == std::string::npos || c2 == std::string::npos)
        throw std::invalid_argument("a view is SCENE.yaml:PAN:TILT, not " + v);
      const ssg::World world = ssg::World::load(v.substr(0, c1));
      const double pan = std::stod(v.substr(c1 + 1, c2 - c1 - 1)), tilt = std::stod(v.substr(c2 + 1));
      ssg_sim::SimWorld sim(world);
      sim.resetJoint(sim.jointIndex("movo/pan_joint"), pan);
      sim.resetJoint(sim.jointIndex("movo/tilt_joint"), tilt);
      sim.step(1);
      ssg_sim::DepthCamera cam(sim, world.scene().cameras.at(0), 1);
      const auto& c = cam.capture();
      const std::vector<Eigen::Vector3f> pts = c.worldPoints();
      const auto self = ssg_perception::robotShapes(
          world, [&](const std::string& frame) { return std::optional<Eigen::Isometry3d>(sim.linkPose(frame)); });
      std::vector<double> f, vx, pl, cl, fi, tot, oct, all;
      ssg_perception::Segmentation seg;
      // the workspace the node uses: the arms' reach spheres' box
      ssg_perception::SegmentOptions so;
      ssg_perception::ObstacleMapOptions mo;
      so.workspace = mo.bounds = ssg_perception::armsWorkspace(world);
      ssg_perception::ObstacleMap map(mo);
      std::size_t inserted = 0;
      // the points as the node splits them (its held-out objects aside: marked here)
      const auto split = [&](const ssg_perception::Segmentation& s) {
        return ssg_perception::mapPoints(s, {}, false, mo.resolution, so.cluster_tolerance);
      };
      {
        const auto mp = split(ssg_perception::segment(pts, self, so));
        map.insert(mp.marked, c.optical_in_world.translation(), mp.clearing);  // (the map as it runs)
      }
      for (int r = 0; r < runs; ++r)
      {
        const auto t0 = std::chrono::steady_clock::now();
        seg = ssg_perception::segment(pts, self, so);
        const auto t1 = std::chrono::steady_clock::now();
        const auto mp = split(seg);
        inserted = map.insert(mp.marked, c.optical_in_world.translation(), mp.clearing);
        const auto t2 = std::chrono::steady_clock::now();
        tot.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        oct.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        all.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
        f.push_back(seg.t_filter), vx.push_back(seg.t_voxel), pl.push_back(seg.t_planes), cl.push_back(seg.t_clusters),
            fi.push_back(seg.t_fit);
      }
      std::printf("| %s | %.1f, %.1f | %d | %d | %d | %zu | %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %zu | %.1f | "
                  "%.1f | %.0f |\n",
                  world.scene().name.c_str(), pan, tilt, seg.points_in, seg.after_crop, seg.after_voxel,
                  seg.supports.size(), seg.objects.size(), median(f), median(vx), median(pl), median(cl), median(fi),
                  median(tot), inserted, median(oct), median(all), seg.seen.size() / (1e-3 * median(oct)));
      std::string line = "- " + world.scene().name + " at pan " + v.substr(c1 + 1, c2 - c1 - 1) + ", tilt " +
                         v.substr(c2 + 1) + ":";
      for (const auto& d : seg.objects)
      {
        char buf[160];
        const Eigen::Vector3d p = d.pose.translation();
        std::snprintf(buf, sizeof buf, " %s at (%.3f, %.3f, %.3f) [", ssg::Shape::typeName(d.shape.type), p.x(), p.y(),
                      p.z());
        line += buf;
        for (std::size_t k = 0; k < d.shape.dimensions.size(); ++k)
          line += (k ? " " : "") + std::to_string(d.shape.dimensions[k]).substr(0, 5);
        line += "];";
      }
      found.push_back(seg.objects.empty() ? line + " nothing" : line);
    }
    std::printf("\nObjects found (class, centre [m], sizes: a box's x y z, a cylinder's radius and length [m]):\n\n");
    for (const auto& l : found)
      std::printf("%s\n", l.c_str());
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "bench_perception: %s\n", e.what());
    return 1;
  }
}
