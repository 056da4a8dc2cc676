// The DDS profiles loading (deploy/dds/*.xml, teleop::dds::LoadProfilesFile -> Fast DDS's
// XML profile parser), on profiles text in memory. The parser's table of profiles is emptied
// after each input, so that every input is parsed as a file of its own.

#include <fastdds/dds/log/Log.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstddef>
#include <cstdint>

// Fast DDS prints every parse error from its logging thread: silenced, for speed.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  eprosima::fastdds::dds::Log::ClearConsumers();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using eprosima::fastrtps::xmlparser::XMLProfileManager;
  static_cast<void>(XMLProfileManager::loadXMLString(reinterpret_cast<const char*>(data), size));
  XMLProfileManager::DeleteInstance();
  return 0;
}
