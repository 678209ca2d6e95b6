#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Prints every test a ctest run skipped, with its reason: the test's own SKIP line (the last
line of its output that says why), else how ctest decided to skip it. Reads the JUnit file
`ctest --output-junit FILE` wrote. Usage: skipped_tests.py FILE"""
import sys
import xml.etree.ElementTree as ET


def reason(case):
    out = [l.strip() for l in (case.findtext("system-out") or "").splitlines() if l.strip()]
    said = [l for l in out if l.upper().startswith(("SKIP", "SKIPPED"))]
    if said:
        return said[-1]
    if out:
        return out[-1]
    skipped = case.find("skipped")
    return skipped.get("message", "skipped") if skipped is not None else "not run"


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        suite = ET.parse(sys.argv[1]).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"skipped tests: cannot read {sys.argv[1]}: {e}")
        return 1
    cases = [c for c in suite.iter("testcase") if c.get("status") == "notrun"]
    if not cases:
        print("skipped tests: none")
        return 0
    print(f"skipped tests ({len(cases)}):")
    width = max(len(c.get("name", "")) for c in cases)
    for c in sorted(cases, key=lambda c: c.get("name", "")):
        print(f"  {c.get('name', ''):<{width}}  {reason(c)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
