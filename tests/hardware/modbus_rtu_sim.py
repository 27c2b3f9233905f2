#!/usr/bin/python3
"""The simulated pressure regulator of modbus_regulator_sim.py (the same device, register map and
physics) served over Modbus RTU on a serial device with pymodbus's serial server (Debian's
python3-pymodbus 3.0 with python3-serial). The tests give it one end of a pseudo-terminal pair
made by socat; spgd's RTU configuration names the other end.

--device: the serial device to serve on; --baud, --parity (N/E/O), --stop-bits as on the line.
--control, --state, --tau, --noise, --seed as for modbus_regulator_sim.py (the drop switch is TCP
only). Once the device is open, "rtu:DEVICE" is written atomically to --ready-file. Ends on
SIGTERM / SIGINT.
"""
import argparse
import asyncio
import json
import os
import signal
import sys

from pymodbus.datastore import ModbusServerContext
from pymodbus.server.async_io import ModbusSerialServer
from pymodbus.transaction import ModbusRtuFramer

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from modbus_regulator_sim import (Regulator, add_regulator_args, exception_manipulator,  # noqa: E402
                                  write_atomically)


async def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", required=True)
    ap.add_argument("--baud", type=int, default=19200)
    ap.add_argument("--parity", default="N", choices=["N", "E", "O"])
    ap.add_argument("--stop-bits", type=int, default=1, choices=[1, 2])
    ap.add_argument("--ready-file", required=True)
    add_regulator_args(ap)
    args = ap.parse_args()

    device = Regulator(args.tau, args.noise, args.seed)
    context = ModbusServerContext(slaves=device, single=True)
    server = ModbusSerialServer(context, framer=ModbusRtuFramer, port=args.device,
                                baudrate=args.baud, parity=args.parity, stopbits=args.stop_bits,
                                bytesize=8, timeout=0.05,
                                response_manipulator=exception_manipulator(device))
    await server.start()
    if server.transport is None:
        print(f"cannot open {args.device}", file=sys.stderr)
        sys.exit(1)
    loop = asyncio.get_running_loop()
    done = asyncio.Event()
    for sig in (signal.SIGTERM, signal.SIGINT):
        loop.add_signal_handler(sig, done.set)
    write_atomically(args.ready_file, f"rtu:{args.device}\n")
    while not done.is_set():
        try:
            with open(args.control, encoding="utf-8") as f:
                device.control = json.load(f)
        except (OSError, ValueError):
            device.control = {}
        write_atomically(args.state, json.dumps(device.state(True)))
        try:
            await asyncio.wait_for(done.wait(), 0.02)
        except asyncio.TimeoutError:
            pass
    await server.shutdown()


if __name__ == "__main__":
    asyncio.run(main())
