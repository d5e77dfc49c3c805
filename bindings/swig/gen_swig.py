# SPDX-License-Identifier: BSD-3-Clause
"""Generate the repeated part of the SWIG interface from include/epipolar.h,
so that a new C function, enum or constant reaches every SWIG language
without hand-written glue (STYLE.md section 11).

    python3 gen_swig.py --cc CC --include DIR --output epipolar_gen.i
                        [--java-dir DIR --java-package org.epipolar] [--clean-dir DIR]

The header is read as the C compiler reads it, not line by line: one
preprocessor pass ``cc -E -P -C -DEPI_CDEF`` (declarations with their
comments, which become javadoc), and the integer macros from
bindings/python/gen_cdef.py (the same reader as the Python binding's cdef).
The declarations are then tokenised, so any layout of the header (one
enumerator per line or several, wrapped prototypes, clang-format's styles)
gives the same interface.

--java-dir: also write one Java enum per C enum there (SWIG cannot: see
below), items without the prefix common to their enum, the header's comments
as javadoc. --clean-dir: delete the *.java files SWIG wrote there last time,
so that no class of an older interface survives.

The .i output is a list of macro calls; each language's .i file defines
what they mean (Java: camelCase names):

  %epi_enum(c_name, CamelName)               an enum type (epi_fmat_method -> FmatMethod)
  %epi_enum_item(C_NAME, SHORT)              an enum item without the prefix common to its enum
  %epi_constant(C_NAME, SHORT)               an integer #define EPI_X
  %epi_function(c_name, camelName, snake)    a free function epi_x (snake = name without epi_)
  %epi_handle(h, Camel, h_create, h_free, h_last_message, epi_swig_<h>_status)
                                             an opaque handle "typedef struct h h"
  %epi_method(h, verb, camelVerb, c_name)    epi_<h>_<verb>(h *self, ...) becomes a method

followed by one %extend block per handle that declares each method WITHOUT
a body: in C, SWIG binds method <verb> of struct epi_<h> to our own
function epi_<h>_<verb>(self, ...), so the naming scheme is the glue.
Methods returning epi_status return epi_swig_<h>_status instead, a typedef
whose typemap reads the handle's own message (epi_<h>_last_message).

Conventions this relies on (all stated in the header): handles are
"typedef struct epi_<h> epi_<h>;" with epi_<h>_create(void) and
epi_<h>_free(epi_<h> *); a method takes the handle as its first argument;
every enumerator has an explicit integer value.
"""
from __future__ import annotations

import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from gen_cdef import read_header  # noqa: E402  (the integer macros, as the Python binding reads them)

_TOKEN = re.compile(
    r"(?P<comment>/\*.*?\*/|//[^\n]*)"
    r"|(?P<ident>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<number>[0-9][0-9A-Za-z_.]*)"
    r"|(?P<string>\"(?:[^\"\\]|\\.)*\"|'(?:[^'\\]|\\.)*')"
    r"|(?P<space>\s+)"
    r"|(?P<punct>.)",
    re.S,
)


@dataclass
class Token:
    kind: str
    text: str
    line: int


@dataclass
class Enum:
    name: str
    items: List[Tuple[str, int]] = field(default_factory=list)
    docs: Dict[str, str] = field(default_factory=dict)


def tokenize(text: str) -> List[Token]:
    out: List[Token] = []
    line = 1
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup or "punct"
        if kind != "space":
            out.append(Token(kind, m.group(), line))
        line += m.group().count("\n")
    return out


def preprocess(cc: Sequence[str], include: str) -> str:
    """The header's declarations with their comments (cc -E -P -C -DEPI_CDEF)."""
    with tempfile.TemporaryDirectory() as tmp:
        stub = os.path.join(tmp, "swig_stub.c")
        with open(stub, "w") as f:
            f.write("#include <epipolar.h>\n")
        cmd = list(cc) + ["-E", "-P", "-C", "-DEPI_CDEF", "-std=c99", "-I", include, stub]
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            raise SystemExit("gen_swig: %s failed:\n%s" % (" ".join(cmd), proc.stderr.strip()))
        return proc.stdout


def comment_text(c: str) -> str:
    """The words of a comment: delimiters and leading '*' of continuation lines removed."""
    if c.startswith("//"):
        body = c[2:]
    else:
        body = c[3:-2] if c.startswith("/**") else c[2:-2]
    lines = []
    for ln in body.split("\n"):
        ln = ln.strip()
        if ln.startswith("*"):
            ln = ln.lstrip("*").strip()
        lines.append(ln)
    return " ".join(x for x in lines if x)


def parse_enum(toks: List[Token], i: int, name: str) -> Tuple[Enum, int]:
    """Items of the enum whose '{' is toks[i]; returns the enum and the index after '}'.
    A "/** */" comment documents the next item, a "/* */" comment starting on
    the line where an item ends documents that item; other comments are dropped."""
    e = Enum(name)
    i += 1
    pending = ""
    last: Optional[str] = None  # the item whose line a trailing comment may start on
    last_line = -1
    while toks[i].text != "}":
        t = toks[i]
        if t.kind == "comment":
            if t.text.startswith("/**"):
                pending = comment_text(t.text)
            elif last is not None and t.line == last_line:
                e.docs[last] = (e.docs.get(last, "") + " " + comment_text(t.text)).strip()
            i += 1
            continue
        if t.kind != "ident":
            if t.text == ",":
                last_line = t.line
            i += 1
            continue
        item = t.text
        j = i + 1
        while toks[j].kind == "comment":
            j += 1
        if toks[j].text != "=":
            raise SystemExit("gen_swig: enum %s: item %s needs an explicit integer value" % (name, item))
        j += 1
        while toks[j].kind == "comment":
            j += 1
        sign = 1
        if toks[j].text == "-":
            sign = -1
            j += 1
        if toks[j].kind != "number":
            raise SystemExit("gen_swig: enum %s: item %s needs an explicit integer value" % (name, item))
        value = sign * int(toks[j].text.rstrip("uUlL"), 0)
        e.items.append((item, value))
        if pending:
            e.docs[item] = pending
            pending = ""
        last, last_line = item, toks[j].line
        i = j + 1
    return e, i + 1


def normalise(tokens: List[Token]) -> str:
    """Declaration tokens (comments dropped) as one line: single spaces, none
    inside parentheses or before commas (the form the %extend block uses)."""
    text = " ".join(t.text for t in tokens if t.kind != "comment")
    text = re.sub(r"\s*\(\s*", "(", text)
    text = re.sub(r"\s*\)", ")", text)
    text = re.sub(r"\s*,", ",", text)
    text = re.sub(r"\s*\[\s*", "[", text)
    text = re.sub(r"\s*\]", "]", text)
    text = re.sub(r"\*\s+(?=[A-Za-z_*])", "*", text)  # "double * x" -> "double *x"
    text = re.sub(r"(?<=[A-Za-z0-9_])\s*\*", " *", text)
    return text.strip()


def parse(text: str) -> Tuple[List[Enum], List[str], List[str]]:
    """(enums, handles, function declarations) of the preprocessed header."""
    toks = tokenize(text)
    enums: List[Enum] = []
    handles: List[str] = []
    decls: List[str] = []
    cur: List[Token] = []
    depth = 0
    i = 0
    while i < len(toks):
        t = toks[i]
        if t.text == "enum" and i + 2 < len(toks):
            j = i + 1
            while toks[j].kind == "comment":
                j += 1
            if toks[j].kind == "ident" and toks[j + 1].text == "{" and toks[j].text.startswith("epi_"):
                e, i = parse_enum(toks, j + 1, toks[j].text)
                enums.append(e)
                cur.append(Token("ident", "enum_body", t.line))
                continue
        if t.text == "{":
            depth += 1
        elif t.text == "}":
            depth -= 1
        elif t.text == ";" and depth == 0:
            decl = [x for x in cur if x.kind != "comment"]
            words = [x.text for x in decl]
            if words[:1] == ["typedef"]:
                if len(words) == 4 and words[1] == "struct" and words[2] == words[3] and words[2].startswith("epi_"):
                    handles.append(words[2])
            elif "(" in words and "enum_body" not in words:
                decls.append(normalise(decl))
            cur = []
            i += 1
            continue
        if not (t.text == "extern" and i + 1 < len(toks) and toks[i + 1].kind == "string"):
            cur.append(t)
        i += 1
    return enums, handles, decls


def camel(name: str, first_upper: bool) -> str:
    parts = [p for p in name.split("_") if p]
    out = []
    for k, p in enumerate(parts):
        out.append(p if (k == 0 and not first_upper) else p[:1].upper() + p[1:])
    return "".join(out)


def item_prefix(items: List[str]) -> str:
    """The prefix common to every item, cut back to a whole word."""
    prefix = items[0]
    for it in items:
        while not it.startswith(prefix):
            prefix = prefix[:-1]
    if not prefix.endswith("_"):
        prefix = re.sub(r"[^_]+$", "", prefix)
    return prefix


def javadoc(text: str) -> str:
    text = text.strip()
    for a, b in (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ("@", "&#64;"), ("\\", "&#92;"), ("*/", "*&#47;")):
        text = text.replace(a, b)
    return text


_JAVA_TAIL = """
  private final int value;

  %(cls)s(int value) {
    this.value = value;
  }

  /** @return the C value of this constant. */
  public int value() {
    return value;
  }

  /**
   * @param value a C value
   * @return the constant with that value
   * @throws IllegalArgumentException if there is none
   */
  public static %(cls)s of(int value) {
    for (%(cls)s c : values()) {
      if (c.value == value) {
        return c;
      }
    }
    throw new IllegalArgumentException("no %(ename)s value " + value);
  }
}
"""


def generate(enums: List[Enum], handles: List[str], decls: List[str], constants: List[str],
             java_dir: Optional[str], java_package: str) -> str:
    gen = ["/* Generated from include/epipolar.h by bindings/swig/gen_swig.py: do not edit. */", "", "/* enums */"]
    shorts: Dict[str, Dict[str, str]] = {}
    for e in enums:
        cls = camel(e.name[len("epi_"):], True)
        gen.append("%%epi_enum(%s, %s)" % (e.name, cls))
        prefix = item_prefix([it for it, _ in e.items])
        shorts[e.name] = {}
        for it, _ in e.items:
            short = it[len(prefix):]
            if not re.match(r"^[A-Z][A-Z0-9_]*$", short):
                short = it
            shorts[e.name][it] = short
            gen.append("%%epi_enum_item(%s, %s)" % (it, short))
        # Java enums: SWIG keeps C scoping for C enum items even after a
        # %rename, so FmatMethod.LS and FmatInit.LS would clash (swig/swig#2971)
        if java_dir:
            j = ["// Generated from include/epipolar.h by bindings/swig/gen_swig.py: do not edit.",
                 "package %s;" % java_package, "",
                 "/** The C enum {@code %s} of epipolar.h. */" % e.name, "public enum %s {" % cls]
            for k, (it, value) in enumerate(e.items):
                d = javadoc(e.docs.get(it, ""))
                d = "%s: %s" % (it, d) if d else it
                sep = ";" if k + 1 == len(e.items) else ","
                j.append("  /** %s */" % d)
                j.append("  %s(%d)%s" % (shorts[e.name][it], value, sep))
            text = "\n".join(j) + "\n" + _JAVA_TAIL % {"cls": cls, "ename": e.name}
            with open(os.path.join(java_dir, cls + ".java"), "w") as f:
                f.write(text)
    gen.append("")
    gen.append("/* constants */")
    for c in constants:
        gen.append("%%epi_constant(%s, %s)" % (c, c[len("EPI_"):]))

    free: List[str] = []
    methods: Dict[str, List[str]] = {h: [] for h in handles}
    gen_methods: Dict[str, List[str]] = {h: [] for h in handles}
    has: Dict[str, set] = {h: set() for h in handles}
    for d in decls:
        m = re.match(r"^(.*[ *])(epi_[a-z0-9_]+)\((.*)\)$", d)
        if not m:
            raise SystemExit("gen_swig: cannot parse declaration '%s'" % d)
        ret, fname, args = m.group(1).strip(), m.group(2), m.group(3)
        owner = ""
        for h in handles:
            if fname.startswith(h + "_"):
                owner = h
                verb = fname[len(h) + 1:]
        if not owner:
            snake = fname[len("epi_"):]
            free.append("%%epi_function(%s, %s, %s)" % (fname, camel(snake, False), snake))
            continue
        if "(*" in args:
            # function-pointer arguments (caller-supplied allocators) are for C
            # callers only; epipolar.i ignores the C function
            continue
        if verb in ("create", "free", "last_message"):
            has[owner].add(verb)
            if verb != "last_message":
                continue
        oshort = owner[len("epi_"):]
        if ret == "epi_status":
            ret = "epi_swig_%s_status" % oshort  # its typemap reads the handle's message
        am = re.match(r"^(const )?%s \*[a-z0-9_]+(, ?(.*))?$" % owner, args)
        if am:
            rest = am.group(3) or "void"
            methods[owner].append("  %s %s(%s);" % (ret, verb, rest))
        else:  # no handle argument: a static method of the class (epi_fmat_param_bounds)
            if ret == "epi_swig_%s_status" % oshort:
                ret = "epi_status"
            methods[owner].append("  static %s %s(%s);" % (ret, verb, args))
        gen_methods[owner].append("%%epi_method(%s, %s, %s, %s)" % (owner, verb, camel(verb, False), fname))

    gen.append("")
    gen.append("/* free functions */")
    gen.extend(free)
    for h in handles:
        missing = {"create", "free", "last_message"} - has[h]
        if missing:
            raise SystemExit("gen_swig: handle %s needs %s" % (h, ", ".join("%s_%s" % (h, v) for v in sorted(missing))))
        hshort = h[len("epi_"):]
        gen.append("")
        gen.append("/* handle %s */" % h)
        gen.append("%%epi_handle(%s, %s, %s_create, %s_free, %s_last_message, epi_swig_%s_status)"
                   % (h, camel(hshort, True), h, h, h, hshort))
        gen.extend(gen_methods[h])
        gen.append("%%extend %s {" % h)
        gen.extend(methods[h])
        gen.append("}")
    return "\n".join(gen) + "\n"


def main(argv: Sequence[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cc", required=True, help="the C compiler (its preprocessor reads the header)")
    ap.add_argument("--include", required=True, help="the directory holding epipolar.h")
    ap.add_argument("--output", required=True)
    ap.add_argument("--java-dir")
    ap.add_argument("--java-package", default="org.epipolar")
    ap.add_argument("--clean-dir")
    a = ap.parse_args(argv)
    cc = a.cc.split()
    if a.clean_dir:  # SWIG's Java output of the previous run
        for old in glob.glob(os.path.join(a.clean_dir, "*.java")):
            os.remove(old)
    enums, handles, decls = parse(preprocess(cc, a.include))
    info = read_header(["-I", a.include], cc=cc)
    constants = [name for name in info.int_macros]
    if not enums or not handles or not decls:
        raise SystemExit("gen_swig: read no enums, handles or functions from %s" % a.include)
    if a.java_dir:
        os.makedirs(a.java_dir, exist_ok=True)
    text = generate(enums, handles, decls, constants, a.java_dir, a.java_package)
    with open(a.output, "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
