"""Python client of spgd (gRPC service spg.v1.Gripper).

    from spg_client import Client, SpgError
    with Client("127.0.0.1:50051") as c:
        profile = c.sense(progress=lambda p: print(p.step, p.steps, p.phase)).profile
        grasp = c.grasp(force_n=1.0, profile_id=profile.id, closed_loop=True)

Every call has a deadline (the client's timeout). A refused call raises SpgError (or its subclass
for the status code) with the code, the stable reason, the field at fault and the details,
decoded from the standard `grpc-status-details-bin` trailer (google.rpc.Status).
"""
from .client import Client
from .errors import (AbortedError, FailedPreconditionError, InvalidArgumentError, NotFoundError,
                     OutOfRangeError, SpgError, UnavailableError, decode_rpc_error)

__all__ = ["Client", "SpgError", "InvalidArgumentError", "OutOfRangeError", "NotFoundError",
           "FailedPreconditionError", "AbortedError", "UnavailableError", "decode_rpc_error"]
