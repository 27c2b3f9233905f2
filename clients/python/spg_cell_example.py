#!/usr/bin/python3
"""Cell-controller example for spgd: sense the object's stiffness, then grasp it by force.

Uses the spg_client package (clients/python; Debian's python3-grpcio and python3-protobuf): put
the build's package directory (<build>/clients/python/package) on PYTHONPATH or pass --stubs DIR,
or install it (python3 -m pip install --no-build-isolation --no-index clients/python).

    spg_cell_example.py --address 127.0.0.1:50051 --force 1.0 [--closed-loop] [--progress]

Security (docs/security.md): --ca CA.pem for TLS, --cert/--key for mutual TLS, --token-file for a
bearer token, --lease to hold the control lease for the run (retained on a thread, returned at
the end).

Prints the profile, the classification and the grasp, and as its last line
`RESULT {...}` (JSON; NaN written as "NaN", as every spg JSON output) for scripts. Exit status 0
on success, 1 when a call fails (the status code name, the reason and the message on stderr).
"""
import argparse
import json
import math
import sys
import threading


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
    p.add_argument("--ca", default="", help="TLS: PEM file of the CA of spgd's certificate")
    p.add_argument("--cert", default="", help="mutual TLS: this client's certificate (PEM)")
    p.add_argument("--key", default="", help="mutual TLS: this client's private key (PEM)")
    p.add_argument("--token-file", default="", help="file holding a bearer token")
    p.add_argument("--lease", action="store_true", help="acquire the control lease for the run")
    return p.parse_args()


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def open_channel(args, grpc):
    if not (args.ca or args.cert):
        return grpc.insecure_channel(args.address)
    creds = grpc.ssl_channel_credentials(
        root_certificates=read_bytes(args.ca) if args.ca else None,
        private_key=read_bytes(args.key) if args.key else None,
        certificate_chain=read_bytes(args.cert) if args.cert else None)
    return grpc.secure_channel(args.address, creds)


class Lease:
    """Holds the lease: retains it at a third of its timeout until stopped, then returns it."""

    def __init__(self, stub, pb2, metadata, timeout):
        self.stub, self.pb2, self.metadata = stub, pb2, metadata
        self.lease = stub.AcquireLease(pb2.AcquireLeaseRequest(), metadata=metadata,
                                       timeout=timeout).lease
        self.stopping = threading.Event()
        self.thread = threading.Thread(target=self._retain, daemon=True)
        self.thread.start()

    def _retain(self):
        period = max(self.lease.timeout_ms / 3000.0, 0.01)
        while not self.stopping.wait(period):
            try:
                self.stub.RetainLease(self.pb2.RetainLeaseRequest(lease_id=self.lease.id),
                                      metadata=self.metadata, timeout=period * 2)
            except Exception:  # lost: the next motion says why
                return

    def close(self):
        self.stopping.set()
        self.thread.join()
        try:
            self.stub.ReturnLease(self.pb2.ReturnLeaseRequest(lease_id=self.lease.id),
                                  metadata=self.metadata, timeout=10)
        except Exception:
            pass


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
    import grpc
    from spg_client import Client, SpgError
    from spg.v1 import lease_pb2

    follow = show_progress if args.progress else None
    metadata = []
    if args.token_file:  # sent by hand: grpc refuses call credentials on a plaintext channel
        metadata.append(("authorization",
                         "Bearer " + read_bytes(args.token_file).decode().strip()))
    lease = None
    client = Client(args.address, timeout=args.timeout, channel=open_channel(args, grpc),
                    metadata=metadata)
    try:  # the lease is returned (finally) before the channel closes
        info = client.info()
        print(f"spgd {info.daemon_version} ({info.api_version}), gripper {info.gripper_id}, "
              f"driver {info.driver_kind}")
        state = client.state()
        print(f"active SPA models: left {state.left_active_model_id or '-'}, "
              f"right {state.right_active_model_id or '-'}")
        if args.lease:
            try:
                lease = Lease(client.stub, lease_pb2, metadata, args.timeout)
            except grpc.RpcError as err:
                raise client.decode(err) from None
            client.metadata.append(("spg-lease", lease.lease.id))
            print(f"lease held by {lease.lease.holder}")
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
        print(f"classified as {c.label or '(none)'} (score {fmt(c.score)}, probability "
              f"{fmt(c.probability) if c.HasField('probability') else '-'}); ranking: "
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
    finally:
        if lease:
            lease.close()
        client.close()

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
        "revised_profile_id": grasp.revised_profile_id,
    }
    print("RESULT " + json.dumps({k: json_value(v) for k, v in result.items()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
