# teleop::canopen: the small part of CANopen the platform's servo drives need (CiA 301 NMT,
# SDO, PDO, SYNC, heartbeat, EMCY, and the CiA 402 power state machine), pure where it can be:
# frames and time in, frames out. No CANopen library is packaged in Debian 12.
add_library(teleop_canopen
  src/cob_id.cpp
  src/nmt.cpp
  src/sdo.cpp
  src/pdo.cpp
  src/sync.cpp
  src/emcy.cpp
  src/cia402.cpp
  src/bus_load.cpp)
add_library(teleop::canopen ALIAS teleop_canopen)
target_compile_features(teleop_canopen PUBLIC cxx_std_23)
target_include_directories(teleop_canopen PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_canopen PUBLIC teleop::can PRIVATE teleop::core)
teleop_set_warnings(teleop_canopen)

# The CiA 402 drive emulator: the CANopen side of an emulated servo drive, for tests and the
# simulated platform. A library of its own so that the master's CAN code does not carry it.
add_library(teleop_canopen_emulator src/drive_emulator.cpp)
add_library(teleop::canopen_emulator ALIAS teleop_canopen_emulator)
target_compile_features(teleop_canopen_emulator PUBLIC cxx_std_23)
target_link_libraries(teleop_canopen_emulator PUBLIC teleop::canopen)
teleop_set_warnings(teleop_canopen_emulator)
