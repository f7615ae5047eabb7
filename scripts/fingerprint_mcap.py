#!/usr/bin/env python3
"""Fingerprint of an MCAP log's payload: per topic, message count and SHA-256 over (log_time, data).

Usage: scripts/fingerprint_mcap.py FILE.mcap   -> one line per topic, sorted, then a total line.
Two logs with equal output carry bit-identical message payloads and timestamps.
"""
import hashlib, sys
from mcap.reader import make_reader

per = {}
with open(sys.argv[1], "rb") as f:
    r = make_reader(f)
    for schema, channel, msg in r.iter_messages(log_time_order=False):
        h = per.setdefault(channel.topic, [0, hashlib.sha256()])
        h[0] += 1
        h[1].update(msg.log_time.to_bytes(8, "little"))
        h[1].update(len(msg.data).to_bytes(8, "little"))
        h[1].update(msg.data)
tot = hashlib.sha256()
for topic in sorted(per):
    n, h = per[topic]
    d = h.hexdigest()
    tot.update(d.encode())
    print(f"{topic} {n} {d[:16]}")
print(f"TOTAL {tot.hexdigest()[:16]}")
