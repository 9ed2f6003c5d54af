"""mkdocs hook (mkdocs.yml ``hooks:``): links from a page to a file of the repository outside
``docs/`` -- a case file, CHANGELOG.md -- work on the forge as they are written; the built site
does not hold those files, so there the link becomes the file's path as code.  A link to a
repository file that does not exist is left alone, so ``mkdocs build --strict`` still fails on it.
"""
from __future__ import annotations

import re
from pathlib import Path

LINK = re.compile(r"(?<!!)\[([^\]\n]+)\]\(([^)\s#]+)(#[^)\s]*)?\)")
FENCE = re.compile(r"^\s*(```|~~~)")


def repository_link(text: str, target: str, page_folder: Path, docs: Path, root: Path) -> str | None:
    """What the link ``[text](target)`` of a page in ``page_folder`` becomes on the site: None to
    keep it (a page or figure of the site, an address, a missing file), else the path as code."""
    if "://" in target or target.startswith(("mailto:", "/")):
        return None
    path = (page_folder / target).resolve()
    if path.is_relative_to(docs) or not path.is_relative_to(root) or not path.exists():
        return None
    name = path.relative_to(root).as_posix()
    return f"`{name}`" if text.strip("`") == name else f"{text} (`{name}`)"


def rewrite(markdown: str, page_folder: Path, docs: Path, root: Path) -> str:
    """``markdown`` with its links to repository files outside ``docs`` rewritten (not inside code fences)."""
    out, fenced = [], False
    for line in markdown.splitlines(keepends=True):
        if FENCE.match(line):
            fenced = not fenced
        if not fenced:
            line = LINK.sub(lambda m: repository_link(m.group(1), m.group(2), page_folder, docs, root) or m.group(0), line)
        out.append(line)
    return "".join(out)


def on_page_markdown(markdown, page, config, files):
    docs = Path(config["docs_dir"]).resolve()
    root = Path(config["config_file_path"]).resolve().parent
    return rewrite(markdown, (docs / page.file.src_uri).parent, docs, root)
