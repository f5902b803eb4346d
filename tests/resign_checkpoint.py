#!/usr/bin/env python3
"""Rewrites a checkpoint's checksum line to match its bytes, as a careful
hand edit would, so that tests can check what the checkpoint's invariants
refuse on their own. usage: resign_checkpoint.py FILE"""
import sys

path = sys.argv[1]
data = open(path, "rb").read()
at = data.rindex(b"\nchecksum ") + 1
h = 0xcbf29ce484222325
for byte in data[:at]:
    h = ((h ^ byte) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
open(path, "wb").write(data[:at] + b"checksum %016x\nend\n" % h)
