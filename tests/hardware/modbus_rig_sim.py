#!/usr/bin/python3
"""A simulated Modbus TCP calibration rig, written with pymodbus (Debian's python3-pymodbus 3.0),
for the hardware driver's rig tests: a linear stage that imposes the SPA's tip deflection and a load
cell that reads the tip force. A separate process from the regulator simulator
(modbus_regulator_sim.py); it reads the regulator's true pressure from that simulator's state file.

Register map (0-based protocol addresses; docs/hardware.md shows the matching driver keys):
  holding 0      stage position set-point, uint16, 0.001 mm per count
  input 0        stage position feedback, int16, 0.001 mm per count
  input 2-3      load-cell force, float32 N, high word first

Physics:
  stage      first order toward the set-point, x += (sp - x) * (1 - exp(-dt / tau))
  finger     the force of the physical finger at the stage's position x and the regulator's current
             (true) pressure P: the study's raw calibration table (--table, Table 4 verbatim,
             delta_s_mm,pressure_kpa,force_n) interpolated bilinearly; below the table's lowest
             pressure it scales linearly to 0 N at 0 kPa, beyond its ranges it is held at the edge.
             It is not the per-pressure straight lines that FitSPAModel fits.
  load cell  the finger force plus Gaussian noise (--noise N); a finger force of 0 N (no contact)
             reads exactly 0 N (the load cell's dead band).
Switches, read from the control file (JSON, polled every 20 ms; absent keys are off):
  drop: true        closes every connection and stops listening until drop is false again
State for the tests: --state file (JSON: setpoint_mm, position_mm, moves, force_reads, listening,
last_force_n, last_pressure_kpa), rewritten atomically every 20 ms. The bound address goes to
--address-file ("127.0.0.1:PORT"), written atomically once listening. Ends on SIGTERM / SIGINT.
"""
import argparse
import asyncio
import bisect
import json
import math
import random
import struct
import time

from pymodbus.interfaces import IModbusSlaveContext
from modbus_regulator_sim import add_tcp_args, serve_tcp  # this folder: the same TCP loop


class Finger:
    """The study's raw calibration table, interpolated bilinearly (deflection x pressure)."""

    def __init__(self, path):
        table = {}
        with open(path, encoding="utf-8") as f:
            lines = [line for line in f if line.strip() and not line.startswith("#")]
        for line in lines[1:]:
            d, p, force = (float(v) for v in line.split(","))
            table[(round(d, 6), round(p, 6))] = force
        self.d = sorted({k[0] for k in table})
        self.p = sorted({k[1] for k in table})
        self.table = table

    @staticmethod
    def bracket(axis, v):
        v = min(max(v, axis[0]), axis[-1])
        i = min(max(bisect.bisect_right(axis, v) - 1, 0), len(axis) - 2)
        return i, (v - axis[i]) / (axis[i + 1] - axis[i])

    def force_n(self, d, p):
        if p < self.p[0]:
            return max(p, 0.0) / self.p[0] * self.force_n(d, self.p[0])
        i, u = self.bracket(self.d, d)
        j, w = self.bracket(self.p, p)
        f = self.table
        d0, d1, p0, p1 = self.d[i], self.d[i + 1], self.p[j], self.p[j + 1]
        return ((1 - u) * (1 - w) * f[(d0, p0)] + u * (1 - w) * f[(d1, p0)] +
                (1 - u) * w * f[(d0, p1)] + u * w * f[(d1, p1)])


class Rig(IModbusSlaveContext):
    """The stage and the load cell behind the registers."""

    def __init__(self, finger, regulator_state, tau, noise, seed):
        self.finger, self.regulator_state = finger, regulator_state
        self.tau, self.noise = tau, noise
        self.rng = random.Random(seed)
        self.setpoint = self.position = 0.0
        self.t = time.monotonic()
        self.control = {}
        self.moves = self.force_reads = 0
        self.last_force = self.last_pressure = 0.0

    def step(self):
        now = time.monotonic()
        self.position += (self.setpoint - self.position) * (1.0 - math.exp(-(now - self.t) /
                                                                            self.tau))
        self.t = now

    def pressure_kpa(self):
        """The regulator's true pressure (its simulator rewrites the file every 20 ms)."""
        try:
            with open(self.regulator_state, encoding="utf-8") as f:
                return float(json.load(f)["pressure_kpa"])
        except (OSError, ValueError, KeyError):
            return self.last_pressure

    def load_cell(self):
        self.last_pressure = self.pressure_kpa()
        force = self.finger.force_n(self.position, self.last_pressure)
        self.last_force = force + self.rng.gauss(0.0, self.noise) if force > 0.0 else 0.0
        self.force_reads += 1
        return self.last_force

    def reset(self):
        pass

    def validate(self, fx, address, count=1):
        return 0 <= address and address + count <= 8

    def getValues(self, fx, address, count=1):  # noqa: N802 (pymodbus's name)
        self.step()
        regs = [0] * 8
        if self.decode(fx) == "h":
            regs[0] = int(round(self.setpoint * 1000.0)) & 0xFFFF
        else:
            regs[0] = max(-32768, min(32767, int(round(self.position * 1000.0)))) & 0xFFFF
            if address <= 2 < address + count:
                regs[2], regs[3] = struct.unpack(">HH", struct.pack(">f", self.load_cell()))
        return regs[address:address + count]

    def setValues(self, fx, address, values):  # noqa: N802
        self.step()
        if self.decode(fx) == "h" and address == 0:
            self.setpoint = values[0] * 0.001
            self.moves += 1

    def state(self, listening):
        self.step()
        return {"setpoint_mm": self.setpoint, "position_mm": self.position, "moves": self.moves,
                "force_reads": self.force_reads, "listening": listening,
                "last_force_n": self.last_force, "last_pressure_kpa": self.last_pressure}


async def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_tcp_args(ap)
    ap.add_argument("--control", required=True)
    ap.add_argument("--state", required=True)
    ap.add_argument("--table", required=True, help="delta_s_mm,pressure_kpa,force_n CSV")
    ap.add_argument("--regulator-state", required=True,
                    help="the regulator simulator's --state file (its true pressure)")
    ap.add_argument("--tau", type=float, default=0.03, help="stage time constant, s")
    ap.add_argument("--noise", type=float, default=0.003, help="load-cell noise sigma, N")
    ap.add_argument("--seed", type=int, default=2)
    args = ap.parse_args()

    rig = Rig(Finger(args.table), args.regulator_state, args.tau, args.noise, args.seed)
    await serve_tcp(rig, args.port, args.address_file, args.control, args.state)


if __name__ == "__main__":
    asyncio.run(main())
