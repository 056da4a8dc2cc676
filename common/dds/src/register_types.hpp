#pragma once
// Private: registers the type objects of every generated type, once per process. Must run
// before any register_type() for the type information to be announced at all.
namespace teleop::dds::internal {
void RegisterWireTypes();
}  // namespace teleop::dds::internal
