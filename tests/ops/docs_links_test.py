#!/usr/bin/env python3
"""The docs' links resolve: every relative link in README.md and docs/*.md points at a file or folder of the
checkout, and every #anchor at a heading of the Markdown file it points into (GitHub's heading ids).
Links inside code (fenced blocks and `spans`) and links with a scheme (https:, mailto:) are not checked.

    docs_links_test.py SOURCE_DIR

It first checks itself on a small tree with known good and broken links, then checks SOURCE_DIR. Exit
status 1 lists every broken link as FILE:LINE: LINK: why.
"""
import pathlib
import re
import sys
import tempfile

INLINE_LINK = re.compile(r'!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
REFERENCE_LINK = re.compile(r'^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+"[^"]*")?\s*$')
FENCE = re.compile(r'^\s{0,3}(```|~~~)')
HEADING = re.compile(r'^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$')
CODE_SPAN = re.compile(r'(`+)(.+?)\1')
SCHEME = re.compile(r'^[A-Za-z][A-Za-z0-9+.-]*:')


def prose_lines(text):
    """(line number, line) outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.splitlines(), 1):
        match = FENCE.match(line)
        if match:
            if fence is None:
                fence = match.group(1)
            elif match.group(1) == fence:
                fence = None
            continue
        if fence is None:
            yield number, line


def slug(heading):
    """GitHub's id for a heading: lower case, punctuation dropped (but - and _), spaces to -."""
    text = CODE_SPAN.sub(lambda m: m.group(2), heading)
    text = re.sub(r'\[([^\]]*)\]\([^)]*\)', r'\1', text)  # a link in a heading counts by its text
    text = re.sub(r'<[^>]+>', '', text).strip().lower()
    return ''.join(c for c in text if c.isalnum() or c in ' -_').replace(' ', '-')


def anchors(path, cache={}):
    if path not in cache:
        ids, seen = set(), {}
        for _, line in prose_lines(path.read_text(encoding='utf-8')):
            match = HEADING.match(line)
            if not match:
                continue
            base = slug(match.group(2))
            count = seen.get(base, 0)
            seen[base] = count + 1
            ids.add(base if count == 0 else f'{base}-{count}')
        cache[path] = ids
    return cache[path]


def links(path):
    for number, line in prose_lines(path.read_text(encoding='utf-8')):
        reference = REFERENCE_LINK.match(line)
        if reference:
            yield number, reference.group(1)
            continue
        for match in INLINE_LINK.finditer(CODE_SPAN.sub('', line)):
            yield number, match.group(1)


def broken_links(root):
    root = root.resolve()
    docs = [root / 'README.md'] + sorted((root / 'docs').glob('*.md'))
    problems = []
    for doc in docs:
        if not doc.is_file():
            problems.append(f'{doc.relative_to(root)}: missing')
            continue
        for number, target in links(doc):
            if SCHEME.match(target):
                continue
            where = f'{doc.relative_to(root)}:{number}: {target}'
            path_part, _, anchor = target.partition('#')
            dest = (doc.parent / path_part).resolve() if path_part else doc
            if root != dest and root not in dest.parents:
                problems.append(f'{where}: points outside the checkout')
            elif not dest.exists():
                problems.append(f'{where}: no such file')
            elif anchor and dest.suffix == '.md' and dest.is_file() and anchor not in anchors(dest):
                problems.append(f'{where}: no heading with the id "{anchor}" in {dest.relative_to(root)}')
    return problems


def self_test():
    """The checker finds exactly the broken links of a tree made for it."""
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / 'docs').mkdir()
        (root / 'tools').mkdir()
        (root / 'README.md').write_text(
            '# Front door\n'
            'See [a](docs/a.md), [its part](docs/a.md#the-part-two), [tools](tools), [top](#front-door),\n'
            'and [web](https://example.org/x.md). `[code](nowhere.md)` is code.\n'
            '```\n[fenced](nowhere.md)\n```\n'
            '[broken](docs/missing.md) and [bad anchor](docs/a.md#nope)\n'
            '[ref]: docs/gone.md\n', encoding='utf-8')
        (root / 'docs' / 'a.md').write_text(
            '# A\n## The `part`: two\n[back](../README.md#front-door) [out](../../outside.md) '
            '![picture](pic.png)\n', encoding='utf-8')
        found = broken_links(root)
        expected = [
            'README.md:7: docs/missing.md: no such file',
            'README.md:7: docs/a.md#nope: no heading with the id "nope" in docs/a.md',
            'README.md:8: docs/gone.md: no such file',
            'docs/a.md:3: ../../outside.md: points outside the checkout',
            'docs/a.md:3: pic.png: no such file',
        ]
        if found != expected:
            print('FAIL: the link checker itself is wrong')
            print('expected:', *expected, sep='\n  ')
            print('found:', *found, sep='\n  ')
            return False
    return True


def main():
    if len(sys.argv) != 2:
        print('usage: docs_links_test.py SOURCE_DIR', file=sys.stderr)
        return 2
    if not self_test():
        return 1
    problems = broken_links(pathlib.Path(sys.argv[1]))
    for problem in problems:
        print(f'FAIL: {problem}')
    if problems:
        print(f'{len(problems)} broken links in README.md and docs/*.md')
        return 1
    print('every relative link in README.md and docs/*.md resolves')
    return 0


if __name__ == '__main__':
    sys.exit(main())
