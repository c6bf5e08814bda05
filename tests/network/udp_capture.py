#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""A packet capture of the ACS bus on one interface of the test bed (tests/network/, secure_link).

Run inside a namespace (ip netns exec NS udp_capture.py ...): an AF_PACKET raw socket on the
interface takes every frame in both directions, keeps the IPv4/UDP ones and classifies each
datagram by its RTPS content (DDSI-RTPS 2.x header "RTPS", then submessages):

  srtps         the whole RTPS message protected (DDS Security: first submessage SRTPS_PREFIX)
  spdp          plain participant announcement (DATA from the SPDP writer 0x000100c2; never
                protected by DDS Security)
  handshake     plain authentication handshake (DATA from the stateless message writer
                0x000201c3: certificates and the signed permissions documents travel in clear)
  sec_submessage  submessages protected one by one (SEC_PREFIX), the rest of the message
                plain: the key exchange (volatile secure writer), before SRTPS keys are known
  sedp          plain endpoint discovery (DATA from the SEDP writers, topic and type names)
  user_data     plain DATA or DATA_FRAG from an application writer (sample payloads)
  other_rtps    other plain RTPS (HEARTBEAT, ACKNACK, GAP, ...)
  not_rtps      UDP that is not RTPS

For each text given with --needle it counts the datagrams whose UDP payload contains it, by
class, counts the senders' GUID prefixes (first 6 bytes) by source address, and describes a few datagrams of each plain class (and those with a needle) in the summary
(`examples`: submessages, writer entity ids, the first printable strings). Stops on SIGTERM/SIGINT or after --max-s; writes a JSON summary (--out) and the first
--pcap-max frames as a pcap file (--pcap, Ethernet link type) for inspection, e.g. with
wireshark elsewhere. --ready-file is created once the socket is bound (start the programs
after it exists). Standard library only; needs CAP_NET_RAW (root in the bed).
"""
import argparse
import json
import os
import re
import select
import signal
import socket
import struct
import sys
import time

ETH_P_ALL = 0x0003
SOL_PACKET = 263
PACKET_STATISTICS = 6
PACKET_OUTGOING = 4

SPDP_WRITER = 0x000100C2
STATELESS_WRITER = 0x000201C3
SEDP_WRITERS = {0x000003C2, 0x000004C2, 0xFF0003C2, 0xFF0004C2, 0x000002C2, 0xFF0002C2}
DATA, DATA_FRAG, SEC_PREFIX, SRTPS_PREFIX = 0x15, 0x16, 0x31, 0x33

stop = False


def on_signal(*_):
    global stop
    stop = True


def classify(p):
    """Class of one UDP payload (see the module doc)."""
    if len(p) < 20 or p[:4] != b"RTPS":
        return "not_rtps"
    off = 20
    first = True
    kinds = set()
    while off + 4 <= len(p):
        sid, flags = p[off], p[off + 1]
        le = flags & 1
        n = struct.unpack_from("<H" if le else ">H", p, off + 2)[0]
        if first and sid == SRTPS_PREFIX:
            return "srtps"
        first = False
        body = off + 4
        if sid == SEC_PREFIX:
            kinds.add("sec_submessage")
        elif sid in (DATA, DATA_FRAG) and body + 12 <= len(p):
            writer = struct.unpack_from(">I", p, body + 8)[0]
            if writer == SPDP_WRITER:
                kinds.add("spdp")
            elif writer == STATELESS_WRITER:
                kinds.add("handshake")
            elif writer in SEDP_WRITERS:
                kinds.add("sedp")
            elif (writer & 0xC0) == 0:  # entityKind: not built-in (0xc0), not vendor (0x40)
                kinds.add("user_data")
            else:
                kinds.add("other_rtps")
        if n == 0:
            break
        off = body + n
    for k in ("user_data", "sedp", "handshake", "spdp", "sec_submessage", "other_rtps"):
        if k in kinds:
            return k
    return "other_rtps"


def describe(p):
    """The submessages of one RTPS payload (id, and the writer of DATA/DATA_FRAG) and its first
    printable strings: the examples in the summary."""
    subs, off = [], 20
    while off + 4 <= len(p):
        sid, flags = p[off], p[off + 1]
        n = struct.unpack_from("<H" if flags & 1 else ">H", p, off + 2)[0]
        item = f"{sid:#04x}"
        if sid in (DATA, DATA_FRAG) and off + 16 <= len(p):
            item += f" writer {struct.unpack_from('>I', p, off + 12)[0]:08x}"
        subs.append(item)
        if n == 0 or len(subs) >= 12:
            break
        off += 4 + n
    text = [m.decode()[:48] for m in re.findall(rb"[ -~]{8,}", p)[:4]]
    return {"bytes": len(p), "submessages": subs, "text": text}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--iface", required=True)
    ap.add_argument("--out", required=True, help="JSON summary")
    ap.add_argument("--needle", action="append", default=[])
    ap.add_argument("--pcap", default="")
    ap.add_argument("--pcap-max", type=int, default=2000)
    ap.add_argument("--max-s", type=float, default=600.0)
    ap.add_argument("--examples", type=int, default=5, help="datagrams described per class")
    ap.add_argument("--ready-file", default="")
    a = ap.parse_args()
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)

    s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
    s.bind((a.iface, 0))
    s.setblocking(False)
    if a.ready_file:
        open(a.ready_file, "w").close()
    needles = [n.encode() for n in a.needle]
    classes = {}
    by_dir = {"in": 0, "out": 0}
    hits = {n: {} for n in a.needle}
    frames = udp = fragments = 0
    pending = {}
    examples = {}
    prefixes = {}
    pcap = open(a.pcap, "wb") if a.pcap else None
    if pcap:
        pcap.write(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 1))
    written = 0
    t_end = time.monotonic() + a.max_s
    t0 = time.time()
    while not stop and time.monotonic() < t_end:
        try:
            r, _, _ = select.select([s], [], [], 0.2)
        except InterruptedError:
            continue
        if not r:
            continue
        while True:
            try:
                frame, addr = s.recvfrom(65535)
            except (BlockingIOError, InterruptedError):
                break
            frames += 1
            if pcap and written < a.pcap_max:
                ts = time.time()
                pcap.write(struct.pack("<IIII", int(ts), int((ts % 1) * 1e6), len(frame), len(frame)))
                pcap.write(frame)
                written += 1
            # Ethernet II, IPv4 (no VLAN on the veth), UDP
            if len(frame) < 34 or frame[12:14] != b"\x08\x00" or frame[23] != 17:
                continue
            ihl = (frame[14] & 0x0F) * 4
            total_len, ip_id, frag_word = struct.unpack_from(">HHH", frame, 16)
            piece = frame[14 + ihl:14 + total_len]
            mf, frag_off = frag_word & 0x2000, (frag_word & 0x1FFF) * 8
            if mf or frag_off:
                # An IP fragment (a datagram over the MTU: the handshake's certificates and
                # permissions, large SEDP messages): reassembled before it is classified.
                fragments += 1
                key = (frame[26:30], frame[30:34], ip_id)
                e = pending.setdefault(key, {"pieces": {}, "total": None})
                e["pieces"][frag_off] = piece
                if not mf:
                    e["total"] = frag_off + len(piece)
                if e["total"] is None or sum(len(x) for x in e["pieces"].values()) < e["total"]:
                    if len(pending) > 1000:  # fragments whose rest never came
                        pending.pop(next(iter(pending)))
                    continue
                datagram = b"".join(e["pieces"][o] for o in sorted(e["pieces"]))
                del pending[key]
            else:
                datagram = piece
            if len(datagram) < 8:
                continue
            payload = datagram[8:]
            udp += 1
            by_dir["out" if addr[2] == PACKET_OUTGOING else "in"] += 1
            c = classify(payload)
            classes[c] = classes.get(c, 0) + 1
            if c != "not_rtps":
                # The sender's participant: the first 6 bytes of the RTPS header's GUID prefix
                # (with DDS Security derived from its certificate's subject), by source address.
                src = socket.inet_ntoa(frame[26:30])
                pf = prefixes.setdefault(src, {})
                k = payload[8:14].hex()
                if k in pf or len(pf) < 32:
                    pf[k] = pf.get(k, 0) + 1
            hit = False
            for n, nb in zip(a.needle, needles):
                if nb in payload:
                    hits[n][c] = hits[n].get(c, 0) + 1
                    hit = True
            ex = examples.setdefault(c, [])
            if len(ex) < a.examples and c not in ("srtps", "user_data") or hit and len(ex) < 2 * a.examples:
                d = describe(payload)
                d["direction"] = "out" if addr[2] == PACKET_OUTGOING else "in"
                d["needles"] = [n for n, nb in zip(a.needle, needles) if nb in payload]
                ex.append(d)
    st = s.getsockopt(SOL_PACKET, PACKET_STATISTICS, 8)
    _, kernel_drops = struct.unpack("II", st)
    s.close()
    if pcap:
        pcap.close()
    res = {"iface": a.iface, "seconds": round(time.time() - t0, 3), "frames": frames, "udp": udp,
           "ip_fragments": fragments, "fragments_unassembled": len(pending),
           "kernel_drops": kernel_drops, "directions": by_dir, "classes": classes, "prefixes": prefixes,
           "needles": {n: {"total": sum(h.values()), "by_class": h} for n, h in hits.items()},
           "pcap_frames": written, "examples": examples}
    with open(a.out, "w") as f:
        json.dump(res, f, indent=2)
    print(f"udp_capture {a.iface}: {udp} UDP datagrams ({kernel_drops} dropped by the kernel), "
          f"classes {classes}, needles " +
          ", ".join(f"{n!r} {res['needles'][n]['total']}" for n in a.needle), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
