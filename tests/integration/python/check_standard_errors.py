#!/usr/bin/python3
"""A client that reads only the standard trailer: grpc-status-details-bin (google.rpc.Status).

Sends one refused request (a sweep pressure above the limit) with the generated spg.v1 request
message and decodes the error with nothing but the google.rpc messages; prints what it found as
one JSON line for the test to compare. Usage: check_standard_errors.py ADDRESS PACKAGE_DIR
"""
import json
import sys


def main():
    address, package_dir = sys.argv[1], sys.argv[2]
    sys.path.insert(0, package_dir)
    import grpc
    from google.rpc import error_details_pb2, status_pb2
    from spg.v1 import gripper_pb2

    channel = grpc.insecure_channel(address)
    call = channel.unary_unary(
        "/spg.v1.Gripper/SenseStiffness",
        request_serializer=gripper_pb2.SenseStiffnessRequest.SerializeToString,
        response_deserializer=gripper_pb2.SenseStiffnessResponse.FromString)
    try:
        call(gripper_pb2.SenseStiffnessRequest(pressures_kpa=[50, 150]), timeout=60)
        print(json.dumps({"error": "the call succeeded"}))
        return 1
    except grpc.RpcError as err:
        raw = dict(err.trailing_metadata() or ()).get("grpc-status-details-bin")
        out = {"grpc_code": err.code().name, "has_standard_trailer": raw is not None}
        if raw is None:
            print(json.dumps(out))
            return 1
        status = status_pb2.Status.FromString(raw)
        out.update(code=status.code, message=status.message, same_message=(
            status.message == err.details()), types=[d.type_url for d in status.details])
        for d in status.details:
            if d.Is(error_details_pb2.ErrorInfo.DESCRIPTOR):
                info = error_details_pb2.ErrorInfo()
                d.Unpack(info)
                out.update(reason=info.reason, domain=info.domain, metadata=dict(info.metadata))
            elif d.Is(error_details_pb2.BadRequest.DESCRIPTOR):
                bad = error_details_pb2.BadRequest()
                d.Unpack(bad)
                out["violations"] = [v.field for v in bad.field_violations]
        print(json.dumps(out))
        return 0
    finally:
        channel.close()


if __name__ == "__main__":
    sys.exit(main())
