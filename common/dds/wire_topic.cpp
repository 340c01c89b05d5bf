#include "dds/wire_topic.hpp"

#include <stdexcept>

namespace dg::dds {

namespace fdds = eprosima::fastdds::dds;

fdds::Topic* wire_topic(fdds::DomainParticipant& participant, fdds::TypeSupport type, const std::string& topic,
                        const std::string& type_name, const std::string& whose) {
  if (type.get_type_name() != type_name)
    throw std::logic_error("generated type " + type.get_type_name() + " is not " + whose + " " + type_name);
  if (participant.find_type(type_name).empty() && type.register_type(&participant) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot register type " + type_name);
  fdds::Topic* t = participant.create_topic(topic, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create topic " + topic);
  return t;
}

}  // namespace dg::dds
