#pragma once
// A topic whose name and type another stack chose (ROS 2's, PX4's), for a type generated from that
// stack's own definitions. Included only by the processes that speak such topics (dg-ros2, the PX4
// link): it brings Fast DDS's headers.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <string>

namespace dg::dds {

// Registers `type` once per participant and creates the topic `topic` of `type_name`. Throws
// std::logic_error when the generated type is not named `type_name` (it would match nothing of
// `whose` stack: "ROS 2's", "PX4's"), std::runtime_error when Fast DDS refuses the type or topic.
eprosima::fastdds::dds::Topic* wire_topic(eprosima::fastdds::dds::DomainParticipant& participant,
                                          eprosima::fastdds::dds::TypeSupport type, const std::string& topic,
                                          const std::string& type_name, const std::string& whose);

}  // namespace dg::dds
