#!/usr/bin/env python3
"""Counts the crate's public items from its rustdoc HTML (run `cargo doc
--no-deps` first): every module and item with a page of its own (struct, enum,
trait, function, constant, type, macro) and every method of a public type's
inherent impls or of a public trait; `-v` lists the pages."""
import os, re, sys
args = [a for a in sys.argv[1:] if a != "-v"]
root = args[0] if args else "target/doc/rearrange"
pages = mods = methods = 0
names = []
for d, _, files in os.walk(root):
    for f in files:
        if not f.endswith(".html"):
            continue
        p = os.path.join(d, f)
        html = open(p, encoding="utf-8").read()
        if "<title>Redirection</title>" in html:
            continue
        if f == "index.html":
            mods += 1; names.append(p); continue
        if not re.match(r"(struct|enum|trait|fn|constant|type|macro|static|union)\.", f):
            continue
        pages += 1; names.append(p)
        if f.startswith(("struct.", "enum.", "trait.")):
            cut = len(html)
            for marker in ('id="trait-implementations"', 'id="synthetic-implementations"',
                           'id="blanket-implementations"', 'id="implementors"'):
                k = html.find(marker)
                if k >= 0:
                    cut = min(cut, k)
            inherent = html[:cut]
            ms = set(re.findall(r'id="(?:method|tymethod)\.([a-z_0-9]+)"', inherent))
            methods += len(ms)
if "-v" in sys.argv:
    print("\n".join(sorted(names)))
print(f"modules {mods}, items {pages}, methods {methods}, total {mods + pages + methods}")
