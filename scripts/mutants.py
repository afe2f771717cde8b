#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Mutation testing for polyvol (issue 20): how many small wrong changes to a module's
sources does the test suite notice?

It never writes in the repository it is run from. It copies the committed tree
(`git archive HEAD`, or --rev COMMIT, or with --tree worktree the tracked files as they are
on disk) into a scratch directory (--work, default /tmp/polyvol-mutants; only files that
differ are rewritten, so a second run rebuilds little), overlays the new test files
tests/test_mutants_*.cpp of the working tree (and their lines of tests/CMakeLists.txt),
configures it once with CMake (Ninja, Release, no benchmarks), builds the executables the
test regex names (--build-all: everything), runs the selected tests once unmutated (they
must pass; their times split them into a quick tier, under --fast-limit seconds, and the
rest), then for each mutant:

  write the mutated source file into the copy -> ninja on the selected tests' targets
  (rebuilds only what the file touches) -> ctest on the quick tier, then on the rest, each
  stopping at its first failure (--timeout per test) -> restore the file and put back its
  unmutated object file, so the next mutant costs one compile (also on Ctrl-C / SIGTERM).

--tests is a regex on the tests' names or on their executables' names (the script turns it
into the exact list of test names for ctest -R); the default per module is in
DEFAULT_TESTS below. A sample (--max N, --seed S) runs in its random order, so an
interrupted run is still a fair sample (--sorted for file order).

  build failure          -> stillborn (not counted)
  test failure / timeout -> killed
  all tests pass         -> survived
  listed in --equivalent -> equivalent (not run, not counted)

score = killed / (killed + survived).

Mutation operators, one change at a time, on code lines of the module's src/*.cpp only
(comments and string / character literals are masked out first; preprocessor lines,
hence includes, are skipped):

  cmp     flip a comparison: < <->  <=, > <-> >=, == <-> !=  (binary < and > only when
          written with a space on both sides, so templates are left alone)
  arith   change an arithmetic operator: + <-> -, * <-> / (binary, spaced), += <-> -=
  const   change a numeric literal: integer 0 -> 1, 1 -> 0, n -> n + 1; floating 0 -> 1.0,
          c -> c * 1.01
  negate  negate a condition: if (x) / while (x) -> if (!(x)) / while (!(x))
  logic   swap && and ||
  drop    drop a statement: a one-line expression statement (an assignment, a compound
          assignment, ++/--, a call), not a declaration, return, throw, break or continue
  return  return X; -> return {}; (a default value; true <-> false for booleans)
  swap    swap the two simple arguments of a call f(a, b) (not of symmetric functions
          such as min, max, swap)

A mutant's id is path:line:operator, with #k appended when the operator applies more
than once on that line (the k-th occurrence from the left). The file of accepted
equivalent mutants (--equivalent, default scripts/mutants_equivalent.txt next to this
script) has one `path:line:operator: reason` a line; `path:line:op` without #k covers
every occurrence. '#' starts a comment line there.

Typical use:

  scripts/mutants.py --module decimate --max 80 --seed 1 --jobs 2 \
      --json /tmp/mutants.json --markdown /tmp/mutants.md
  scripts/mutants.py --files decimate/src/mask.cpp --tests 'test_decimate_mask' --ops cmp,logic
  scripts/mutants.py --module decimate --list
  scripts/mutants.py --module decimate --rerun /tmp/mutants.json   # survivors of a report again

Everything runs under `nice -n 19` (--nice to change).
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import io
import json
import os
import random
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tarfile
import time
from pathlib import Path

# ctest -R on the tests' names OR on the names of their executables (the script resolves
# the regex to the exact list of tests): the tests that exercise each module.
DEFAULT_TESTS = {
    "decimate": r"test_decimate|test_stress_decimate|test_mutants_decimate|test_render_reference|"
                r"test_metric|test_error_cli|test_pipeline|test_cli_json_golden|decimate_tetrahedral",
    "render": r"test_render|test_stress_render|test_mutants_render|test_metric|test_error_cli|render_overlapping",
    "mesh": r"test_mesh|test_curvilinear|test_stress_mesh|test_mutants_mesh",
    "convert": r"test_plot3d|test_tetra|test_surface|test_format|test_tetgen|test_fuzz|load_bluntfin",
}

SYMMETRIC_CALLS = {"min", "max", "swap", "hypot", "dot", "distance", "make_pair", "pair", "fmin",
                   "fmax", "assign", "iota"}


# --------------------------------------------------------------------------- source scan

def mask_code(lines: list[str]) -> list[str]:
    """Each line with comments and string/char literals replaced by spaces (same length)."""
    out = []
    in_block = False
    for line in lines:
        chars = list(line)
        i, n = 0, len(line)
        while i < n:
            c = line[i]
            if in_block:
                end = line.find("*/", i)
                stop = n if end < 0 else end + 2
                for k in range(i, stop):
                    chars[k] = " "
                if end >= 0:
                    in_block = False
                i = stop
                continue
            if line.startswith("//", i):
                for k in range(i, n):
                    chars[k] = " "
                break
            if line.startswith("/*", i):
                in_block = True
                continue
            if c in "\"'":
                # a digit separator (1'000) is not a literal's start
                if c == "'" and i > 0 and line[i - 1].isalnum() and i + 1 < n and line[i + 1].isalnum() \
                        and not line[i - 1].isalpha():
                    i += 1
                    continue
                j = i + 1
                while j < n and line[j] != c:
                    j += 2 if line[j] == "\\" else 1
                stop = min(j + 1, n)
                for k in range(i + 1, stop - 1):
                    chars[k] = " "
                i = stop
                continue
            i += 1
        out.append("".join(chars))
    return out


@dataclasses.dataclass
class Mutant:
    path: str           # relative to the repository
    line: int           # 1-based
    op: str             # operator name, with #k when several on the line
    original: str       # the whole original line (no newline)
    mutated: str        # the whole mutated line
    status: str = "pending"
    seconds: float = 0.0
    detail: str = ""
    equivalent_reason: str = ""

    @property
    def id(self) -> str:
        return f"{self.path}:{self.line}:{self.op}"

    @property
    def module(self) -> str:
        return self.path.split("/", 1)[0]


def _spaced(code: str, pos: int, length: int) -> bool:
    return pos > 0 and code[pos - 1] == " " and pos + length < len(code) and code[pos + length] == " "


def _matching_paren(code: str, open_pos: int) -> int:
    depth = 0
    for k in range(open_pos, len(code)):
        if code[k] == "(":
            depth += 1
        elif code[k] == ")":
            depth -= 1
            if depth == 0:
                return k
    return -1


DECL_START = re.compile(r"^\s*(?:const\s+|static\s+|constexpr\s+|auto\s*[&\[]|auto\s+\w|"
                        r"(?:std::|tbb::|glm::)?[A-Za-z_][\w:]*(?:<[^;=]*>)?[\s*&]+[A-Za-z_]\w*\s*(?:[=({\[;,]))")
KEYWORDS_NOT_DROP = ("return", "throw", "break", "continue", "case", "default", "for", "if", "while", "else",
                     "switch", "do", "goto", "using", "namespace", "template", "typedef", "struct", "class",
                     "enum", "public", "private", "protected")


def _statement_start(prev_code: str | None) -> bool:
    if prev_code is None:
        return True
    p = prev_code.rstrip()
    if not p:
        return True
    return p.endswith((";", "{", "}", ":")) or re.match(r"^\s*(?:\}\s*)?(?:if|for|while|else)\b", p) is not None \
        and p.endswith((")", "else"))


def mutants_of_line(path: str, lineno: int, line: str, code: str, prev_code: str | None) -> list[Mutant]:
    stripped = code.strip()
    if not stripped or stripped.startswith("#"):
        return []
    found: list[tuple[str, int, int, str]] = []  # (op, pos, length, replacement)

    # cmp
    for m in re.finditer(r"<=>|<<=?|>>=?|->|<=|>=|==|!=|<|>", code):
        t = m.group()
        if t in ("<=>", "<<", ">>", "<<=", ">>=", "->"):
            continue
        if t in ("<", ">") and not _spaced(code, m.start(), 1):
            continue
        if t in ("<=", ">=", "==", "!=") and not _spaced(code, m.start(), 2):
            continue
        rep = {"<": "<=", "<=": "<", ">": ">=", ">=": ">", "==": "!=", "!=": "=="}[t]
        found.append(("cmp", m.start(), len(t), rep))
    # arith
    for m in re.finditer(r"\+=|-=|\*=|/=|\+\+|--|[+\-*/]", code):
        t = m.group()
        if t in ("++", "--", "*=", "/="):
            continue
        if t in ("+=", "-="):
            if _spaced(code, m.start(), 2):
                found.append(("arith", m.start(), 2, "-=" if t == "+=" else "+="))
            continue
        if not _spaced(code, m.start(), 1):
            continue
        if t == "+" and ('"' in code or "to_string" in code or "std::string" in code):
            continue  # string concatenation
        found.append(("arith", m.start(), 1, {"+": "-", "-": "+", "*": "/", "/": "*"}[t]))
    # const (not array sizes in declarations: `double m[4][4] = {}`, `double r[4]` as a parameter)
    decl_sizes = set()
    for d in re.finditer(r"(?:\b(?!return\b)[\w>]+[ \t]+\**\w+((?:\[\w+\])+))|(?:\w((?:\[\w+\])+)\s*=\s*\{)", code):
        g = 1 if d.group(1) else 2
        for k in range(d.start(g), d.end(g)):
            decl_sizes.add(k)
    for m in re.finditer(r"(?<![\w.])(\d+\.\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+|\d+)"
                         r"([uUlLfF]*)(?![\w.])", code):
        lit, suffix = m.group(1), m.group(2)
        if m.start() in decl_sizes:
            continue
        if re.fullmatch(r"\d+", lit):
            if len(lit) > 1 and lit.startswith("0"):
                continue  # octal
            v = int(lit)
            rep = "1" if v == 0 else "0" if v == 1 else str(v + 1)
        else:
            v = float(lit)
            rep = "1.0" if v == 0.0 else repr(v * 1.01)
            if "e" not in rep and "." not in rep:
                rep += ".0"
        found.append(("const", m.start(), len(lit) + len(suffix), rep + suffix))
    # negate
    for m in re.finditer(r"\b(if|while)\s*\(", code):
        open_pos = m.end() - 1
        close = _matching_paren(code, open_pos)
        if close < 0:
            continue
        inner = line[open_pos + 1:close]
        if re.match(r"^\s*(?:const\s+)?[\w:<>]+[\s*&]+\w+\s*=[^=]", code[open_pos + 1:close]):
            continue  # a declaration in the condition: if (auto x = f())
        if re.match(r"^\s*constexpr\b", code[m.end(1):open_pos]):
            continue
        found.append(("negate", open_pos, close - open_pos + 1, "(!(" + inner + "))"))
    # logic
    for m in re.finditer(r"&&|\|\|", code):
        found.append(("logic", m.start(), 2, "||" if m.group() == "&&" else "&&"))
    # return
    for m in re.finditer(r"\breturn\b\s*([^;]*);", code):
        expr = m.group(1).strip()
        if not expr or expr == "{}":
            continue
        if code[m.end():].strip() not in ("", "}"):
            continue
        if code.count("(", m.start(), m.end()) != code.count(")", m.start(), m.end()):
            continue
        rep = {"true": "false", "false": "true"}.get(expr, "{}")
        if rep == "{}" and "?" not in expr and re.search(r"&&|\|\|| [<>]=? |==|!=", expr):
            rep = "false"  # a boolean expression (also in lambdas, where {} does not compile)
        found.append(("return", m.start(), m.end() - m.start(), "return " + rep + ";"))
    # swap
    for m in re.finditer(r"\b(\w+)\(\s*([\w.]+(?:\[[\w.]+\])?)\s*,\s*([\w.]+(?:\[[\w.]+\])?)\s*\)", code):
        name, a, b = m.group(1), m.group(2), m.group(3)
        if name in SYMMETRIC_CALLS or name in ("if", "while", "for", "switch", "return") or a == b:
            continue
        found.append(("swap", m.start(), m.end() - m.start(), f"{name}({b}, {a})"))
    # drop
    if stripped.endswith(";") and _statement_start(prev_code) and code.count("(") == code.count(")") \
            and "{" not in stripped and "}" not in stripped:
        first = re.match(r"[A-Za-z_]\w*", stripped)
        word = first.group() if first else ""
        is_expr = (stripped.startswith(("++", "--")) or
                   (first is not None and word not in KEYWORDS_NOT_DROP and not DECL_START.match(stripped)
                    and re.match(r"^[\w.:\[\]()>\-*]+\s*(?:[+\-*/|&]?=[^=]|\(|\+\+|--)", stripped) is not None))
        if is_expr:
            start = len(code) - len(code.lstrip())
            end = code.rstrip().rfind(";") + 1
            found.append(("drop", start, end - start, ";"))

    counts: dict[str, int] = {}
    for op, *_ in found:
        counts[op] = counts.get(op, 0) + 1
    seen: dict[str, int] = {}
    out = []
    for op, pos, length, rep in sorted(found, key=lambda f: (f[0], f[1])):
        seen[op] = seen.get(op, 0) + 1
        name = op if counts[op] == 1 else f"{op}#{seen[op]}"
        mutated = line[:pos] + rep + line[pos + length:]
        if mutated != line:
            out.append(Mutant(path, lineno, name, line, mutated))
    return out


def mask_throws(codes: list[str]) -> list[str]:
    """Blank `throw ...;` statements too (error messages: string concatenation, no logic)."""
    out = []
    active = False
    depth = 0
    for code in codes:
        chars = list(code)
        i = 0
        while i < len(code):
            if not active:
                m = re.compile(r"\bthrow\b").search(code, i)
                if not m:
                    break
                active, depth, i = True, 0, m.start()
                continue
            c = code[i]
            depth += c in "([{"
            depth -= c in ")]}"
            chars[i] = " "
            if c == ";" and depth <= 0:
                active = False
            i += 1
        out.append("".join(chars))
    return out


def mutants_of_file(root: Path, rel: str) -> list[Mutant]:
    lines = (root / rel).read_text().split("\n")
    codes = mask_throws(mask_code(lines))
    out: list[Mutant] = []
    prev: str | None = None
    for k, (line, code) in enumerate(zip(lines, codes)):
        out.extend(mutants_of_line(rel, k + 1, line, code, prev))
        if code.strip() and not code.strip().startswith("#"):
            prev = code
    return out


# --------------------------------------------------------------------------- equivalents

def read_equivalents(path: Path) -> list[tuple[str, str]]:
    """(pattern, reason): pattern path:line:op (#k optional)."""
    out = []
    if not path.exists():
        return out
    for raw in path.read_text().splitlines():
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        m = re.match(r"^([^:\s]+):(\d+):([\w#]+):\s*(.*)$", s)
        if not m:
            print(f"mutants: {path}: cannot read '{s}' (want path:line:operator: reason)", file=sys.stderr)
            continue
        out.append((f"{m.group(1)}:{m.group(2)}:{m.group(3)}", m.group(4)))
    return out


def equivalent_reason(m: Mutant, eqs: list[tuple[str, str]]) -> str | None:
    for pat, reason in eqs:
        if m.id == pat or ("#" not in pat and m.id.split("#")[0] == pat):
            return reason or "(no reason given)"
    return None


# --------------------------------------------------------------------------- the copy

def run(cmd, *, cwd=None, timeout=None, nice=19, capture=True) -> subprocess.CompletedProcess:
    """Runs cmd in its own process group under nice; on a timeout or an interrupt the whole
    group (compilers, test programs) is killed, not only the child."""
    full = (["nice", "-n", str(nice)] if nice else []) + [str(c) for c in cmd]
    p = subprocess.Popen(full, cwd=cwd, text=True, stdout=subprocess.PIPE if capture else None,
                         stderr=subprocess.STDOUT if capture else None, start_new_session=True)
    try:
        out, _ = p.communicate(timeout=timeout)
    except BaseException:
        # SIGTERM first: ninja and ctest then stop their own children (ninja puts each
        # command in a process group of its own, out of reach of killpg here).
        for sig, grace in ((signal.SIGTERM, 10), (signal.SIGKILL, None)):
            try:
                os.killpg(p.pid, sig)
            except ProcessLookupError:
                break
            try:
                p.wait(timeout=grace)
                break
            except subprocess.TimeoutExpired:
                continue
        p.wait()
        raise
    return subprocess.CompletedProcess(full, p.returncode, out, None)


def tree_files(repo: Path, tree: str, rev: str = "HEAD") -> dict[str, bytes]:
    """path -> contents of the tree to copy."""
    files: dict[str, bytes] = {}
    if tree == "head":
        data = subprocess.run(["git", "-C", str(repo), "archive", "--format=tar", rev], check=True,
                              stdout=subprocess.PIPE).stdout
        with tarfile.open(fileobj=io.BytesIO(data)) as tar:
            for info in tar.getmembers():
                if info.isfile():
                    files[info.name] = tar.extractfile(info).read()
                elif info.issym():
                    files[info.name] = b"\0symlink:" + info.linkname.encode()
    else:
        names = subprocess.run(["git", "-C", str(repo), "ls-files", "-z"], check=True,
                               stdout=subprocess.PIPE).stdout.decode().split("\0")
        for name in filter(None, names):
            p = repo / name
            if p.is_symlink():
                files[name] = b"\0symlink:" + os.readlink(p).encode()
            elif p.is_file():
                files[name] = p.read_bytes()
    # Overlay: the mutation tests of the working tree and their registration lines.
    cml = "tests/CMakeLists.txt"
    work_cml = (repo / cml).read_text() if (repo / cml).exists() else ""
    for p in sorted((repo / "tests").glob("test_mutants_*.cpp")):
        rel = f"tests/{p.name}"
        files[rel] = p.read_bytes()
        base = files.get(cml, b"").decode()
        if p.stem not in base:
            lines = [ln for ln in work_cml.splitlines() if re.search(rf"\b{re.escape(p.stem)}\b", ln)]
            if lines:
                files[cml] = (base.rstrip("\n") + "\n" + "\n".join(lines) + "\n").encode()
    return files


def sync_tree(files: dict[str, bytes], dest: Path) -> int:
    """Make dest hold exactly `files`, rewriting only what differs (so ninja rebuilds only
    that). Returns the number of files written or removed."""
    changed = 0
    dest.mkdir(parents=True, exist_ok=True)
    for rel, data in files.items():
        p = dest / rel
        if data.startswith(b"\0symlink:"):
            target = data[len(b"\0symlink:"):].decode()
            if p.is_symlink() and os.readlink(p) == target:
                continue
            if p.exists() or p.is_symlink():
                p.unlink()
            p.parent.mkdir(parents=True, exist_ok=True)
            os.symlink(target, p)
            changed += 1
            continue
        if p.is_file() and not p.is_symlink() and p.read_bytes() == data:
            continue
        p.parent.mkdir(parents=True, exist_ok=True)
        if p.is_symlink():
            p.unlink()
        p.write_bytes(data)
        changed += 1
    for p in sorted(dest.rglob("*"), reverse=True):
        rel = p.relative_to(dest).as_posix()
        if (p.is_file() or p.is_symlink()) and rel not in files:
            p.unlink()
            changed += 1
    return changed


# --------------------------------------------------------------------------- tests

def list_tests(build: Path) -> list[dict]:
    r = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build, text=True, stdout=subprocess.PIPE,
                       stderr=subprocess.DEVNULL)
    data = json.loads(r.stdout)
    out = []
    for t in data.get("tests", []):
        cmd = t.get("command") or []
        exe = Path(cmd[0]).name if cmd else ""
        out.append({"name": t["name"], "exe": exe, "command": cmd})
    return out


def select_tests(tests: list[dict], regex: str) -> list[dict]:
    rx = re.compile(regex)
    return [t for t in tests if rx.search(t["name"]) or rx.search(t["exe"])]


def object_files(build: Path, src: Path, rels: list[str]) -> dict[str, Path]:
    """repository path -> its object file in the build (from compile_commands.json)."""
    out: dict[str, Path] = {}
    try:
        entries = json.loads((build / "compile_commands.json").read_text())
    except (OSError, ValueError):
        return out
    want = {str((src / r).resolve()): r for r in rels}
    for e in entries:
        rel = want.get(str(Path(e["directory"], e["file"]).resolve()))
        if rel is None:
            continue
        obj = e.get("output")
        if not obj:
            m = re.search(r"\s-o\s+(\S+)", e.get("command", ""))
            obj = m.group(1) if m else None
        if obj:
            out[rel] = Path(e["directory"], obj)
    return out


def executable_targets(build: Path, regex: str) -> list[str]:
    r = subprocess.run(["ninja", "-C", str(build), "-t", "targets", "all"], text=True, stdout=subprocess.PIPE,
                       stderr=subprocess.DEVNULL)
    rx = re.compile(regex)
    out = []
    for line in r.stdout.splitlines():
        m = re.match(r"^([\w/.+-]+): CXX_EXECUTABLE_LINKER", line)
        if m and rx.search(Path(m.group(1)).name):
            out.append(m.group(1))
    return out


def targets_of(tests: list[dict], build: Path) -> list[str]:
    """The ninja targets of the selected tests' executables (and polyvol for CLI tests)."""
    targets = set()
    for t in tests:
        if t["command"]:
            exe = Path(t["command"][0])
            try:
                rel = exe.resolve().relative_to(build.resolve()).as_posix()
                targets.add(rel)
            except ValueError:
                pass
    return sorted(targets)


def ctest_args(tests: list[dict], per_run: int = 150) -> list[list[str]]:
    """ctest selections of at most `per_run` tests each: CMake's regular expressions have a
    size limit, past which -R matches nothing (and ctest, without --no-tests=error, passes)."""
    return [["--no-tests=error", "-R", "^(" + "|".join(re.escape(t["name"]) for t in tests[i:i + per_run]) + ")$"]
            for i in range(0, len(tests), per_run)]


def failed_names(output: str) -> list[str]:
    names = []
    for line in output.splitlines():
        m = re.match(r"^\s*\d+/\d+ Test\s+#\d+: (\S+) .*\*\*\*(Failed|Timeout|Exception.*)", line)
        if m:
            names.append(m.group(1) + (" (timeout)" if m.group(2) == "Timeout" else ""))
    return names


# --------------------------------------------------------------------------- main

class Interrupted(Exception):
    pass


def main() -> int:
    here = Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--repo", type=Path, default=here.parent, help="the repository (default: this script's)")
    ap.add_argument("--work", type=Path, default=Path("/tmp/polyvol-mutants"),
                    help="scratch directory: WORK/src the copy, WORK/build its build")
    ap.add_argument("--tree", choices=["head", "worktree"], default="head",
                    help="copy the committed tree (default) or the tracked files on disk")
    ap.add_argument("--rev", default="HEAD", help="the commit to copy with --tree head (default HEAD; pin one "
                    "while others commit, so the copy does not rebuild under you)")
    ap.add_argument("--module", help="mutate MODULE/src/*.cpp (decimate, render, mesh, convert, ...)")
    ap.add_argument("--files", nargs="+", help="mutate these files (paths in the repository)")
    ap.add_argument("--tests", help="regex on test names or their executables' names (default per module)")
    ap.add_argument("--timeout", type=float, help="ctest --timeout per test, seconds (default: 3 x the slowest "
                    "test's unmutated time + 10)")
    ap.add_argument("--fast-limit", type=float, default=2.0, help="tests faster than this (seconds, "
                    "unmutated) run first, the rest only when those pass (default 2)")
    ap.add_argument("--max", type=int, help="run a random sample of at most N mutants")
    ap.add_argument("--seed", type=int, default=1, help="seed of the sample (default 1)")
    ap.add_argument("--jobs", type=int, default=1, help="ninja -j and ctest -j (default 1)")
    ap.add_argument("--nice", type=int, default=19, help="niceness of builds and tests (default 19)")
    ap.add_argument("--ops", help="comma-separated operators to use (default all)")
    ap.add_argument("--sorted", action="store_true", help="run a sample in file order rather than in its "
                    "random order (a random order keeps an interrupted run representative)")
    ap.add_argument("--only", nargs="+", metavar="ID", help="run only these mutant ids (path:line:op)")
    ap.add_argument("--rerun", type=Path, metavar="JSON", help="run the survivors of an earlier --json report")
    ap.add_argument("--equivalent", type=Path, default=here / "mutants_equivalent.txt",
                    help="accepted equivalent mutants (default scripts/mutants_equivalent.txt)")
    ap.add_argument("--run-equivalent", action="store_true", help="run the accepted equivalents too (to check them)")
    ap.add_argument("--json", type=Path, help="write the report as JSON")
    ap.add_argument("--markdown", type=Path, help="write the report as Markdown")
    ap.add_argument("--build-all", action="store_true", help="build the whole copy first, not only the "
                    "executables whose names the test regex matches")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    args = ap.parse_args()

    repo = args.repo.resolve()
    if args.work.resolve() == repo or repo in args.work.resolve().parents:
        ap.error("--work must be outside the repository")
    if args.files:
        files = [f.strip("/") for f in args.files]
    elif args.module:
        files = sorted(p.relative_to(repo).as_posix() for p in (repo / args.module / "src").glob("*.cpp"))
        if not files:
            ap.error(f"no {args.module}/src/*.cpp")
    else:
        ap.error("give --module or --files")
    modules = sorted({f.split("/", 1)[0] for f in files})
    tests_regex = args.tests or "|".join(DEFAULT_TESTS.get(m, m) for m in modules)
    ops = set(args.ops.split(",")) if args.ops else None

    # Mutants come from the tree that is copied (HEAD by default), not the working files.
    src = args.work / "src"
    build = args.work / "build"
    files_in_tree = tree_files(repo, args.tree, args.rev)
    mutants: list[Mutant] = []
    scan_root = args.work / "scan"
    for rel in files:
        if rel not in files_in_tree:
            ap.error(f"{rel} is not in the {args.tree} tree")
        p = scan_root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(files_in_tree[rel])
        mutants.extend(m for m in mutants_of_file(scan_root, rel) if ops is None or m.op.split("#")[0] in ops)
    shutil.rmtree(scan_root, ignore_errors=True)
    total_candidates = len(mutants)

    eqs = read_equivalents(args.equivalent)
    for m in mutants:
        r = equivalent_reason(m, eqs)
        if r is not None:
            m.equivalent_reason = r
    ids = {m.id for m in mutants}
    for pat, _ in eqs:
        if pat.split(":")[0] in files and not any(i == pat or i.split("#")[0] == pat for i in ids):
            print(f"mutants: warning: equivalent entry {pat} matches no mutant (stale line number?)",
                  file=sys.stderr)

    if args.rerun:
        old = json.loads(args.rerun.read_text())
        want = {s["id"]: s for s in old.get("mutants", []) if s["status"] == "survived"}
        chosen = [m for m in mutants if m.id in want]
        for m in chosen:
            if want[m.id]["mutated"] != m.mutated:
                print(f"mutants: warning: {m.id} is not the same mutant as in {args.rerun}", file=sys.stderr)
        mutants = chosen
    elif args.only:
        want = set(args.only)
        mutants = [m for m in mutants if m.id in want or m.id.split("#")[0] in want]
    elif args.max is not None and args.max < len(mutants):
        mutants = random.Random(args.seed).sample(mutants, args.max)
    if args.list or args.sorted or not (args.max is not None and args.max < total_candidates):
        mutants.sort(key=lambda m: (m.path, m.line, m.op))

    if args.list:
        for m in mutants:
            eq = f"   [equivalent: {m.equivalent_reason}]" if m.equivalent_reason else ""
            print(f"{m.id}{eq}\n    - {m.original.strip()}\n    + {m.mutated.strip()}")
        by_op: dict[str, int] = {}
        for m in mutants:
            by_op[m.op.split("#")[0]] = by_op.get(m.op.split("#")[0], 0) + 1
        print(f"{len(mutants)} mutants listed (of {total_candidates} in {len(files)} files): " +
              ", ".join(f"{k} {v}" for k, v in sorted(by_op.items())))
        return 0

    # SIGTERM behaves as Ctrl-C: the finally blocks restore the file.
    def on_term(signum, frame):
        raise KeyboardInterrupt
    signal.signal(signal.SIGTERM, on_term)

    t_start = time.monotonic()
    changed = sync_tree(files_in_tree, src)
    print(f"mutants: copy of {repo} ({args.rev if args.tree == 'head' else 'worktree'}) in {src}: "
          f"{changed} files written", flush=True)
    if not (build / "build.ninja").exists():
        print("mutants: configuring", flush=True)
        r = run(["cmake", "-S", src, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                 "-DPOLYVOL_BUILD_BENCH=OFF"], nice=args.nice)
        if r.returncode:
            print(r.stdout, file=sys.stderr)
            print("mutants: configuring the copy failed", file=sys.stderr)
            return 1
    # Build only the executables the regex names (and the CLI, which CLI tests run); all of
    # it when the regex names none (it matches test names only) or with --build-all.
    # A copy configured by an earlier run regenerates its build files first (a CMakeLists.txt
    # that changed since may add test executables), so the targets below are today's.
    run(["ninja", "-C", build, "build.ninja"], nice=args.nice)
    initial = [] if args.build_all else executable_targets(build, tests_regex)
    if any("cli" in Path(t).name for t in initial):
        initial.append("cli/polyvol")
    print(f"mutants: building the copy (ninja -j {args.jobs}, "
          f"{len(initial) if initial else 'all'} targets)", flush=True)
    r = run(["ninja", "-C", build, "-j", args.jobs, *initial], nice=args.nice)
    if r.returncode:
        print(r.stdout[-5000:], file=sys.stderr)
        print("mutants: the unmutated copy does not build", file=sys.stderr)
        return 1
    t_built = time.monotonic()

    tests = select_tests(list_tests(build), tests_regex)
    if not tests:
        print(f"mutants: no test matches '{tests_regex}'", file=sys.stderr)
        return 1
    targets = targets_of(tests, build)
    if any(t["exe"].endswith("_cli") or "cli" in t["exe"] for t in tests):
        targets.append("cli/polyvol")
    print(f"mutants: {len(tests)} tests from {len(set(t['exe'] for t in tests))} executables "
          f"('{tests_regex}'); baseline run", flush=True)
    t0 = time.monotonic()
    baseline_out = ""
    for sel in ctest_args(tests):
        r = run(["ctest", "-j", args.jobs, "--output-on-failure", *sel], cwd=build, nice=args.nice)
        baseline_out += r.stdout
        if r.returncode:
            print(r.stdout[-5000:], file=sys.stderr)
            print("mutants: the selected tests fail unmutated; fix that first", file=sys.stderr)
            return 1
    baseline = time.monotonic() - t0
    times = {}
    for line in baseline_out.splitlines():
        m = re.match(r"^\s*\d+/\d+ Test\s+#\d+: (\S+) .*Passed\s+([\d.]+) sec", line)
        if m:
            times[m.group(1)] = float(m.group(2))
    if len(times) != len(tests):  # every selected test must have run and passed once
        print(f"mutants: {len(tests) - len(times)} of the {len(tests)} selected tests did not run unmutated",
              file=sys.stderr)
        return 1
    slowest = max(times.values(), default=0.0)
    timeout = args.timeout or round(3 * slowest + 10)
    # Two tiers, so a mutant the quick unit tests kill costs seconds: the tests faster than
    # --fast-limit first, then the others (each tier stops at its first failure).
    fast = [t for t in tests if times.get(t["name"], 0.0) < args.fast_limit]
    slow = [t for t in tests if times.get(t["name"], 0.0) >= args.fast_limit]
    tiers = [sel for x in (fast, slow) if x for sel in ctest_args(x)]
    print(f"mutants: {len(fast)} tests under {args.fast_limit:g} s run first "
          f"({sum(times.get(t['name'], 0.0) for t in fast):.1f} s), then {len(slow)} "
          f"({sum(times.get(t['name'], 0.0) for t in slow):.1f} s)", flush=True)
    print(f"mutants: baseline {baseline:.1f} s (slowest test {slowest:.1f} s); per-test timeout {timeout:.0f} s; "
          f"{len(mutants)} mutants (of {total_candidates})", flush=True)

    # The unmutated objects of the files to mutate, put back after each mutant (newer than the
    # restored source), so a mutant costs one compile, not two (its own and the restore's).
    objcache = args.work / "objcache"
    shutil.rmtree(objcache, ignore_errors=True)
    objcache.mkdir(parents=True)
    objects = object_files(build, src, sorted({m.path for m in mutants}))
    for rel, obj in objects.items():
        if obj.exists():
            shutil.copy2(obj, objcache / (hashlib.sha1(rel.encode()).hexdigest() + ".o"))

    def restore(m: Mutant, original: bytes):
        target = src / m.path
        target.write_bytes(original)
        obj = objects.get(m.path)
        cached = objcache / (hashlib.sha1(m.path.encode()).hexdigest() + ".o")
        if obj is not None and cached.exists():
            shutil.copyfile(cached, obj)
            t_ns = max(time.time_ns(), target.stat().st_mtime_ns) + 1_000_000
            os.utime(obj, ns=(t_ns, t_ns))

    interrupted = False
    try:
        for k, m in enumerate(mutants, 1):
            prefix = f"[{k}/{len(mutants)}] {m.id}"
            if m.equivalent_reason and not args.run_equivalent:
                m.status = "equivalent"
                print(f"{prefix}: equivalent (not run)", flush=True)
                continue
            target = src / m.path
            original = target.read_bytes()
            lines = original.decode().split("\n")
            assert lines[m.line - 1] == m.original, f"{m.id}: the copy's line differs"
            lines[m.line - 1] = m.mutated
            t1 = time.monotonic()
            try:
                target.write_text("\n".join(lines))
                b = run(["ninja", "-C", build, "-j", args.jobs, *targets], nice=args.nice, timeout=1800)
                if b.returncode:
                    m.status = "stillborn"
                    err = [ln for ln in b.stdout.splitlines() if "error" in ln]
                    m.detail = err[0][:300] if err else "build failed"
                else:
                    m.status = "survived"
                    for tier in tiers:
                        try:
                            t = run(["ctest", "-j", args.jobs, "--stop-on-failure", "--timeout", timeout, *tier],
                                    cwd=build, nice=args.nice, timeout=max(600, 4 * baseline + 4 * timeout))
                            if t.returncode != 0:
                                m.status = "killed"
                                names = failed_names(t.stdout)
                                m.detail = ", ".join(names[:3]) if names else "ctest failed"
                        except subprocess.TimeoutExpired:
                            m.status = "killed"
                            m.detail = "ctest run timed out"
                        if m.status == "killed":
                            break
            finally:
                restore(m, original)
            m.seconds = time.monotonic() - t1
            if m.equivalent_reason and m.status == "killed":
                m.detail += " -- listed as equivalent but KILLED: remove the entry"
            if m.equivalent_reason and m.status == "survived":
                m.status = "equivalent"
            print(f"{prefix}: {m.status} ({m.seconds:.0f} s){': ' + m.detail if m.detail else ''}", flush=True)
            if m.status == "survived":
                print(f"    - {m.original.strip()}\n    + {m.mutated.strip()}", flush=True)
    except KeyboardInterrupt:
        interrupted = True
        print("\nmutants: interrupted; the file is restored; reporting what ran", file=sys.stderr)
    # Leave the copy's build matching its sources (the last mutant's objects are stale).
    if not interrupted:
        run(["ninja", "-C", build, "-j", args.jobs, *targets], nice=args.nice)

    elapsed = time.monotonic() - t_start
    mutant_time = time.monotonic() - t_built
    report = make_report(mutants, modules, tests_regex, len(tests), timeout, baseline, elapsed, mutant_time,
                         total_candidates, args, interrupted)
    print(report["text"], flush=True)
    if args.json:
        args.json.write_text(json.dumps({k: v for k, v in report.items() if k not in ("text", "markdown")},
                                        indent=2) + "\n")
    if args.markdown:
        args.markdown.write_text(report["markdown"])
    return 130 if interrupted else 0


def make_report(mutants, modules, tests_regex, n_tests, timeout, baseline, elapsed, mutant_time, total, args,
                interrupted):
    ran = [m for m in mutants if m.status != "pending"]
    per: dict[str, dict] = {}
    for mod in modules + ["total"]:
        ms = [m for m in ran if mod == "total" or m.module == mod]
        c = {s: sum(1 for m in ms if m.status == s) for s in ("killed", "survived", "stillborn", "equivalent")}
        counted = c["killed"] + c["survived"]
        c["score"] = round(c["killed"] / counted, 4) if counted else None
        c["mutants"] = len(ms)
        per[mod] = c
    by_file: dict[str, dict] = {}
    for m in ran:
        f = by_file.setdefault(m.path, {"killed": 0, "survived": 0, "stillborn": 0, "equivalent": 0})
        f[m.status] += 1
    survivors = [m for m in ran if m.status == "survived"]
    equivalents = [m for m in ran if m.status == "equivalent"]
    minutes = mutant_time / 60
    run_count = sum(1 for m in ran if m.status != "equivalent")
    rate = run_count / minutes if minutes > 0 else 0.0
    cmd = "scripts/mutants.py " + shlex.join(sys.argv[1:])
    tot = per["total"]

    text = io.StringIO()
    text.write(f"\nmutation report ({'INTERRUPTED, ' if interrupted else ''}{len(ran)} of {len(mutants)} mutants "
               f"run, {total} candidates; {elapsed / 60:.1f} min, {rate:.2f} mutants/min)\n")
    for mod, c in per.items():
        sc = f"{100 * c['score']:.1f}%" if c["score"] is not None else "-"
        text.write(f"  {mod:10s} killed {c['killed']:4d}  survived {c['survived']:4d}  stillborn {c['stillborn']:4d}"
                   f"  equivalent {c['equivalent']:4d}  score {sc}\n")
    if survivors:
        text.write("survivors:\n")
        for m in survivors:
            text.write(f"  {m.id}\n    - {m.original.strip()}\n    + {m.mutated.strip()}\n")

    md = io.StringIO()
    md.write(f"`{cmd}`: {len(ran)} mutants run of {total} candidates"
             f"{' (interrupted)' if interrupted else ''}, {elapsed / 60:.1f} min "
             f"({rate:.2f} mutants a minute), {n_tests} tests (`{tests_regex}`), per-test timeout {timeout:.0f} s.\n\n")
    md.write("| module | killed | survived | stillborn | equivalent | score |\n| --- | --- | --- | --- | --- | --- |\n")
    for mod, c in per.items():
        sc = f"{100 * c['score']:.1f}%" if c["score"] is not None else "-"
        md.write(f"| {mod} | {c['killed']} | {c['survived']} | {c['stillborn']} | {c['equivalent']} | {sc} |\n")
    if survivors:
        md.write("\nSurvivors:\n\n")
        for m in survivors:
            md.write(f"- `{m.id}`: `{m.original.strip()}` -> `{m.mutated.strip()}`\n")
    if equivalents:
        md.write("\nEquivalent (excluded):\n\n")
        for m in equivalents:
            md.write(f"- `{m.id}`: `{m.mutated.strip()}`: {m.equivalent_reason}\n")

    return {
        "command": cmd, "tests": tests_regex, "n_tests": n_tests, "timeout": timeout,
        "baseline_seconds": round(baseline, 1), "seconds": round(elapsed, 1),
        "mutant_seconds": round(mutant_time, 1), "mutants_per_minute": round(rate, 2),
        "candidates": total, "seed": args.seed, "max": args.max, "interrupted": interrupted,
        "modules": per, "files": by_file,
        "mutants": [dict(dataclasses.asdict(m), id=m.id) for m in mutants],
        "text": text.getvalue(), "markdown": md.getvalue(),
    }


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("\nmutants: interrupted", file=sys.stderr)
        sys.exit(130)
