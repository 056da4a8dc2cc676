// The only file that includes the generated *TypeObject.h headers: each one has a global
// `using namespace eprosima::fastrtps::types;`.
#include "register_types.hpp"

#include <driver_controlsTypeObject.h>
#include <healthTypeObject.h>
#include <platform_stateTypeObject.h>
#include <rangesTypeObject.h>
#include <vehicle_stateTypeObject.h>

#include <mutex>

namespace teleop::dds::internal {

void RegisterWireTypes() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerdriver_controlsTypes();
    registervehicle_stateTypes();
    registerrangesTypes();
    registerplatform_stateTypes();
    registerhealthTypes();
  });
}

}  // namespace teleop::dds::internal
