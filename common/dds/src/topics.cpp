#include "teleop/dds/topics.hpp"

namespace teleop::dds {

std::optional<TopicId> FindTopic(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    if (kTopics[i].short_name == name || kTopics[i].topic_name == name) {
      return static_cast<TopicId>(i);
    }
  }
  return std::nullopt;
}

}  // namespace teleop::dds
