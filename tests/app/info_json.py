#!/usr/bin/env python3
"""icedem info --json is JSON whatever the case name holds:
  info_json.py ICEDEM CASE
A name with a quote, a backslash, a tab and a non-ASCII letter must come back
from a JSON parser (Python's, not the writer's library) exactly as given, and
the counts must be those of the text output. The hand-written printf JSON
this replaced gave `"case": "a"b\\c"`, which no parser reads."""
import json
import re
import subprocess
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    icedem, case = sys.argv[1], sys.argv[2]
    name = 'ice "Bohai" \\ JZ9-3\tsüd'
    # --set reads a TOML value: a basic string with its own escapes.
    toml_name = '"' + name.replace("\\", "\\\\").replace('"', '\\"').replace("\t", "\\t") + '"'
    p = subprocess.run([icedem, "info", case, "--json", "--set", "case.name=" + toml_name],
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail("exit %d: %s" % (p.returncode, p.stderr.strip()))
    try:
        j = json.loads(p.stdout)
    except json.JSONDecodeError as e:
        fail("not JSON (%s):\n%s" % (e, p.stdout[:400]))
    if j["case"] != name:
        fail("case name %r, expected %r" % (j["case"], name))
    text = subprocess.run([icedem, "info", case], capture_output=True, text=True, check=True).stdout
    particles = int(re.search(r"^particles\s+(\d+)", text, re.M).group(1))
    bonds = int(re.search(r"^bonds\s+(\d+)", text, re.M).group(1))
    if (j["particles"], j["bonds"]) != (particles, bonds):
        fail("JSON counts %d particles, %d bonds; text %d, %d"
             % (j["particles"], j["bonds"], particles, bonds))
    if not (isinstance(j["steps"], int) and j["steps"] > 0 and 0 < j["dt"] < j["dt_critical"]):
        fail("steps %r, dt %r, dt_critical %r" % (j["steps"], j["dt"], j["dt_critical"]))
    if j["failure_model"] != "hybrid" or j["pile_fixed"] is not False:
        fail("failure_model %r, pile_fixed %r" % (j["failure_model"], j["pile_fixed"]))
    print("PASS: case %r, %d particles, %d bonds, %d steps" % (j["case"], particles, bonds,
                                                               j["steps"]))


if __name__ == "__main__":
    main()
