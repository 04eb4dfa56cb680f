#!/usr/bin/env python3
"""One range per field: a scenario field's range in the readers' table
(scenarios/config/src/field_ranges.cpp) must be the range its configuration's Validate()
enforces, where Validate() states one ("must be in [lo, hi]", "must be lo..hi").
An open bound "(0, ..." matches a table bound just above zero."""
import glob
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
# Where a source's Validate() fields sit in scenario files (a bare field name is relative).
CONTEXT = {
    "tracker/src/vo/": ["vo."],
    "tracker/src/target/rbf_tracker.cpp": ["rbf."],
    "tracker/src/target/visual_target_tracker.cpp": ["trackers[]."],
    "tracker/src/model_tracker.cpp": ["tracker."],
    "sim/src/rover_world.cpp": ["world."],
    "models/src/terrain.cpp": ["world.", "surfaces[].", "terrains[]."],
    "sim/src/sensor.cpp": ["camera.", "navcam."],
}
NUM = r"([-0-9.e+]+)"


def table(root):
    text = open(os.path.join(root, "scenarios/config/src/field_ranges.cpp")).read()
    return {m[0]: (float(m[1]), float(m[2]))
            for m in re.findall(r'\{"([^"]+)", \{([-0-9.e+]+), ([-0-9.e+]+), "[^"]*"\}\}', text)}


def stated(text):
    """(field, lo, hi, lo_open) of each FieldError that states a range."""
    pat = r'FieldError\("([a-z_.\[\]]+)",\s*(?:fmt::format\()?\s*"must be (?:in )?'
    for m in re.finditer(pat + r'([\[(])' + NUM + r", " + NUM + r"[\])]", text):
        yield m[1], float(m[3]), float(m[4]), m[2] == "("
    for m in re.finditer(pat + NUM + r"\.\." + NUM, text):
        yield m[1], float(m[2]), float(m[3]), False


def main():
    ranges = table(ROOT)
    bad = []
    for path in sorted(glob.glob(os.path.join(ROOT, "**/*.cpp"), recursive=True)):
        rel = os.path.relpath(path, ROOT)
        if rel.startswith(("build", "test")):
            continue
        prefixes = next((p for k, p in CONTEXT.items() if rel.startswith(k)), [""])
        for field, lo, hi, lo_open in stated(open(path).read()):
            for prefix in prefixes:
                key = prefix + field if "." not in field or prefix == "" else field
                if key not in ranges:
                    continue
                a, b = ranges[key]
                same_lo = a == lo or (lo_open and lo == 0.0 and 0.0 < a <= 0.01)
                if not (same_lo and b == hi):
                    bad.append(f"{rel}: {field} is [{lo}, {hi}] there, [{a}, {b}] as {key} in field_ranges.cpp")
    for b in bad:
        print(b)
    if bad:
        print(f"{len(bad)} fields with two ranges")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
