# The six linear potentiometers of the thesis' measurement hexapod (platform.yaml's
# `potentiometers`: 0.65 m to 0.95 m) read through Linux IIO (master/hw/README.md).
#
# Assumed wiring: one TI ADC121C021 (12 bits, I2C) per potentiometer, all six on I2C bus 0 at
# addresses 0x50 to 0x55 (leg 1 at 0x50 ... leg 6 at 0x55), each declared to the kernel as
# `adc121c` (a device-tree node or `echo adc121c 0x50 > .../i2c-0/new_device`), so that the
# kernel's ti-adc081c driver names the IIO device after its bus and address ("0-0050").
# The ADC's reference is its 3.3 V supply. Each potentiometer's track is fed from that 3.3 V
# through a series resistor at each end, each 1/18 of the track's resistance, so the stroke
# spans 5 % to 95 % of full scale (0.165 V to 3.135 V): a broken wire or wiper then reads at
# a rail (0 or 4095), which no position of the stroke does.
# Every key is required (scale_mV_per_raw and offset_raw only with scale_source: configured);
# unknown keys are errors. Every key with its unit and bounds: master/hw/README.md.

potentiometers_iio:
  adc_min_raw: 0               # codes: the ADC's lowest and highest output
  adc_max_raw: 4095            # codes
  rail_margin_raw: 8           # codes: readings this close to 0 or 4095 are at a rail
  range_margin_m: 0.003        # a length past the calibrated stroke by more is out of range
  # Frozen: no change of raw value while the commanded length moved this far, over at least
  # this many reads. A working channel changes code every 81 um of travel, and the platform
  # follows its command within a few cycles. 1 mm of one potentiometer is about 0.4 deg of
  # pose: below the encoder/potentiometer disagreement (0.6 deg), so that a frozen channel is
  # named before the poses disagree.
  frozen_travel_m: 0.001       # m: commanded travel without a change of raw value ...
  frozen_min_reads: 10         # reads: ... over at least this many reads: frozen
  # The ADC121C driver takes its scale from a regulator that a board without one (and
  # user-mode Linux) does not have, so `in_voltage_scale` fails: 3300 mV over 4096 codes.
  scale_source: configured     # sysfs (in_voltage_scale, in_voltage_offset) | configured (below)
  scale_mV_per_raw: 0.8056640625  # mV per code: volts = (raw + offset_raw) x this / 1000
  offset_raw: 0                # codes: added to the raw value before the scale
  # Per leg: the IIO device (its name, iio:deviceN or a sysfs path), the raw attribute, and
  # the two-point calibration: leg lengths (m) and what the ADC read there (volts_at_ends_V,
  # through the scale; or raw_at_ends in codes).
  leg1: {device: 0-0050, channel: in_voltage_raw, stroke_ends_m: [0.65, 0.95], volts_at_ends_V: [0.165, 3.135]}
  leg2: {device: 0-0051, channel: in_voltage_raw, stroke_ends_m: [0.65, 0.95], volts_at_ends_V: [0.165, 3.135]}
  leg3: {device: 0-0052, channel: in_voltage_raw, stroke_ends_m: [0.65, 0.95], volts_at_ends_V: [0.165, 3.135]}
  leg4: {device: 0-0053, channel: in_voltage_raw, stroke_ends_m: [0.65, 0.95], volts_at_ends_V: [0.165, 3.135]}
  leg5: {device: 0-0054, channel: in_voltage_raw, stroke_ends_m: [0.65, 0.95], volts_at_ends_V: [0.165, 3.135]}
  leg6: {device: 0-0055, channel: in_voltage_raw, stroke_ends_m: [0.65, 0.95], volts_at_ends_V: [0.165, 3.135]}
