# SPDX-License-Identifier: BSD-3-Clause
"""The header's comments on the parameter enums may say "default X"; X must
be the default the library reports (docs/parameters.md, which the ctest
cli_params_doc keeps equal to `epipolar params --markdown`).

    python3 param_header_defaults.py include/epipolar.h docs/parameters.md
"""
from __future__ import annotations

import re
import sys
from typing import Dict


def table(md: str) -> Dict[str, Dict[str, str]]:
    """{handle: {name: default}} from the markdown tables."""
    out: Dict[str, Dict[str, str]] = {}
    handle = ""
    for line in md.splitlines():
        m = re.match(r"^## (epi_[a-z]+)", line)
        if m:
            handle = m.group(1)
            out[handle] = {}
        m = re.match(r"^\| `([a-z0-9_]+)` \| [a-z]+ \| `([^`]*)` \|", line)
        if m and handle:
            out[handle][m.group(1)] = m.group(2)
    return out


def same(said: str, default: str) -> bool:
    if said.lower() == default.lower():
        return True
    try:
        return float(said) == float(default)
    except ValueError:
        return False


def main(argv) -> int:
    header, md = open(argv[1]).read(), open(argv[2]).read()
    defaults = table(md)
    problems, checked = [], 0
    for handle, prefix in ((h, h.upper() + "_") for h in defaults):
        body = re.search(r"typedef enum %s_param\s*\{(.*?)\}" % handle, header, re.S)
        if body is None:
            problems.append("no enum %s_param" % handle)
            continue
        # each item with the comment text up to the next item
        items = re.split(r"\b(%s[A-Z0-9_]+)\s*=\s*\d+" % prefix, body.group(1))
        for key, text in zip(items[1::2], items[2::2]):
            name = key[len(prefix):].lower()
            m = re.search(r"\bdefault\s+([A-Za-z0-9_.+\-]*[A-Za-z0-9])", text)
            if not m:
                continue
            checked += 1
            want = defaults.get(handle, {}).get(name)
            if want is None:
                problems.append("%s: not in docs/parameters.md" % key)
            elif not same(m.group(1), want):
                problems.append("%s: the header says default %s, the library %s" % (key, m.group(1), want))
    for p in problems:
        print(p)
    print("%d defaults in the header's comments checked, %d problems" % (checked, len(problems)))
    return 1 if problems or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
