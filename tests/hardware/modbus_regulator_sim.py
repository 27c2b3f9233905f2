#!/usr/bin/python3
"""A simulated Modbus TCP pressure regulator, written with pymodbus (Debian's python3-pymodbus 3.0),
for the hardware driver's tests: an implementation of the protocol nobody on this project wrote.

Register map (0-based protocol addresses; docs/hardware.md shows the matching driver keys):
  holding 0      set-point, uint16, 0.1 kPa per count
  coil 0         vent: ON opens the exhaust (target 0 kPa until the coil is OFF again)
  input 0        measured pressure, uint16, 0.1 kPa per count
  input 2-3      measured pressure, float32 kPa, high word first
  input 10       status: bit 0 OVERPRESSURE, bit 1 SUPPLY_LOW (from the control file)

Physics: first order toward the target, p += (target - p) * (1 - exp(-dt / tau)), Gaussian sensor
noise. Switches, read from the control file (JSON, polled every 20 ms; absent keys are off):
  stuck: true       the sensor keeps its last reading
  drop: true        closes every connection and stops listening until drop is false again
  exception: N      answers every request with Modbus exception N
  delay_ms: N       answers every request N ms late
  alarm: N          the status register's value
State for the tests: --state file (JSON: setpoint_kpa, pressure_kpa, vent, writes, vents,
requests, listening and the switches in force), rewritten atomically every 20 ms. The bound address goes to
--address-file ("127.0.0.1:PORT"), written atomically once listening. Ends on SIGTERM / SIGINT.
"""
import argparse
import asyncio
import json
import math
import os
import random
import signal
import struct
import time

from pymodbus.datastore import ModbusServerContext
from pymodbus.interfaces import IModbusSlaveContext
from pymodbus.pdu import ExceptionResponse
from pymodbus.server.async_io import ModbusConnectedRequestHandler, ModbusTcpServer


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


class Regulator(IModbusSlaveContext):
    """The device behind the registers."""

    def __init__(self, tau, noise, seed):
        self.tau, self.noise = tau, noise
        self.rng = random.Random(seed)
        self.setpoint = 0.0
        self.vent = False
        self.pressure = 0.0
        self.last_read = 0.0
        self.t = time.monotonic()
        self.control = {}
        self.writes = self.vents = self.requests = 0

    def step(self):
        now = time.monotonic()
        target = 0.0 if self.vent else self.setpoint
        self.pressure += (target - self.pressure) * (1.0 - math.exp(-(now - self.t) / self.tau))
        self.t = now

    def sensor(self):
        if not self.control.get("stuck"):
            self.last_read = self.pressure + self.rng.gauss(0.0, self.noise)
        return self.last_read

    def reset(self):
        pass

    def validate(self, fx, address, count=1):
        return 0 <= address and address + count <= 16

    def getValues(self, fx, address, count=1):  # noqa: N802 (pymodbus's name)
        self.requests += 1
        delay = self.control.get("delay_ms", 0)
        if delay:
            time.sleep(delay / 1000.0)  # blocks the loop: a slow device answers nobody meanwhile
        self.step()
        kind = self.decode(fx)
        if kind == "c":
            return [self.vent] + [False] * (count - 1)
        if kind == "h":
            regs = [0] * 16
            regs[0] = int(round(self.setpoint * 10.0)) & 0xFFFF
        else:
            reading = self.sensor()
            regs = [0] * 16
            regs[0] = max(0, min(0xFFFF, int(round(reading * 10.0))))
            hi, lo = struct.unpack(">HH", struct.pack(">f", reading))
            regs[2], regs[3] = hi, lo
            regs[10] = int(self.control.get("alarm", 0)) & 0xFFFF
        return regs[address:address + count]

    def setValues(self, fx, address, values):  # noqa: N802
        self.step()
        kind = self.decode(fx)
        if kind == "h" and address == 0:
            self.setpoint = values[0] * 0.1
            self.writes += 1
        elif kind == "c" and address == 0:
            self.vent = bool(values[0])
            self.vents += 1 if self.vent else 0

    def state(self, listening):
        self.step()
        return {"setpoint_kpa": self.setpoint, "pressure_kpa": self.pressure, "vent": self.vent,
                "writes": self.writes, "vents": self.vents, "requests": self.requests,
                "listening": listening, "stuck": bool(self.control.get("stuck")),
                "exception": int(self.control.get("exception", 0)),
                "delay_ms": int(self.control.get("delay_ms", 0))}


def exception_manipulator(device):
    def manipulate(response):
        code = device.control.get("exception", 0)
        if not code:
            return response, False
        exc = ExceptionResponse(response.function_code & 0x7F, code)
        exc.transaction_id, exc.unit_id = response.transaction_id, response.unit_id
        return exc, False
    return manipulate


async def serve_tcp(device, port, address_file, control, state, response_manipulator=None):
    """Serves `device` (a slave context with `control` and `state(listening)`) over Modbus TCP on
    127.0.0.1:`port` until SIGTERM/SIGINT: writes the bound address to `address_file`, rereads the
    JSON `control` file and rewrites the `state` file every 20 ms; `drop` in the control closes
    every connection and stops listening until it is false again (same port)."""
    context = ModbusServerContext(slaves=device, single=True)
    loop = asyncio.get_running_loop()
    kwargs = {"response_manipulator": response_manipulator} if response_manipulator else {}
    modbus = ModbusTcpServer(context, address=("127.0.0.1", port), loop=loop, **kwargs)
    done = asyncio.Event()
    for sig in (signal.SIGTERM, signal.SIGINT):
        loop.add_signal_handler(sig, done.set)

    async def listen(port):
        return await loop.create_server(lambda: ModbusConnectedRequestHandler(modbus),
                                        "127.0.0.1", port, reuse_address=True)

    server = await listen(port)
    port = server.sockets[0].getsockname()[1]
    write_atomically(address_file, f"127.0.0.1:{port}\n")
    while not done.is_set():
        try:
            with open(control, encoding="utf-8") as f:
                device.control = json.load(f)
        except (OSError, ValueError):
            device.control = {}
        if device.control.get("drop") and server is not None:
            server.close()
            for handler in list(modbus.active_connections.values()):
                handler.transport.abort()
            server = None
        elif not device.control.get("drop") and server is None:
            server = await listen(port)
        write_atomically(state, json.dumps(device.state(server is not None)))
        try:
            await asyncio.wait_for(done.wait(), 0.02)
        except asyncio.TimeoutError:
            pass
    if server is not None:
        server.close()


def add_tcp_args(ap):
    """The TCP server's options (serve_tcp): port (0: any) and the file its address goes to."""
    ap.add_argument("--port", type=int, default=0)
    ap.add_argument("--address-file", required=True)


def add_regulator_args(ap):
    """The regulator's options, whatever its line: control and state files, and its physics."""
    ap.add_argument("--control", required=True)
    ap.add_argument("--state", required=True)
    ap.add_argument("--tau", type=float, default=0.3)
    ap.add_argument("--noise", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=1)


async def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_tcp_args(ap)
    add_regulator_args(ap)
    args = ap.parse_args()

    device = Regulator(args.tau, args.noise, args.seed)
    await serve_tcp(device, args.port, args.address_file, args.control, args.state,
                    exception_manipulator(device))


if __name__ == "__main__":
    asyncio.run(main())
