#!/usr/bin/python3
"""Decodes a candump log of the vehicle bus with deploy/can/vehicle.dbc through independent
libraries (python3-can reads the log, python3-canmatrix reads the DBC and decodes) and compares
every signal with the sender's own log (JSON lines, see can_dbc_crosscheck_sender.cpp).
Also recomputes each frame's CRC-8 SAE J1850 from the DBC's TeleopDataId attribute and the
sender's epoch (logged by the sender: it is never on the bus).

    dbc_crosscheck.py VEHICLE_DBC CANDUMP_LOG OWN_LOG
"""
import json
import sys

import can
import canmatrix
import canmatrix.formats

MARKER_IDS = (0x7FE, 0x7FF)  # start and end markers of the recording, not vehicle messages


def crc8_sae_j1850(data):
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def main(dbc_path, candump_path, own_path):
    db = canmatrix.formats.loadp_flat(dbc_path)
    frames = [m for m in can.CanutilsLogReader(candump_path) if m.arbitration_id not in MARKER_IDS]
    with open(own_path, encoding="utf-8") as own_file:
        own = [json.loads(line) for line in own_file if line.strip()]
    failures = []
    if len(frames) != len(own):
        failures.append(f"candump recorded {len(frames)} frames, the sender logged {len(own)}")
    compared = 0
    for index, (message, expected) in enumerate(zip(frames, own)):
        where = f"frame {index} (id 0x{message.arbitration_id:03X})"
        if message.is_extended_id or message.arbitration_id != expected["id"]:
            failures.append(f"{where}: the sender logged id 0x{expected['id']:03X}")
            continue
        frame = db.frame_by_id(canmatrix.ArbitrationId(message.arbitration_id))
        if frame is None:
            failures.append(f"{where}: not in the DBC")
            continue
        if len(message.data) != frame.size:
            failures.append(f"{where}: dlc {len(message.data)}, the DBC says {frame.size}")
            continue
        data_id = int(frame.attribute("TeleopDataId", db))
        crc = crc8_sae_j1850(bytes([data_id & 0xFF, data_id >> 8, expected["epoch"]])
                             + bytes(message.data[1:]))
        decoded = frame.decode(bytes(message.data))
        # Signal names are unique across the DBC: "<Message>_<signal>".
        crc_name, counter_name = f"{frame.name}_crc", f"{frame.name}_alive_counter"
        if crc_name not in decoded or counter_name not in decoded:
            failures.append(f"{where}: no {crc_name} and {counter_name} in the DBC")
            continue
        if crc != decoded[crc_name].raw_value or crc != expected["crc"]:
            failures.append(f"{where}: CRC {decoded[crc_name].raw_value}, recomputed {crc}")
        if decoded[counter_name].raw_value != expected["alive_counter"]:
            failures.append(f"{where}: alive counter {decoded[counter_name].raw_value}, "
                            f"the sender logged {expected['alive_counter']}")
        names = set(decoded) - {crc_name, counter_name}
        expected_names = {f"{frame.name}_{name}" for name in expected["signals"]}
        if names != expected_names:
            failures.append(f"{where}: DBC signals {sorted(names)}, "
                            f"the sender logged {sorted(expected_names)}")
            continue
        for short_name, value in expected["signals"].items():
            name = f"{frame.name}_{short_name}"
            signal = frame.signal_by_name(name)
            physical = float(decoded[name].phys_value)
            # Both sides decode the same raw value: they agree to rounding of the factor.
            tolerance = float(signal.factor) * 1e-6
            if abs(physical - value) > tolerance:
                failures.append(f"{where}.{name}: DBC {physical}, the sender logged {value}")
            if not float(signal.min) - tolerance <= physical <= float(signal.max) + tolerance:
                failures.append(f"{where}.{name}: {physical} outside the DBC's range")
            compared += 1
    for failure in failures[:50]:
        print("FAIL:", failure)
    if failures:
        print(f"{len(failures)} mismatches")
        return 1
    print(f"DBC cross-check: {len(frames)} frames, {compared} signal values agree")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
