#!/usr/bin/env python3
"""No import cycle among the source files of a crate; prints every cycle and exits 1 if there is one.

Each crate of the workspace (crates/*, crates/ipc/nodes, patterns/, the root's src/lib.rs and
src/main.rs; fuzz/ is outside the workspace and not read) is a graph of its files: an edge
`a.rs -> b.rs` for every place where a.rs names an item or module of b.rs. A strongly connected
component of more than one file is a cycle: those files can only be read, tested and moved
together. Each one is printed with the edges that close it (`file:line`), and the exit status is 1.

What counts as an edge from a file F (comments and strings are not read; test modules count,
since they sit in the file):
- every path of a `use` declaration, its `{...}` trees expanded, that starts with `crate::`,
  `super::`, `self::` or the name of a module declared inside F (a 2018 uniform path);
- every path `crate::x::y`, `super::x` or `self::x` written in code outside a `use`, and every
  path `m::x` in code whose first name `m` is a module declared inside F.

A path is mapped to a file by its longest prefix that is a module of the crate: `x` is x.rs or
x/mod.rs (or an inline `mod x { ... }`, which belongs to the file that holds it), so
`crate::a::b::C` depends on a/b.rs when `b` is a module, else on a.rs. An inline module's
`super::` is the file around it, so `use super::*` in a `mod tests` adds no edge.

Parents and children. The file of a module with children (lib.rs, main.rs, x/mod.rs, or x.rs next
to a folder x/) is the parent of each child's file. Its `mod` declarations and its re-exports of
its descendants' items (`pub use`, `pub(crate) use` of a path into a child module) do not make
the parent depend on the child: they are the module tree and its public face, not uses. Its other
code (a function calling a child's function, a private `use` of a child's type, a name it
re-exports used in its own code) does count, and so does any file's re-export of an item that is
not its descendant's (`pub use crate::pace::Cadence` in planner.rs depends on pace.rs). A child
that names an item through its parent (`crate::Foo`, `super::Foo`) depends on the file that
defines the item: when the parent re-exports `Foo` from a child (`pub use a::Foo`, or a glob
`pub use a::*` of a file that defines or re-exports `Foo`), the edge goes to that child's file,
else to the parent itself. `mod.rs` is treated exactly as lib.rs is, one level down.

Usage: python3 scripts/check_layout.py [REPO]   (default: the repository this script is in)
"""

import pathlib
import re
import sys

# The crate roots whose source trees are read, relative to the repository.
CRATE_ROOTS = [
    "crates/core/src/lib.rs",
    "crates/mixer/src/lib.rs",
    "crates/robots/src/lib.rs",
    "crates/sim/src/lib.rs",
    "crates/ipc/src/lib.rs",
    "crates/ipc/nodes/src/lib.rs",
    "crates/py/src/lib.rs",
    "patterns/src/lib.rs",
    "src/lib.rs",
    "src/main.rs",
]

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
# `mod name;` or `mod name {`, with any visibility and attributes before it.
MOD_DECL = re.compile(r"\bmod\s+(" + IDENT + r")\s*([;{])")
# An item that a file defines (for resolving a name re-exported by a glob).
ITEM_DEF = re.compile(
    r"\b(?:struct|enum|union|trait|fn|type|const|static|mod)\s+(" + IDENT + r")"
    r"|\bmacro_rules!\s*(" + IDENT + r")"
)
# A `use` declaration up to its semicolon, with its visibility.
USE_DECL = re.compile(r"(\bpub\s*(?:\([^)]*\))?\s*)?\buse\s+([^;]*);")
# A path in code: two or more names joined by `::` (generic arguments are not followed).
CODE_PATH = re.compile(r"(?<![A-Za-z0-9_:$])(" + IDENT + r"(?:\s*::\s*" + IDENT + r")+)")


def strip(text):
    """The text with comments, string and char literals blanked (newlines kept, so lines match)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:i + 260]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            hashes = re.match(r'r(#*)"', text[i:]).group(1)
            end = text.find('"' + hashes, i + 2 + len(hashes))
            j = n if end < 0 else end + 1 + len(hashes)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"' or (c == "b" and text.startswith('b"', i)):
            j = i + (2 if c == "b" else 1)
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "'":
            # A char literal ('a', '\n', '\u{..}'), not a lifetime ('a, 'static).
            m = re.match(r"'(?:\\(?:u\{[0-9a-fA-F]*\}|x..|.)|[^\\'])'", text[i:i + 12])
            if m:
                out.append(" " * len(m.group(0)))
                i += len(m.group(0))
            else:
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def expand_use(tree):
    """The paths of a use tree and the name each brings in:
    `a::{b, c::{d, e as f}, *}` -> [(a::b, b), (a::c::d, d), (a::c::e, f), (a::*, *)]."""
    tree = re.sub(r"\s+as\s+(" + IDENT + ")", r"@\1", tree)
    tree = re.sub(r"\s+", "", tree)
    out = []
    for p in _expand("", tree):
        path, _, alias = p.partition("@")
        segs = [s for s in path.split("::") if s]
        if segs:
            out.append((segs, alias or segs[-1]))
    return out


def _split_top(s):
    parts, depth, cur = [], 0, ""
    for ch in s:
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    if cur:
        parts.append(cur)
    return parts


def _expand(prefix, s):
    i = s.find("{")
    if i < 0:
        return [prefix + s] if s else []
    head = s[:i]
    inner = s[i + 1:s.rindex("}")]
    out = []
    for part in _split_top(inner):
        if part == "self" or part.startswith("self@"):
            out.append((prefix + head).rstrip(":") + part[4:])
        else:
            out.extend(_expand(prefix + head, part))
    return out


class Crate:
    def __init__(self, repo, root):
        self.repo = repo
        self.root = root
        # module path (tuple) -> file (relative path); inline modules map to their file.
        self.modules = {}
        # file -> the module path of the file itself
        self.file_module = {}
        # file -> stripped text
        self.text = {}
        # file -> list of (start, end, module path) of inline modules, innermost last
        self.inline = {}
        self._load(root, ())

    def _load(self, path, modpath):
        rel = str(path.relative_to(self.repo))
        raw = path.read_text(encoding="utf-8")
        text = strip(raw)
        self.text[rel] = text
        self.file_module[rel] = modpath
        self.modules[modpath] = rel
        self.inline[rel] = []
        # The folder of this module's children: lib.rs/main.rs/mod.rs -> its own folder, x.rs -> x/.
        if path.name in ("lib.rs", "main.rs", "mod.rs"):
            child_dir = path.parent
        else:
            child_dir = path.parent / path.stem
        self._scan_mods(text, 0, len(text), modpath, child_dir, rel)

    def _scan_mods(self, text, start, end, modpath, child_dir, rel):
        pos = start
        while True:
            m = MOD_DECL.search(text, pos, end)
            if not m:
                return
            name, kind = m.group(1), m.group(2)
            sub = modpath + (name,)
            if kind == ";":
                for cand in (child_dir / (name + ".rs"), child_dir / name / "mod.rs"):
                    if cand.exists():
                        self._load(cand, sub)
                        break
                pos = m.end()
            else:
                close = matching_brace(text, m.end() - 1)
                self.modules[sub] = rel
                self.inline[rel].append((m.end(), close, sub))
                self._scan_mods(text, m.end(), close, sub, child_dir / name, rel)
                pos = close + 1

    def module_at(self, rel, pos):
        """The module path at a position of a file: the innermost inline module around it."""
        best = self.file_module[rel]
        for s, e, sub in self.inline[rel]:
            if s <= pos < e and len(sub) > len(best):
                best = sub
        return best

    def children(self, modpath):
        return {p[-1] for p in self.modules if len(p) == len(modpath) + 1 and p[:-1] == modpath}

    def defines(self, rel, name):
        return any(name in (m.group(1), m.group(2)) for m in ITEM_DEF.finditer(self.text[rel]))

    def absolute(self, segs, here):
        """A path's segments made absolute (from the crate root), or None for an outside path."""
        if not segs:
            return None
        if segs[0] == "crate":
            return list(segs[1:])
        if segs[0] in ("super", "self"):
            cur = list(here)
            i = 0
            while i < len(segs) and segs[i] in ("super", "self"):
                if segs[i] == "super":
                    if not cur:
                        return None
                    cur.pop()
                i += 1
            return cur + list(segs[i:])
        if segs[0] in self.children(here):
            return list(here) + list(segs)
        return None

    def target(self, path, depth=0):
        """The file an absolute path depends on: its longest module prefix, re-exports followed."""
        k = len(path)
        while k > 0 and tuple(path[:k]) not in self.modules:
            k -= 1
        modpath = tuple(path[:k])
        rel = self.modules.get(modpath)
        if rel is None:
            return None
        rest = path[k:]
        if rest and rest[0] != "*" and depth < 8:
            via = self.reexport(modpath, rest[0])
            if via is not None:
                return self.target(via + rest[1:], depth + 1)
        return rel

    def reexport(self, modpath, name, depth=0):
        """Where a module's `pub use` of one of its descendants takes `name` from, or None."""
        rel = self.modules[modpath]
        for m in USE_DECL.finditer(self.text[rel]):
            if not m.group(1) or self.module_at(rel, m.start()) != modpath:
                continue
            for segs, alias in expand_use(m.group(2)):
                absp = self.absolute(segs, modpath)
                if absp is None or tuple(absp[:len(modpath)]) != modpath or len(absp) <= len(modpath):
                    continue
                if absp[-1] != "*" and alias == name:
                    return absp
                if absp[-1] == "*":
                    src = tuple(absp[:-1])
                    if src in self.modules and src != modpath and depth < 8 and (
                        self.defines(self.modules[src], name) or self.reexport(src, name, depth + 1) is not None
                    ):
                        return list(src) + [name]
        return None

    def is_descendant_export(self, absp, here):
        return len(absp) > len(here) and tuple(absp[:len(here)]) == tuple(here)

    def edges(self):
        """(from file, line, to file, the path as written) for every dependency between files."""
        out = []
        for rel, text in self.text.items():
            use_spans = []
            exported = []
            for m in USE_DECL.finditer(text):
                use_spans.append((m.start(), m.end()))
                here = self.module_at(rel, m.start())
                public = bool(m.group(1))
                for segs, alias in expand_use(m.group(2)):
                    p = "::".join(segs)
                    absp = self.absolute(segs, here)
                    if absp is None:
                        continue
                    if public and self.is_descendant_export(absp, self.file_module[rel]):
                        # A parent's re-export of its child's item: no edge, unless the
                        # parent's own code uses the name.
                        if alias != "*":
                            exported.append((alias, absp, m.end()))
                        continue
                    dst = self.target(absp)
                    if dst and dst != rel:
                        out.append((rel, line_of(text, m.start()), dst, p))
            for alias, absp, after in exported:
                for u in re.finditer(r"(?<![A-Za-z0-9_:.])" + alias + r"\b", text):
                    before = text[max(0, u.start() - 8):u.start()]
                    if re.search(r"\b(mod|fn|struct|enum|trait|type|const|static)\s+$", before):
                        continue  # the declaration of a name, not a use of the export
                    if not any(s <= u.start() < e for s, e in use_spans):
                        dst = self.target(absp)
                        if dst and dst != rel:
                            out.append((rel, line_of(text, u.start()), dst, alias))
                        break
            for m in CODE_PATH.finditer(text):
                if any(s <= m.start() < e for s, e in use_spans):
                    continue
                segs = re.sub(r"\s+", "", m.group(1)).split("::")
                if segs[0] == "mod":
                    continue
                here = self.module_at(rel, m.start())
                absp = self.absolute(segs, here)
                if absp is None:
                    continue
                dst = self.target(absp)
                if dst and dst != rel:
                    out.append((rel, line_of(text, m.start()), dst, m.group(1)))
        return out


def matching_brace(text, open_pos):
    depth = 0
    for i in range(open_pos, len(text)):
        if text[i] == "{":
            depth += 1
        elif text[i] == "}":
            depth -= 1
            if depth == 0:
                return i
    return len(text)


def sccs(nodes, adj):
    """Tarjan's strongly connected components."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(adj.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def main():
    repo = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    cycles = 0
    files = 0
    for root in CRATE_ROOTS:
        path = repo / root
        if not path.exists():
            continue
        crate = Crate(repo, path)
        files += len(crate.text)
        edges = crate.edges()
        adj = {}
        for a, _, b, _ in edges:
            adj.setdefault(a, set()).add(b)
        for comp in sccs(crate.text.keys(), adj):
            if len(comp) < 2:
                continue
            cycles += 1
            members = set(comp)
            print(f"import cycle in {root}: {' <-> '.join(comp)}")
            seen = set()
            for a, line, b, p in sorted(edges):
                if a in members and b in members and (a, line, b) not in seen:
                    seen.add((a, line, b))
                    print(f"    {a}:{line} -> {b}  ({p})")
    if cycles:
        print(f"{cycles} import cycle(s) among {files} files")
        return 1
    print(f"no import cycle among the {files} files of {len(CRATE_ROOTS)} crate roots")
    return 0


if __name__ == "__main__":
    sys.exit(main())
