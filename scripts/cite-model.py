#!/usr/bin/env python3
"""Rewrite citations of the old out-of-tree design note (MODEL.md, kept
beside the paper before docs/model.md was in the repository) into
citations of docs/model.md's sections, in place:
    MODEL.md "The governor"  ->  docs/model.md §Governor

    scripts/cite-model.py [PATH...]     (default: the whole tree)

A section title may be wrapped over comment lines (' * ', '//'); a bare
MODEL.md becomes docs/model.md. Prints every file it changed; leaves
CHANGELOG.md (history) and itself alone. tests/test_docs fails on any
citation left or any §Name the note does not have."""
import os
import re
import sys

OLD = "MODEL" + ".md"  # spelt apart so that this file is not rewritten itself

# Old section titles (as the old note named them) -> docs/model.md sections.
SECTIONS = [
    ("Frames and symbols", "Frames"),
    ("Vehicle", "Vehicle"),
    ("Pose on terrain", "Pose"),
    ("Path and grid conventions", "Path"),
    ("Planar projections", "Planes"),
    ("From forces to half-planes", "Half-planes"),
    ("Closed-form cases every implementation must reproduce", "Closed forms"),
    ("Closed-form cases", "Closed forms"),
    ("Finite wheels", "Wheels"),
    ("The governor: a speed cap that can always be honoured", "Governor"),
    ("The governor", "Governor"),
]
SELF = os.path.abspath(__file__)
GAP = r"(?:[ \t]*\n[ \t]*(?:\*|//|#|;)?[ \t]*|[ \t]+)"  # a space, or a wrapped comment line


def title_re(title):
    return GAP.join(re.escape(w) for w in title.split(" "))


def rewrite(text):
    old = r"`?" + re.escape(OLD) + r"`?"
    q = r'(?:\\"|")'  # a quote, or an escaped one inside a C string
    for title, name in SECTIONS:
        t = q + title_re(title) + q
        sec = "docs/model.md \u00a7" + name
        # MODEL.md "T", MODEL.md ("T"), MODEL.md, "T"; then a second title
        # in the same citation: ..., "T2" -> ..., §N2
        text = re.sub(old + GAP + r"\(" + t + r"\)", sec, text)
        text = re.sub(old + r",?" + GAP + t, sec, text)
    for title, name in SECTIONS:
        text = re.sub(r"(\u00a7[A-Z][A-Za-z0-9-]*(?: forms)?(?:,| and))" + GAP + q + title_re(title) + q,
                      "\\1 \u00a7" + name, text)
    text = re.sub(old + r"(?:'s)? closed-form case (\d)", "docs/model.md \u00a7Closed forms, case \\1", text)
    text = re.sub(old + r" case (\d)", "docs/model.md \u00a7Closed forms, case \\1", text)
    text = re.sub(old + r" table", "docs/model.md \u00a7Planes", text)
    text = re.sub(old + r" eq\. 5", "docs/model.md \u00a7Frames (paper eq. 5)", text)
    text = re.sub(r"default vehicle of " + old, "default vehicle of docs/model.md \u00a7Vehicle", text)
    text = re.sub(old + r" default vehicle", "default vehicle of docs/model.md \u00a7Vehicle", text)
    return re.sub(old, "docs/model.md", text)


def files(paths):
    for p in paths:
        if os.path.isfile(p):
            yield p
            continue
        for root, dirs, names in os.walk(p):
            dirs[:] = [d for d in dirs if d not in (".git", "build")]
            for n in names:
                yield os.path.join(root, n)


def main(argv):
    for path in files(argv[1:] or ["."]):
        if os.path.basename(path) == "CHANGELOG.md" or os.path.abspath(path) == SELF:
            continue  # history: says what the old note was; this file names it
        try:
            with open(path, "rb") as f:
                raw = f.read()
        except OSError:
            continue
        if OLD.encode() not in raw:
            continue
        text = raw.decode("utf-8", "surrogateescape")
        new = rewrite(text)
        if new != text:
            with open(path, "wb") as f:
                f.write(new.encode("utf-8", "surrogateescape"))
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
