#!/usr/bin/env python3
"""Checks every `#include "..."` of a source tree against the include rules of
docs/architecture.md ("Which folder may include which", the ```include-rules block).

usage: include_rules.py RULES_MD ROOT
Exit 0 when every include is allowed; 1 with one line per forbidden include (file, line,
the include, the rule) or per source outside every folder of the table; 2 on bad input.
"""
import os
import re
import sys

SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".cc", ".c")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SKIP_DIRS = {".git", "build"}


def read_rules(path):
    """{folder: set of folders it may include}, from the ```include-rules block."""
    text = open(path).read()
    m = re.search(r"```include-rules\n(.*?)```", text, re.S)
    if m is None:
        raise ValueError(f"{path}: no ```include-rules block")
    rules = {}
    for n, line in enumerate(m.group(1).splitlines(), start=1):
        words = line.split()
        if not words:
            continue
        folder, allowed = words[0], words[1:]
        if folder in rules:
            raise ValueError(f"{path}: include-rules line {n}: {folder} given twice")
        rules[folder] = set() if allowed == ["-"] else set(allowed)
    return rules


def unit_of(path, units):
    """The longest folder of the table that holds `path` (a path relative to the root)."""
    best = None
    for u in units:
        if path == u or path.startswith(u + "/"):
            if best is None or len(u) > len(best):
                best = u
    return best


def allowed(source_unit, target_unit, rules):
    """A folder of the rule allows exactly that folder; "X/*" allows X and every folder under it."""
    if target_unit == source_unit:
        return True
    for a in rules[source_unit]:
        if a.endswith("/*"):
            if target_unit == a[:-2] or target_unit.startswith(a[:-1]):
                return True
        elif target_unit == a:
            return True
    return False


def check(rules_path, root):
    rules = read_rules(rules_path)
    units = list(rules)
    problems = []
    checked = 0
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_DIRS and not d.startswith("build"))
        for name in sorted(filenames):
            if not name.endswith(SOURCE_SUFFIXES):
                continue
            rel = os.path.relpath(os.path.join(dirpath, name), root)
            top = rel.split("/")[0]
            if top not in ("firmware", "hal", "sim", "host", "tests"):
                continue
            source_unit = unit_of(rel, units)
            if source_unit is None:
                problems.append(f"{rel}: in no folder of the include rules (add a line for its folder)")
                continue
            with open(os.path.join(root, rel), errors="replace") as f:
                for n, line in enumerate(f, start=1):
                    m = INCLUDE.match(line)
                    if m is None:
                        continue
                    inc = m.group(1)
                    if inc.split("/")[0] not in ("firmware", "hal", "sim", "host", "tests"):
                        continue  # a file next to the source, or a generated header
                    checked += 1
                    target_unit = unit_of(inc, units)
                    if target_unit is None:
                        problems.append(f"{rel}:{n}: includes \"{inc}\", in no folder of the include rules")
                    elif not allowed(source_unit, target_unit, rules):
                        may = " ".join(sorted(rules[source_unit])) or "nothing else"
                        problems.append(f"{rel}:{n}: includes \"{inc}\" ({target_unit}); {source_unit} may include {may}")
    return checked, problems


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        checked, problems = check(sys.argv[1], sys.argv[2])
    except (OSError, ValueError) as e:
        print(f"include_rules.py: {e}", file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    print(f"include_rules.py: {checked} includes checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
