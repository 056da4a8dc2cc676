# The platform's hardware for `teleop-master run`, `teleop-master drive` and
# `teleop-drive-emulator`: which leg drives and potentiometers the controller runs. Units are
# in every key; every key is required and unknown keys are errors. The shipped choice is the
# simulated platform. Every key and its bound: docs/configuration.md.

drives: simulated            # simulated | canopen (six CiA 402 drives on SocketCAN)
potentiometers: simulated    # simulated (with simulated drives) | canopen_adc (with canopen)
                             # | iio (Linux IIO ADCs, with either; the `iio` block below)

# The IIO potentiometers: the file of their channels and calibration (relative to this file's
# folder) and the sysfs folder of the IIO devices. Required with `potentiometers: iio`, and
# read and checked whenever present.
iio:
  config_file: potentiometers_iio.yaml   # path, relative to this file's folder
  sysfs_root: /sys/bus/iio/devices       # path: the sysfs folder of the IIO devices

# Read and checked whatever `drives` says, so that a site switches with one word.
canopen:
  bus0_interface: can0       # interface name: the first SocketCAN bus
  bus1_interface: none       # interface name: a second bus for some of the legs, or none
  bitrate_bps: 1000000       # bit/s: the buses' bitrate (for the bus-load plan)
  # The SYNC period is the control loop's period; the bus plan must fit in it (docs/master.md,
  # bus load: six drives and the ADC module on one 1 Mbit/s bus need at least 3.93 ms).
  sync_period_s: 0.004         # s: SYNC period, whole microseconds (0x1006)
  max_bus_load_fraction: 0.7   # fraction of the bitrate: the plan's worst-case load limit per bus
  heartbeat_producer_s: 0.01   # s: written to each drive's 0x1017
  heartbeat_consumer_s: 0.025  # s: a drive silent for longer is a fault
  sdo_timeout_s: 0.1           # s: an SDO without an answer for this long fails
  boot_timeout_s: 2.0          # s: boot-up after the NMT reset of communication
  drive_node_ids: [1, 2, 3, 4, 5, 6]   # CANopen node ids of the drives of leg 1..6
  drive_buses: [0, 0, 0, 0, 0, 0]      # bus index per leg: 0 bus0_interface, 1 bus1_interface
  # The analogue input module (CiA 401, predefined mapping) that reads the potentiometers.
  adc_node_id: 7               # its CANopen node id
  adc_bus: 0                   # bus index of its bus
  adc_stale_after_syncs: 3     # SYNC periods without a reading after which a channel is invalid
