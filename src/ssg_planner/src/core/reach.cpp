#include "ssg_core/reach.h"

#include <kdl/chainfksolverpos_recursive.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace ssg
{
namespace
{
constexpr std::int64_t KEY_OFFSET = 1 << 20;  // 21 bits per axis: +-1M voxels
constexpr std::uint64_t KEY_MASK = (1u << 21) - 1;
constexpr std::uint32_t CACHE_MAGIC = 0x53534756;  // "SSGV"
constexpr std::uint32_t CACHE_FORMAT = 1;

std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ull)
{
  for (unsigned char c : s)
  {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

double distanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis)
{
  const Eigen::Vector3d v = p - origin;
  return (v - v.dot(axis) * axis).norm();
}
}  // namespace

ReachSphere reachSphere(const ArmModel& arm)
{
  const std::vector<double> zero(arm.dof(), 0.0);
  const auto frames = arm.jointFrames(zero);  // joints..., tip
  const auto axes = arm.jointAxes(zero);
  std::vector<Eigen::Vector3d> p;
  for (const auto& f : frames)
    p.push_back(f.translation());
  ReachSphere s;
  if (arm.dof() >= 2)
  {
    const Eigen::Vector3d v = p[1] - p[0];
    s.center = p[0] + v.dot(axes[0]) * axes[0];
  }
  else
    s.center = p[0];
  // Points from the centre to the tip: joint origins 2..n, then the tip.
  Eigen::Vector3d last = s.center;
  double longest = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k)
  {
    const bool is_joint = k < arm.dof();
    if (is_joint && distanceToLine(p[k + 1], p[k], axes[k]) < 1e-6)
      continue;  // joint k spins the next point about itself: skip its origin
    const double length = (p[k] - last).norm();
    s.radius += length;
    longest = std::max(longest, length);
    last = p[k];
  }
  // Each length is fixed (its two ends move together), so the tip is no nearer the
  // centre than the longest less all the others.
  s.inner = std::max(0.0, 2.0 * longest - s.radius);
  return s;
}

VoxelKey voxelKey(const Eigen::Vector3d& p, double size)
{
  VoxelKey key = 0;
  for (int a = 0; a < 3; ++a)
  {
    const auto i = static_cast<std::int64_t>(std::floor(p[a] / size)) + KEY_OFFSET;
    key |= (static_cast<std::uint64_t>(std::clamp<std::int64_t>(i, 0, KEY_MASK)) & KEY_MASK) << (21 * a);
  }
  return key;
}

Eigen::Vector3d voxelCenter(VoxelKey key, double size)
{
  Eigen::Vector3d c;
  for (int a = 0; a < 3; ++a)
  {
    const auto i = static_cast<std::int64_t>((key >> (21 * a)) & KEY_MASK) - KEY_OFFSET;
    c[a] = (static_cast<double>(i) + 0.5) * size;
  }
  return c;
}

double ReachVolume::volume() const
{
  return static_cast<double>(voxels.size()) * voxel_size * voxel_size * voxel_size;
}

bool ReachVolume::contains(VoxelKey k) const
{
  return std::binary_search(voxels.begin(), voxels.end(), k);
}

std::string defaultReachCacheDir()
{
  if (const char* d = std::getenv("SSG_CACHE_DIR"); d && *d)
    return d;
  if (const char* h = std::getenv("HOME"); h && *h)
    return (fs::path(h) / ".cache" / "ssg" / "reach").string();
  return "";
}

std::shared_ptr<const ReachVolume> reachVolume(const ArmModel& arm, const std::string& model_key,
                                               const ReachVolumeOptions& o)
{
  std::ostringstream key;
  key << CACHE_FORMAT << '|' << arm.root() << '|' << arm.tip() << '|' << o.voxel_size << '|' << o.samples << '|'
      << o.seed << '|';
  const std::uint64_t hash = fnv1a(model_key, fnv1a(key.str()));
  std::ostringstream name;
  name << std::hex << hash << ".voxels";
  const fs::path cache_file = o.cache_dir.empty() ? fs::path() : fs::path(o.cache_dir) / name.str();

  auto vol = std::make_shared<ReachVolume>();
  vol->voxel_size = o.voxel_size;
  if (!cache_file.empty() && fs::exists(cache_file))
  {
    std::ifstream in(cache_file, std::ios::binary);
    std::uint32_t magic = 0, format = 0;
    std::uint64_t count = 0;
    in.read(reinterpret_cast<char*>(&magic), sizeof magic);
    in.read(reinterpret_cast<char*>(&format), sizeof format);
    in.read(reinterpret_cast<char*>(&count), sizeof count);
    if (in && magic == CACHE_MAGIC && format == CACHE_FORMAT && count < (1ull << 32))
    {
      vol->voxels.resize(count);
      in.read(reinterpret_cast<char*>(vol->voxels.data()), static_cast<std::streamsize>(count * sizeof(VoxelKey)));
      if (in && std::is_sorted(vol->voxels.begin(), vol->voxels.end()))
        return vol;
    }
    vol->voxels.clear();  // a damaged cache file: sample again and overwrite it
  }

  KDL::ChainFkSolverPos_recursive fk(arm.chain());
  KDL::JntArray q(arm.dof());
  KDL::Frame f;
  std::mt19937_64 rng(o.seed);
  std::vector<std::uniform_real_distribution<double>> dist;
  for (const auto& l : arm.limits())
    dist.emplace_back(l.continuous ? -M_PI : l.lower, l.continuous ? M_PI : l.upper);
  vol->voxels.reserve(static_cast<std::size_t>(o.samples));
  for (int s = 0; s < o.samples; ++s)
  {
    for (std::size_t j = 0; j < arm.dof(); ++j)
      q(j) = dist[j](rng);
    fk.JntToCart(q, f);
    vol->voxels.push_back(voxelKey(Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z()), o.voxel_size));
  }
  std::sort(vol->voxels.begin(), vol->voxels.end());
  vol->voxels.erase(std::unique(vol->voxels.begin(), vol->voxels.end()), vol->voxels.end());

  if (!cache_file.empty())
  {
    std::error_code ec;
    fs::create_directories(cache_file.parent_path(), ec);
    const fs::path tmp = cache_file.string() + ".tmp" + std::to_string(::getpid());
    std::ofstream out(tmp, std::ios::binary);
    const std::uint64_t count = vol->voxels.size();
    out.write(reinterpret_cast<const char*>(&CACHE_MAGIC), sizeof CACHE_MAGIC);
    out.write(reinterpret_cast<const char*>(&CACHE_FORMAT), sizeof CACHE_FORMAT);
    out.write(reinterpret_cast<const char*>(&count), sizeof count);
    out.write(reinterpret_cast<const char*>(vol->voxels.data()), static_cast<std::streamsize>(count * sizeof(VoxelKey)));
    out.close();
    if (out)
      fs::rename(tmp, cache_file, ec);
    else
      fs::remove(tmp, ec);
  }
  return vol;
}
}  // namespace ssg
