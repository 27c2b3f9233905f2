#!/usr/bin/python3
"""What an eavesdropper on the loopback interface sees of spgd's traffic (issue 12).

A raw packet capture (AF_PACKET bound to "lo", needs CAP_NET_RAW) runs while a real spgd publishes
and a client reads; the test looks for a distinctive marker, the gripper_id (a fresh random
string), in the UDP/TCP payloads:
  dds   plain telemetry: the marker is in the RTPS payloads (the capture works and would see it);
        DDS Security on the keystore of deploy/make-dds-security.sh (governance: rtps, data and
        metadata ENCRYPT): not one captured byte sequence holds it, while the authorised
        subscriber (identity "reader") receives state samples carrying it.
  grpc  GetState over plaintext gRPC: the marker is in the TCP payloads to/from spgd's port;
        over TLS (deploy/make-test-certs.sh): it is not, while the call still returns it.
Usage: wire_capture.py dds|grpc --spgd P --telemetry P --spgctl P --make-dds-security P
       --make-test-certs P --dds-config XML --scratch DIR
Exit 0 pass, 1 fail, 77 skipped (no CAP_NET_RAW: the reason is printed; ctest SKIP_RETURN_CODE).
Every wait is bounded; only processes started here are stopped, by their pid.
"""
import argparse
import os
import pathlib
import re
import secrets
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

SKIP = 77
ETH_P_ALL = 0x0003


class Capture:
    """Frames of `lo` collected on a thread until stop() (or max_s). Payloads by protocol."""

    def __init__(self, max_s=120.0):
        self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
        self.sock.bind(("lo", 0))
        self.sock.settimeout(0.2)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
        self.udp, self.tcp = [], []  # (src port, dst port, payload)
        self.frames = 0
        self.deadline = time.monotonic() + max_s
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.done.is_set() and time.monotonic() < self.deadline:
            try:
                frame = self.sock.recv(65600)
            except socket.timeout:
                continue
            self.frames += 1
            self._parse(frame)

    def _parse(self, frame):
        if len(frame) < 34 or frame[12:14] != b"\x08\x00":  # Ethernet + IPv4 only
            return
        ip = frame[14:]
        ihl = (ip[0] & 0x0F) * 4
        proto, total = ip[9], struct.unpack("!H", ip[2:4])[0]
        body = ip[ihl:total]
        if proto == 17 and len(body) >= 8:
            sport, dport = struct.unpack("!HH", body[:4])
            self.udp.append((sport, dport, bytes(body[8:])))
        elif proto == 6 and len(body) >= 20:
            sport, dport = struct.unpack("!HH", body[:4])
            off = (body[12] >> 4) * 4
            if len(body) > off:
                self.tcp.append((sport, dport, bytes(body[off:])))

    def stop(self):
        self.done.set()
        self.thread.join(timeout=5)
        self.sock.close()


def open_capture():
    try:
        return Capture()
    except PermissionError as e:
        print(f"SKIP: no raw packet capture on lo ({e}); needs CAP_NET_RAW")
        sys.exit(SKIP)
    except OSError as e:
        print(f"SKIP: no raw packet capture on lo ({e})")
        sys.exit(SKIP)


class Procs:
    def __init__(self, scratch):
        self.scratch, self.live = scratch, []

    def start(self, argv, name, env=None):
        out = open(self.scratch / f"{name}.out", "wb")
        err = open(self.scratch / f"{name}.err", "wb")
        p = subprocess.Popen(argv, stdout=out, stderr=err, stdin=subprocess.DEVNULL,
                             env=env or os.environ.copy())
        self.live.append(p)
        return p

    def stop(self, p, grace=30):
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(grace)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(10)
        return p.returncode

    def stop_all(self):
        for p in self.live:
            self.stop(p)

    def text(self, name):
        out = b""
        for ext in ("out", "err"):
            f = self.scratch / f"{name}.{ext}"
            out += f.read_bytes() if f.exists() else b""
        return out.decode(errors="replace")


def wait_address(path, proc, timeout=60):
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.poll() is None:
        if path.exists() and path.read_text().endswith("\n"):
            return path.read_text().strip()
        time.sleep(0.05)
    return ""


def tagged_config(template, scratch, tag):
    """A copy of the loopback config with a discovery tag of its own (no other test's traffic)."""
    text = pathlib.Path(template).read_text()
    text = text.replace("<Discovery>", f"<Discovery>\n      <Tag>{tag}</Tag>", 1)
    path = scratch / f"cyclonedds-{tag}.xml"
    path.write_text(text)
    return path


def submessages(rtps):
    """The submessage ids of one RTPS datagram, in order (hex), e.g. "0e 15" (INFO_DST, DATA)."""
    ids, i = [], 20
    while i + 4 <= len(rtps):
        sid, flags = rtps[i], rtps[i + 1]
        length = int.from_bytes(rtps[i + 2:i + 4], "little" if flags & 1 else "big")
        ids.append(f"{sid:02x}")
        if length == 0:
            break
        i += 4 + length
    return " ".join(ids)


def count(payloads, needle):
    return sum(p.count(needle) for _, _, p in payloads)


def dds_run(a, scratch, secure):
    """One run: spgd publishing, one subscriber reading state for a bounded window, captured."""
    procs = Procs(scratch)
    marker = "spg-wire-" + secrets.token_hex(6)
    # The discovery tag travels in clear in SPDP (participant discovery, never encrypted, by the
    # DDS Security spec): it must not be the marker.
    tag = "spg-wire-tag-" + secrets.token_hex(6)
    cfg = tagged_config(a.dds_config, scratch, tag)
    sec_yaml, sub_sec = "", []
    if secure:
        k = scratch / "keys"
        r = subprocess.run(["/bin/sh", a.make_dds_security, str(k)], capture_output=True,
                           timeout=120)
        if r.returncode != 0:
            print("FAIL: make-dds-security.sh:", r.stderr.decode(errors="replace"))
            return None
        gov = (k / "governance.xml").read_text()
        for kind in ("rtps_protection_kind", "data_protection_kind", "metadata_protection_kind"):
            if f"<{kind}>ENCRYPT</{kind}>" not in gov:
                print(f"FAIL: the keystore's governance does not ask {kind} ENCRYPT")
                return None
        sec_yaml = (f"  security:\n    identity_ca: {k}/identity_ca.pem\n"
                    f"    identity_certificate: {k}/spgd.pem\n    private_key: {k}/spgd.key\n"
                    f"    permissions_ca: {k}/permissions_ca.pem\n"
                    f"    governance: {k}/governance.p7s\n"
                    f"    permissions: {k}/permissions-spgd.p7s\n")
        sub_sec = ["--identity-ca", f"{k}/identity_ca.pem", "--cert", f"{k}/reader.pem",
                   "--key", f"{k}/reader.key", "--permissions-ca", f"{k}/permissions_ca.pem",
                   "--governance", f"{k}/governance.p7s",
                   "--permissions", f"{k}/permissions-reader.p7s"]
    (scratch / "spgd.yaml").write_text(
        f"listen: 127.0.0.1:0\ngripper_id: {marker}\nstorage:\n  path: \":memory:\"\n"
        "driver:\n  kind: mock\n  object: medium\n  time_scale: 20\n"
        f"telemetry:\n  enabled: true\n  domain_id: 0\n  config: {cfg}\n"
        "  state_rate_hz: 50\n" + sec_yaml)
    cap = open_capture()
    try:
        spgd = procs.start([a.spgd, "--config", str(scratch / "spgd.yaml"), "--address-file",
                            str(scratch / "addr")], "spgd")
        if not wait_address(scratch / "addr", spgd):
            print("FAIL: spgd did not serve:", procs.text("spgd"))
            return None
        env = os.environ.copy()
        env.pop("CYCLONEDDS_URI", None)
        sub = procs.start([a.telemetry, "--config", str(cfg), "--topic", "state", "--json",
                           "--gripper-id", marker, "--count", "100", "--duration", "60"] + sub_sec,
                          "sub", env)
        try:
            sub.wait(90)
        except subprocess.TimeoutExpired:
            pass
        procs.stop(sub)
        procs.stop(spgd, 60)
    finally:
        cap.stop()
        procs.stop_all()
    lines = [l for l in (scratch / "sub.out").read_text(errors="replace").splitlines()
             if f'"gripper_id":"{marker}"' in l]
    rtps = [(s, d, p) for s, d, p in cap.udp if p[:4] == b"RTPS"]
    m = marker.encode()
    res = {
        "frames": cap.frames, "rtps": len(rtps), "rtps_bytes": sum(len(p) for _, _, p in rtps),
        "marker_in_rtps": count(rtps, m), "marker_anywhere": count(cap.udp + cap.tcp, m),
        "topic_name_in_rtps": count(rtps, b"spg_gripper_state"),
        "tag_in_rtps": count(rtps, tag.encode()),
        "samples_received": len(lines), "sub_log": procs.text("sub"),
    }
    # Where the marker shows: submessage layouts of the datagrams that hold it, and their ports.
    layouts = {}
    for s, d, p in rtps:
        if m in p:
            key = f"{submessages(p)} ({s}->{d})"
            layouts[key] = layouts.get(key, 0) + 1
    res["marker_layouts"] = sorted(layouts.items(), key=lambda kv: -kv[1])[:6]
    # SRTPS_PREFIX (0x33) and SEC_PREFIX (0x31) submessages: secured RTPS messages / data.
    res["srtps_messages"] = sum(1 for _, _, p in rtps if len(p) > 20 and p[20] == 0x33)
    return res


def test_dds(a, scratch):
    plain = dds_run(a, pathlib.Path(tempfile.mkdtemp(dir=scratch, prefix="plain-")), False)
    secure = dds_run(a, pathlib.Path(tempfile.mkdtemp(dir=scratch, prefix="secure-")), True)
    if plain is None or secure is None:
        return 1
    for name, r in (("plain", plain), ("secure", secure)):
        print(f"{name}: {r['frames']} frames on lo, {r['rtps']} RTPS datagrams "
              f"({r['rtps_bytes']} bytes, {r['srtps_messages']} SRTPS-protected), marker in "
              f"RTPS {r['marker_in_rtps']}x, anywhere {r['marker_anywhere']}x, topic name "
              f"'spg_gripper_state' {r['topic_name_in_rtps']}x, discovery tag "
              f"{r['tag_in_rtps']}x; subscriber got "
              f"{r['samples_received']} state samples")
        for layout, n in r["marker_layouts"]:
            print(f"  marker in {n} datagrams with submessages {layout}")
    fails = []
    if plain["samples_received"] == 0:
        fails.append("plain: the subscriber got no state: " + plain["sub_log"][:500])
    if plain["marker_in_rtps"] == 0:
        fails.append("plain: the marker is not in the captured RTPS payloads: the capture "
                     "would not show a leak")
    if secure["samples_received"] == 0:
        fails.append("secure: the authorised subscriber got no state: " + secure["sub_log"][:500])
    if secure["rtps"] == 0:
        fails.append("secure: no RTPS captured")
    if secure["marker_anywhere"] != 0:
        fails.append(f"secure: the marker is on the wire {secure['marker_anywhere']} times")
    for f in fails:
        print("FAIL:", f)
    return 1 if fails else 0


def grpc_run(a, scratch, tls):
    procs = Procs(scratch)
    marker = "spg-wire-" + secrets.token_hex(6)
    tls_yaml, ctl_tls = "", []
    if tls:
        pki = scratch / "pki"
        r = subprocess.run(["bash", a.make_test_certs, str(pki)], capture_output=True, timeout=120)
        if r.returncode != 0:
            print("FAIL: make-test-certs.sh:", r.stderr.decode(errors="replace"))
            return None
        tls_yaml = f"tls: {{cert: {pki}/server.crt, key: {pki}/server.key}}\n"
        ctl_tls = ["--ca", f"{pki}/ca.crt"]
    (scratch / "spgd.yaml").write_text(
        f"listen: 127.0.0.1:0\ngripper_id: {marker}\nstorage:\n  path: \":memory:\"\n"
        "driver:\n  kind: mock\ntelemetry:\n  enabled: false\n" + tls_yaml)
    cap = open_capture()
    try:
        spgd = procs.start([a.spgd, "--config", str(scratch / "spgd.yaml"), "--address-file",
                            str(scratch / "addr")], "spgd")
        address = wait_address(scratch / "addr", spgd)
        if not address:
            print("FAIL: spgd did not serve:", procs.text("spgd"))
            return None
        port = int(address.rsplit(":", 1)[1])
        ctl = procs.start([a.spgctl, "--address", address, "--timeout", "20"] + ctl_tls +
                          ["--json", "state"], "ctl")
        try:
            ctl.wait(60)
        except subprocess.TimeoutExpired:
            pass
        procs.stop(ctl)
        procs.stop(spgd, 60)
    finally:
        cap.stop()
        procs.stop_all()
    flows = [(s, d, p) for s, d, p in cap.tcp if port in (s, d)]
    return {"answered": marker in procs.text("ctl"), "ctl_log": procs.text("ctl"),
            "segments": len(flows), "bytes": sum(len(p) for _, _, p in flows),
            "marker": count(flows, marker.encode()),
            "marker_anywhere": count(cap.tcp + cap.udp, marker.encode())}


def test_grpc(a, scratch):
    plain = grpc_run(a, pathlib.Path(tempfile.mkdtemp(dir=scratch, prefix="plain-")), False)
    tls = grpc_run(a, pathlib.Path(tempfile.mkdtemp(dir=scratch, prefix="tls-")), True)
    if plain is None or tls is None:
        return 1
    for name, r in (("plaintext", plain), ("tls", tls)):
        print(f"{name}: {r['segments']} TCP segments with payload to/from spgd ({r['bytes']} "
              f"bytes), marker {r['marker']}x (anywhere {r['marker_anywhere']}x); GetState "
              f"answered with it: {r['answered']}")
    fails = []
    if not plain["answered"] or plain["marker"] == 0:
        fails.append("plaintext: the call or the capture failed: " + plain["ctl_log"][:500])
    if not tls["answered"]:
        fails.append("tls: GetState did not answer: " + tls["ctl_log"][:500])
    if tls["segments"] == 0:
        fails.append("tls: no TCP payload captured")
    if tls["marker_anywhere"] != 0:
        fails.append(f"tls: the marker is on the wire {tls['marker_anywhere']} times")
    for f in fails:
        print("FAIL:", f)
    return 1 if fails else 0


def main():
    p = argparse.ArgumentParser()
    p.add_argument("mode", choices=["dds", "grpc"])
    for opt in ("spgd", "telemetry", "spgctl", "make-dds-security", "make-test-certs",
                "dds-config", "scratch"):
        p.add_argument("--" + opt, required=True)
    a = p.parse_args()
    scratch = pathlib.Path(a.scratch)
    scratch.mkdir(parents=True, exist_ok=True)
    run = pathlib.Path(tempfile.mkdtemp(dir=scratch, prefix=a.mode + "-"))
    print("scratch", run)
    return test_dds(a, run) if a.mode == "dds" else test_grpc(a, run)


if __name__ == "__main__":
    sys.exit(main())
