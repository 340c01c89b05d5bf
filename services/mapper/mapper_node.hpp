#pragma once
// dg-mapper's DDS adapter around map::Mapper: forwarded FoV clouds in (dg/swarm/cloud), the
// swarm's OctoMap out (dg/map/occupancy) at a fixed rate (design.md §2, §4.7).
#include <string>

#include "map/mapper.hpp"

namespace dg::mapper {

struct Options {
  map::MapperParams map;
  double rate_hz;              // map publications per second
  std::size_t max_queue = 64;  // clouds waiting for insertion; the oldest is dropped beyond it
  std::string delivery_out;    // non-empty: how the clouds arrived (dds/delivery.hpp), JSON at exit
};

int run(const Options& options);

}  // namespace dg::mapper
