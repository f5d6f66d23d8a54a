"""Writes explore.ipynb from explore.py (cells split at `# %%`), so the two stay
one example: `python examples/make_notebook.py`. The tests check they agree."""

import pathlib
import sys

import nbformat

HERE = pathlib.Path(__file__).parent


def cells(text: str) -> list:
    out = []
    for chunk in text.split("# %%")[1:]:
        head, _, body = chunk.partition("\n")
        body = body.strip("\n")
        if head.strip() == "[markdown]":
            md = "\n".join(line[2:] if line.startswith("# ") else line.lstrip("#") for line in body.splitlines())
            out.append(nbformat.v4.new_markdown_cell(md))
        else:
            out.append(nbformat.v4.new_code_cell(body))
    return out


def notebook() -> nbformat.NotebookNode:
    nb = nbformat.v4.new_notebook()
    nb.cells = cells((HERE / "explore.py").read_text())
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    return nb


if __name__ == "__main__":
    nbformat.write(notebook(), HERE / "explore.ipynb")
    sys.exit(0)
