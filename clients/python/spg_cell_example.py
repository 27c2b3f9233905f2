#!/usr/bin/python3
"""Cell-controller example for spgd: sense the object's stiffness, then grasp it by force.

Uses the spg_client package (clients/python; Debian's python3-grpcio and python3-protobuf): put
the build's package directory (<build>/clients/python/package) on PYTHONPATH or pass --stubs DIR,
or install it (python3 -m pip install --no-build-isolation --no-index clients/python).

    spg_cell_example.py --address 127.0.0.1:50051 --force 1.0 [--closed-loop] [--progress]

Prints the profile, the classification and the grasp, and as its last line
`RESULT {...}` (JSON; NaN written as "NaN", as every spg JSON output) for scripts. Exit status 0
on success, 1 when a call fails (the status code name, the reason and the message on stderr).
"""
import argparse
import json
import math
import sys


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--address", default="127.0.0.1:50051", help="spgd host:port")
    p.add_argument("--force", type=float, default=1.0, help="target force, N")
    p.add_argument("--closed-loop", action="store_true", help="correct from measured deflection")
    p.add_argument("--pressures", default="", help="sweep pressures in kPa, comma separated")
    p.add_argument("--timeout", type=float, default=120.0, help="deadline of each call, s")
    p.add_argument("--no-release", action="store_true", help="keep holding after the grasp")
    p.add_argument("--progress", action="store_true", help="print each step as it happens")
    p.add_argument("--stubs", default="", help="directory of the spg_client package")
    return p.parse_args()


def fmt(value, digits=3):
    return "-" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def json_value(value):
    """spg's JSON convention: non-finite numbers as the strings "NaN", "Infinity", "-Infinity"."""
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    return value


def show_progress(p):
    print(f"  {p.operation} step {p.step}/{p.steps} {p.phase} {p.pressure_kpa:.1f} kPa "
          f"deflection {fmt(p.deflection_mm)} mm force {fmt(p.force_n)} N", flush=True)


def main():
    args = parse_args()
    if args.stubs:
        sys.path.insert(0, args.stubs)
    from spg_client import Client, SpgError

    follow = show_progress if args.progress else None
    try:
        with Client(args.address, timeout=args.timeout) as client:
            info = client.info()
            print(f"spgd {info.daemon_version} ({info.api_version}), gripper {info.gripper_id}, "
                  f"driver {info.driver_kind}")
            pressures = [float(x) for x in args.pressures.split(",")] if args.pressures else []
            profile = client.sense(pressures, progress=follow).profile
            print(f"profile {profile.id}: gap {fmt(profile.gap_mm)} mm, "
                  f"object width {fmt(profile.object_width_mm)} mm")
            print(f"{'kPa':>6} {'deflection':>10} {'deformation':>11} {'force_N':>8} "
                  f"{'k_N/mm':>7}")
            for s in profile.steps:
                print(f"{s.pressure_kpa:6.1f} {fmt(s.deflection_mm):>10} "
                      f"{fmt(s.deformation_mm):>11} {fmt(s.force_n):>8} "
                      f"{fmt(s.stiffness_n_per_mm):>7} {'' if s.accepted else s.reason}")
            c = profile.classification
            print(f"classified as {c.label or '(none)'} (score {fmt(c.score)}); ranking: "
                  + ", ".join(f"{r.label} {fmt(r.score)}" for r in c.ranking))

            grasp = client.grasp(force_n=args.force, profile_id=profile.id,
                                 closed_loop=args.closed_loop,
                                 progress=follow if args.closed_loop else None)
            from spg.v1 import gripper_pb2
            outcome = gripper_pb2.GraspOutcome.Name(grasp.outcome)
            print(f"grasp to {args.force} N: plan {fmt(grasp.plan.pressure_kpa, 2)} kPa "
                  f"(predicted {fmt(grasp.plan.predicted_force_n)} N, "
                  f"{fmt(grasp.plan.predicted_deformation_mm)} mm); {outcome}; applied "
                  f"{fmt(grasp.applied_pressure_kpa, 2)} kPa, measured "
                  f"{fmt(grasp.measured_force_n)} N, {fmt(grasp.measured_deformation_mm)} mm")
            if not args.no_release:
                client.release()
                print("released")
    except SpgError as err:
        where = f" (field {err.field})" if err.field and err.field not in err.message else ""
        print(f"{err.code.name}: {err.reason + ': ' if err.reason else ''}{err.message}{where}",
              file=sys.stderr)
        return 1

    result = {
        "profile_id": profile.id,
        "label": c.label,
        "score": c.score,
        "target_force_n": args.force,
        "outcome": outcome,
        "plan_pressure_kpa": grasp.plan.pressure_kpa,
        "applied_pressure_kpa": grasp.applied_pressure_kpa,
        "measured_force_n": grasp.measured_force_n,
        "measured_deformation_mm": grasp.measured_deformation_mm,
    }
    print("RESULT " + json.dumps({k: json_value(v) for k, v in result.items()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
