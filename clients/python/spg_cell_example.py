#!/usr/bin/python3
"""Cell-controller example for spgd: sense the object's stiffness, then grasp it by force.

Uses Debian's python3-grpcio and the spg.v1 stubs generated at build time (put their directory on
PYTHONPATH, or pass --stubs DIR; the build writes them to <build>/clients/python/stubs).

    spg_cell_example.py --address 127.0.0.1:50051 --force 1.0 [--closed-loop]

Prints the profile, the classification and the grasp, and as its last line
`RESULT {...}` (JSON) for scripts. Exit status 0 on success, 1 when a call fails (the status code
name, the reason and the message on stderr).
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
    p.add_argument("--stubs", default="", help="directory of the generated spg/v1 modules")
    return p.parse_args()


def fmt(value, digits=3):
    return "-" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def error_reason(err):
    """The stable reason: from the spg-error-bin trailer, else the message's [REASON] prefix."""
    from spg.v1 import error_pb2
    for key, value in err.trailing_metadata() or ():
        if key == "spg-error-bin":
            detail = error_pb2.ErrorDetail()
            detail.ParseFromString(value)
            return detail.reason
    text = err.details() or ""
    return text[1:text.index("]")] if text.startswith("[") and "]" in text else ""


def main():
    args = parse_args()
    if args.stubs:
        sys.path.insert(0, args.stubs)
    import grpc
    from spg.v1 import gripper_pb2, gripper_pb2_grpc

    channel = grpc.insecure_channel(args.address)
    stub = gripper_pb2_grpc.GripperStub(channel)
    try:
        info = stub.GetInfo(gripper_pb2.GetInfoRequest(), timeout=args.timeout)
        print(f"spgd {info.daemon_version} ({info.api_version}), gripper {info.gripper_id}, "
              f"driver {info.driver_kind}")

        request = gripper_pb2.SenseStiffnessRequest()
        if args.pressures:
            request.pressures_kpa.extend(float(x) for x in args.pressures.split(","))
        profile = stub.SenseStiffness(request, timeout=args.timeout).profile
        print(f"profile {profile.id}: gap {fmt(profile.gap_mm)} mm, "
              f"object width {fmt(profile.object_width_mm)} mm")
        print(f"{'kPa':>6} {'deflection':>10} {'deformation':>11} {'force_N':>8} {'k_N/mm':>7}")
        for s in profile.steps:
            print(f"{s.pressure_kpa:6.1f} {fmt(s.deflection_mm):>10} {fmt(s.deformation_mm):>11} "
                  f"{fmt(s.force_n):>8} {fmt(s.stiffness_n_per_mm):>7} "
                  f"{'' if s.accepted else s.reason}")
        c = profile.classification
        print(f"classified as {c.label or '(none)'} (score {fmt(c.score)}); ranking: "
              + ", ".join(f"{r.label} {fmt(r.score)}" for r in c.ranking))

        grasp = stub.Grasp(gripper_pb2.GraspRequest(target_force_n=args.force,
                                                    profile_id=profile.id,
                                                    closed_loop=args.closed_loop),
                           timeout=args.timeout)
        outcome = gripper_pb2.GraspOutcome.Name(grasp.outcome)
        print(f"grasp to {args.force} N: plan {fmt(grasp.plan.pressure_kpa, 2)} kPa "
              f"(predicted {fmt(grasp.plan.predicted_force_n)} N, "
              f"{fmt(grasp.plan.predicted_deformation_mm)} mm); {outcome}; applied "
              f"{fmt(grasp.applied_pressure_kpa, 2)} kPa, measured {fmt(grasp.measured_force_n)} N, "
              f"{fmt(grasp.measured_deformation_mm)} mm")
        if not args.no_release:
            stub.Release(gripper_pb2.ReleaseRequest(), timeout=args.timeout)
            print("released")
    except grpc.RpcError as err:
        reason = error_reason(err)
        print(f"{err.code().name}: {reason + ': ' if reason else ''}{err.details()}",
              file=sys.stderr)
        return 1
    finally:
        channel.close()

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
    print("RESULT " + json.dumps(result, allow_nan=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
