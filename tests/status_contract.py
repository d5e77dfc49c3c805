# SPDX-License-Identifier: BSD-3-Clause
"""The status contract is written once: the block "Statuses by function" of
include/epipolar.h. Check that every function's @return lists exactly the
statuses of its entry there, that every function returning epi_status has an
entry, and that every entry names a declared function.

    python3 status_contract.py include/epipolar.h
"""
from __future__ import annotations

import re
import sys
from typing import Dict, List, Set

_DECL = re.compile(r"/\*\*((?:(?!\*/).)*)\*/\s*EPI_API\s+([^;(]*?)\b(epi_[a-z0-9_]+)\s*\(", re.S)


def status_names(header: str) -> Set[str]:
    body = re.search(r"enum\s+epi_status_code\s*\{(.*?)\}", header, re.S)
    if body is None:
        raise SystemExit("no enum epi_status_code")
    return set(re.findall(r"\b(EPI_(?:OK|[EW]_[A-Z0-9_]+))\s*=", body.group(1)))


def block(header: str, names: Set[str]) -> Dict[str, Set[str]]:
    """{function: statuses} of the block."""
    m = re.search(r"Statuses by function(.*?)\* -{20,}", header, re.S)
    if m is None:
        raise SystemExit("no block 'Statuses by function' in the header")
    lines = [ln.strip()[1:].strip() if ln.strip().startswith("*") else ln.strip() for ln in m.group(1).split("\n")]
    entries: List[str] = []
    cur = ""
    for ln in lines:
        has_dots = re.search(r"\.{2,}", cur) is not None
        starts = ln.startswith("epi_") or (ln.startswith("_") and cur and not has_dots)
        if ln.startswith("epi_") and cur and has_dots:
            entries.append(cur)
            cur = ""
        if cur or starts:
            cur += " " + ln
    if cur:
        entries.append(cur)
    out: Dict[str, Set[str]] = {}
    for e in entries:
        if not re.search(r"\.{2,}", e):
            raise SystemExit("block entry without '....': %r" % e)
        left, right = re.split(r"\.{2,}", e, maxsplit=1)
        right = re.sub(r"\([^)]*\)", "", right)
        statuses = set()
        for w in re.findall(r"[A-Z][A-Z0-9_]*", right):
            full = "EPI_OK" if w == "OK" else ("EPI_" + w if w.startswith("W_") else "EPI_E_" + w)
            if full not in names:
                raise SystemExit("block: %s is not a status (entry %r)" % (w, left.strip()))
            statuses.add(full)
        prefix = ""
        for f in (x.strip() for x in left.split(",")):
            if not f:
                continue
            if f.startswith("epi_"):
                prefix = "_".join(f.split("_")[:2])
            elif f.startswith("_"):
                f = prefix + f
            else:
                raise SystemExit("block: cannot read function %r" % f)
            out[f] = statuses
    return out


def documented(header: str, names: Set[str]) -> Dict[str, Set[str]]:
    """{function returning epi_status: the statuses its @return lists}."""
    refs: Dict[str, str] = {}
    out: Dict[str, Set[str]] = {}
    for m in _DECL.finditer(header):
        comment, ret, fname = m.group(1), m.group(2).strip(), m.group(3)
        if ret != "epi_status":
            continue
        r = comment.find("@return")
        if r < 0:
            raise SystemExit("%s: no @return" % fname)
        text = comment[r:]
        ref = re.match(r"@return\s+as\s+(epi_[a-z0-9_]+)", text)
        if ref:
            refs[fname] = ref.group(1)
            continue
        out[fname] = {s for s in re.findall(r"\bEPI_[A-Z0-9_]+\b", text) if s in names}
    for f, target in refs.items():
        if target not in out:
            raise SystemExit("%s: @return refers to %s, which lists no statuses" % (f, target))
        out[f] = out[target]
    return out


def main(argv: List[str]) -> int:
    header = open(argv[1]).read()
    names = status_names(header)
    table = block(header, names)
    docs = documented(header, names)
    problems = []
    for f in sorted(set(table) - set(docs)):
        problems.append("%s: in the block, but not a function of the header returning epi_status" % f)
    for f in sorted(docs):
        if f not in table:
            problems.append("%s: returns epi_status but has no entry in 'Statuses by function'" % f)
            continue
        short = lambda s: ", ".join(x.replace("EPI_E_", "").replace("EPI_", "") for x in sorted(s))
        if docs[f] != table[f]:
            missing, extra = table[f] - docs[f], docs[f] - table[f]
            problems.append("%s: @return %s%s" % (f, "lacks " + short(missing) if missing else "",
                                                   ("; lists " + short(extra) + " the block has not") if extra else ""))
    for p in problems:
        print(p)
    print("%d functions, %d entries, %d problems" % (len(docs), len(table), len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
