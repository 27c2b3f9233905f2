#!/usr/bin/python3
"""A reflection-only client: lists spgd's services, fetches every file they need (following
dependencies), builds a descriptor pool from nothing else, then calls grpc.health.v1.Health/Check
with message classes made from that pool. Prints one JSON line for the test to compare.

Usage: check_reflection.py ADDRESS REFLECTION_PB2_PY VERSION
REFLECTION_PB2_PY is the module generated from Debian's grpc-proto reflection.proto of VERSION
(v1alpha or v1), loaded by path: grpcio's own `grpc` package has no reflection modules.
"""
import importlib.util
import json
import sys


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main():
    address, module_path, version = sys.argv[1], sys.argv[2], sys.argv[3]
    import grpc
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    rpb = load(module_path, f"reflection_{version}_pb2")
    channel = grpc.insecure_channel(address)
    info = channel.stream_stream(
        f"/grpc.reflection.{version}.ServerReflection/ServerReflectionInfo",
        request_serializer=rpb.ServerReflectionRequest.SerializeToString,
        response_deserializer=rpb.ServerReflectionResponse.FromString)

    def ask(**kwargs):
        (reply,) = list(info(iter([rpb.ServerReflectionRequest(**kwargs)]), timeout=30))
        if reply.HasField("error_response"):
            raise LookupError(f"{kwargs}: {reply.error_response.error_message}")
        return reply

    out = {"version": version, "errors": []}
    services = [s.name for s in ask(list_services="").list_services_response.service]
    out["services"] = sorted(services)
    files = {}

    def take(reply):
        for raw in reply.file_descriptor_response.file_descriptor_proto:
            fd = descriptor_pb2.FileDescriptorProto.FromString(raw)
            files.setdefault(fd.name, fd)

    for service in services:
        try:
            take(ask(file_containing_symbol=service))
        except LookupError as e:
            out["errors"].append(str(e))
    missing = set()
    for _ in range(100):  # every dependency by file name (bounded)
        wanted = {d for fd in files.values() for d in fd.dependency} - set(files) - missing
        if not wanted:
            break
        for dep in sorted(wanted):
            try:
                take(ask(file_by_filename=dep))
            except LookupError as e:
                missing.add(dep)
                out["errors"].append(str(e))
    out["files"] = sorted(files)

    pool = descriptor_pool.DescriptorPool()
    added = set()

    def add(name):
        if name in added:
            return
        for dep in files[name].dependency:
            add(dep)
        pool.Add(files[name])
        added.add(name)

    for name in files:
        add(name)
    health = pool.FindServiceByName("grpc.health.v1.Health")
    check = health.FindMethodByName("Check")
    factory = message_factory.MessageFactory(pool)
    request_cls = factory.GetPrototype(check.input_type)
    response_cls = factory.GetPrototype(check.output_type)
    call = channel.unary_unary("/grpc.health.v1.Health/Check",
                               request_serializer=request_cls.SerializeToString,
                               response_deserializer=response_cls.FromString)
    out["health"] = {}
    for name in ("", "spg.v1.Gripper"):
        reply = call(request_cls(service=name), timeout=30)
        out["health"][name] = check.output_type.fields_by_name["status"].enum_type \
            .values_by_number[reply.status].name
    out["gripper_methods"] = sorted(
        m.name for m in pool.FindServiceByName("spg.v1.Gripper").methods)
    channel.close()
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
