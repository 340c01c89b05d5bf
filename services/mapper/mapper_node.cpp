#include "mapper/mapper_node.hpp"

#include <spdlog/spdlog.h>

#include <deque>
#include <mutex>

#include "OccupancyMap.h"
#include "PointCloud.h"
#include "dds/node.hpp"
#include "msgs/convert.hpp"
#include "util/file.hpp"
#include "util/process.hpp"

namespace dg::mapper {

int run(const Options& options) {
  map::Mapper mapper(options.map);
  dds::Participant node(dds::NodeOptions("dg-mapper", msg::SENDER_MAPPER));
  std::mutex mutex;
  std::deque<map::Cloud> queue;
  std::uint64_t overflow = 0;
  auto out = node.writer(dds::topic::OccupancyMap);
  auto clouds = node.reader(dds::topic::SwarmCloud, [&](const msg::PointCloud& m) {
    auto cloud = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(mutex);
    queue.push_back(std::move(cloud));
    // Clouds have a 0.3 s lifespan anyway: when inserting falls behind, the oldest is worth least.
    if (queue.size() > options.max_queue) queue.pop_front(), ++overflow;
  });
  const auto& b = options.map.bounds;
  spdlog::info("mapping [{:.1f} {:.1f} {:.1f}] .. [{:.1f} {:.1f} {:.1f}] at {} m, publishing at {} Hz", b.min().x(),
               b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z(), options.map.resolution,
               options.rate_hz);

  // The rate is per mission second: at time scale k < 1 the maps come 1/k times further apart in wall time.
  const std::chrono::nanoseconds period(node.clock().to_wall_ns(static_cast<std::int64_t>(1e9 / options.rate_hz)));
  auto next_publish = std::chrono::steady_clock::now() + period;
  while (util::running()) {
    std::deque<map::Cloud> batch;
    {
      std::lock_guard<std::mutex> lock(mutex);
      batch.swap(queue);
    }
    for (const auto& c : batch) mapper.insert(c.origin, c.points);
    if (std::chrono::steady_clock::now() >= next_publish && mapper.insertions() > 0) {
      next_publish += period;
      msg::OccupancyMap m;
      m.min(msgs::to_vec3(b.min()));
      m.max(msgs::to_vec3(b.max()));
      m.resolution(options.map.resolution);
      m.insertions(mapper.insertions());
      m.octree(mapper.serialize());
      out->write(m);
    }
    if (batch.empty()) util::sleep_while_running(std::chrono::milliseconds(10));
  }
  const auto& s = mapper.stats();
  spdlog::info(
      "clouds: {} inserted, {} rejected (non-finite {}, oversize {}), {} dropped by DDS validation, {} "
      "dropped behind",
      s.accepted, s.rejected(), s.non_finite, s.oversize, clouds->dropped(), overflow);
  if (!options.delivery_out.empty() &&
      !util::write_file(options.delivery_out, dds::to_json(clouds->delivery()).dump(2) + "\n"))
    return 1;
  return 0;
}

}  // namespace dg::mapper
