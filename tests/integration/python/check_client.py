#!/usr/bin/python3
"""The spg_client package against a real spgd: a sense followed through its progress stream,
then a refused grasp as an exception. Prints one JSON line for the test to compare.
Usage: check_client.py ADDRESS PACKAGE_DIR
"""
import json
import sys


def main():
    address, package_dir = sys.argv[1], sys.argv[2]
    sys.path.insert(0, package_dir)
    from spg_client import Client, OutOfRangeError, SpgError

    out = {}
    events = []
    with Client(address, timeout=120) as client:
        profile = client.sense(progress=events.append).profile
        out["profile_id"] = profile.id
        out["profile_steps"] = len(profile.steps)
        out["progress"] = [{"phase": e.phase, "step": e.step, "steps": e.steps,
                            "pressure_kpa": e.pressure_kpa, "operation": e.operation,
                            "operation_id": e.operation_id} for e in events]
        # A model per finger: set the right finger's only, then both again; a bad side never
        # leaves the client.
        state = client.state()
        out["left_before"] = state.left_active_model_id
        client.set_active_model(state.left_active_model_id, side="right")
        try:
            client.set_active_model(state.left_active_model_id, side="middle")
            out["bad_side"] = "sent"
        except ValueError:
            out["bad_side"] = "ValueError"
        after = client.state()
        out["right_after"] = after.right_active_model_id
        out["left_after"] = after.left_active_model_id
        ops = client.list_profiles().profiles
        out["latest_profile_id"] = ops[0].id if ops else ""
        try:
            client.grasp(force_n=50.0, profile_id=profile.id)
            out["grasp_error"] = None
        except SpgError as err:
            out["grasp_error"] = {
                "class": type(err).__name__, "is_out_of_range": isinstance(err, OutOfRangeError),
                "code": err.code.name, "reason": err.reason, "field": err.field,
                "range": list(err.range) if err.range else None,
                "detail_types": sorted(type(d).__name__ for d in err.details)}
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
