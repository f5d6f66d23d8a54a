#!/usr/bin/env python3
"""Subsets egui's two fonts to the characters the app can show (assets/fonts/).

    python3 -m venv /tmp/fontvenv && /tmp/fontvenv/bin/pip install fonttools
    /tmp/fontvenv/bin/python scripts/subset_fonts.py [FONT_DIR]

FONT_DIR holds the originals (epaint_default_fonts 0.37's fonts/ folder; found in
~/.cargo/registry/src by default). Glyph outlines, TrueType hinting (egui hints by
default), kerning and every layout feature are kept, so kept glyphs render exactly
as before; only characters outside the ranges below are dropped. Re-run it when
the app's text gains a character outside them (the UI tests panic on a missing
glyph, and tests in src/app/fonts.rs check the ranges).
"""

import glob
import os
import sys

from fontTools import subset
from fontTools.ttLib import TTFont

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "assets", "fonts")

RANGES = [
    (0x0020, 0x007E),  # ASCII
    (0x00A0, 0x00FF),  # Latin-1 Supplement
    (0x0100, 0x017F),  # Latin Extended-A
    (0x0370, 0x03FF),  # Greek and Coptic
    (0x2000, 0x206F),  # General Punctuation
    (0x2070, 0x209F),  # Superscripts and Subscripts
    (0x2190, 0x21FF),  # Arrows
    (0x2200, 0x22FF),  # Mathematical Operators
    (0x2300, 0x23FF),  # Miscellaneous Technical (floor and ceiling brackets)
    (0xFFFD, 0xFFFD),  # Replacement character
]

# (original file, output file, name suffix or None). The Ubuntu Font Licence (2c)
# asks a modified version that is not substantially changed to keep its name
# with "derivative X" appended.
FONTS = [
    ("Ubuntu-Light.ttf", "Ubuntu-Light-subset.ttf", " derivative chaplygin-sleigh"),
    ("Hack-Regular.ttf", "Hack-Regular-subset.ttf", None),
]


def app_characters():
    """Every non-ASCII character in the app's sources and assets."""
    found = set()
    root = os.path.join(HERE, "..")
    for pattern in ("src/**/*.rs", "assets/*.md", "assets/*.json"):
        for path in glob.glob(os.path.join(root, pattern), recursive=True):
            with open(path, encoding="utf-8") as f:
                found.update(ord(c) for c in f.read() if ord(c) > 0x7E)
    return found


def main():
    if len(sys.argv) > 1:
        src = sys.argv[1]
    else:
        src = sorted(glob.glob(os.path.expanduser("~/.cargo/registry/src/*/epaint_default_fonts-0.37.0/fonts")))[-1]
    unicodes = set(app_characters())
    for lo, hi in RANGES:
        unicodes.update(range(lo, hi + 1))
    options = subset.Options()
    options.layout_features = ["*"]
    options.layout_scripts = ["*"]
    options.name_IDs = ["*"]
    options.name_languages = ["*"]
    options.name_legacy = True
    options.notdef_outline = True  # the tofu egui draws is the primary font's .notdef
    options.hinting = True
    options.glyph_names = False
    for original, output, suffix in FONTS:
        font = TTFont(os.path.join(src, original))
        subsetter = subset.Subsetter(options)
        subsetter.populate(unicodes=unicodes)
        subsetter.subset(font)
        if suffix:
            for record in font["name"].names:
                if record.nameID in (1, 3, 4, 6, 16, 18):
                    text = record.toUnicode()
                    if record.nameID == 6:  # PostScript names have no spaces
                        text += suffix.replace(" ", "-")
                    else:
                        text += suffix
                    record.string = text
        font.save(os.path.join(OUT, output))
        print(output, os.path.getsize(os.path.join(OUT, output)), "bytes,", len(font.getGlyphOrder()), "glyphs")


if __name__ == "__main__":
    main()
