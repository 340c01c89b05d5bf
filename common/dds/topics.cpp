#include "dds/topics.hpp"

namespace dg::dds {

const std::vector<TopicInfo>& topics() {
  static const std::vector<TopicInfo> table = {
#define DG_DDS_ROW(id, message, name, qos, per_drone) {Topic::id, name, "dg::msg::" #message, qos, per_drone},
      DG_DDS_TOPICS(DG_DDS_ROW)
#undef DG_DDS_ROW
  };
  return table;
}

// The enum and the table are generated from one list in one order.
const TopicInfo& info(Topic t) { return topics()[static_cast<std::size_t>(t)]; }

}  // namespace dg::dds
