"""Bounded YAML: composing and walking a document with limits on nesting depth, alias
expansion and scalar size, so that a small hostile file cannot exhaust memory or the
stack ("billion laughs", self-referencing aliases, 1000-deep nesting, huge integers).

The node graph PyYAML composes shares aliased nodes; a walk that copies them (as
:class:`crankfe.io.yamlsrc._Builder` does) visits a shared node once per reference, so
the number of visits — not the file size — is bounded, while composing is bounded in
depth.  A case file has a few hundred nodes and a nesting depth below 10.
"""

from __future__ import annotations

import yaml

__all__ = [
    "MAX_DEPTH",
    "MAX_NODES",
    "MAX_NUMBER_DIGITS",
    "Budget",
    "YamlLimitError",
    "compose",
    "merged_size",
]

MAX_DEPTH = 64  # nesting of mappings and sequences
MAX_NODES = 50_000  # nodes visited while building, aliases expanded (a case: ~300)
MAX_NUMBER_DIGITS = 40  # digits of a plain YAML integer (a float has 17 significant)

_INT_TAG = "tag:yaml.org,2002:int"
_PLAIN: dict[type[yaml.Node], tuple[str, ...]] = {
    yaml.MappingNode: ("tag:yaml.org,2002:map",),
    yaml.SequenceNode: ("tag:yaml.org,2002:seq",),
}  # collections: plain mappings and lists only (no !!python/…, !!omap, !!set, !custom)


class YamlLimitError(ValueError):
    """A document over one of the limits (or indented with a tab); ``line`` is 1-based
    (0: unknown)."""

    def __init__(self, line: int, message: str, path: tuple[object, ...] | None = None) -> None:
        self.line = line
        self.path = path  # the key path, when known
        super().__init__(message)


class _BoundedComposer(yaml.SafeLoader):
    """A SafeLoader whose composer refuses nesting deeper than :data:`MAX_DEPTH`."""

    _depth = 0

    def compose_node(self, parent: yaml.Node | None, index: int) -> yaml.Node | None:
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                mark = self.peek_event().start_mark
                raise YamlLimitError(mark.line + 1, f"nested deeper than {MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _check_depth(text: str, loader: type) -> None:
    """Refuse nesting deeper than :data:`MAX_DEPTH` from the event stream (libyaml's C
    composer, used next, recurses without a Python-level bound)."""
    depth = 0
    for event in yaml.parse(text, Loader=loader):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                mark = event.start_mark  # set on every event the parser yields
                raise YamlLimitError(mark.line + 1 if mark is not None else 0,
                                     f"nested deeper than {MAX_DEPTH} levels")  # fmt: skip
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1


def compose(text: str) -> yaml.Node | None:
    """The node graph of ``text`` (one document), depth-bounded; YAML errors as PyYAML's,
    but a tab in the indentation is a :class:`YamlLimitError` saying "tab".

    With libyaml (``yaml.CSafeLoader``, ~20× faster) the depth is checked on the event
    stream first; without it the pure-Python composer counts depth as it recurses."""
    try:
        return _compose(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        tab = _tab_problem(text, mark.line if mark is not None else -1)
        if tab is not None:
            raise tab from None
        raise


def _compose(text: str) -> yaml.Node | None:
    fast = getattr(yaml, "CSafeLoader", None)
    if fast is not None:
        _check_depth(text, fast)
        return yaml.compose(text, Loader=fast)
    loader = _BoundedComposer(text)
    try:
        return loader.get_single_node()
    finally:
        loader.dispose()


def _tab_problem(text: str, line: int) -> YamlLimitError | None:
    """A YAML error at 0-based ``line`` whose indentation holds a tab: said as such
    (libyaml says only "found character that cannot start any token")."""
    lines = text.split("\n")
    if not 0 <= line < len(lines):
        return None
    row = lines[line]
    indent = row[: len(row) - len(row.lstrip(" \t"))]
    if "\t" not in indent:
        return None
    column = indent.index("\t") + 1
    return YamlLimitError(line + 1, f"a tab in the indentation (column {column}): YAML "
                          "indents with spaces only; replace the tab by spaces")  # fmt: skip


class Budget:
    """Counts the nodes a walk visits (aliases expanded) and its depth (alias cycles)."""

    def __init__(self) -> None:
        self.visited = 0

    def visit(self, node: yaml.Node, path: tuple[object, ...]) -> None:
        """Account for one visit of ``node`` at ``path``; raise :class:`YamlLimitError` if over."""
        self.visited += 1
        line, depth = node.start_mark.line + 1, len(path)
        if node.tag not in _PLAIN.get(type(node), (node.tag,)):
            raise YamlLimitError(line, f"the tag {node.tag!r} is not allowed in a case file")
        if depth > MAX_DEPTH:
            raise YamlLimitError(line, f"nested deeper than {MAX_DEPTH} levels (an alias that "
                            "refers to itself?)")  # fmt: skip
        if self.visited > MAX_NODES:
            raise YamlLimitError(line, f"the aliases expand to more than {MAX_NODES} values")
        if isinstance(node, yaml.ScalarNode):
            _check_number(node, line, path)


def merged_size(node: yaml.MappingNode, line: int, memo: dict[int, int] | None = None) -> int:
    """Key-value pairs of ``node`` once its merge keys (``<<: *a``) are flattened, counted
    before PyYAML's ``flatten_mapping`` copies them (nested merges multiply)."""
    memo = {} if memo is None else memo
    if id(node) in memo:
        return memo[id(node)]
    memo[id(node)] = MAX_NODES + 1  # a merge cycle counts as too many
    total = 0
    for key, value in node.value:
        if key.tag != "tag:yaml.org,2002:merge":
            total += 1
            continue
        items = value.value if isinstance(value, yaml.SequenceNode) else [value]
        total += sum(merged_size(v, line, memo) for v in items if isinstance(v, yaml.MappingNode))
        if total > MAX_NODES:
            raise YamlLimitError(
                line, f"the merge keys (<<) expand to more than {MAX_NODES} values"
            )
    memo[id(node)] = total
    return total


def _check_number(node: yaml.ScalarNode, line: int, path: tuple[object, ...]) -> None:
    """Refuse an integer of more than :data:`MAX_NUMBER_DIGITS` digits before Python
    converts it (its time grows with the digits; beyond 4300 it raises ValueError)."""
    if node.tag == _INT_TAG:
        digits = sum(c.isdigit() for c in node.value)
        if digits > MAX_NUMBER_DIGITS:
            raise YamlLimitError(
                line, f"an integer of {digits} digits (at most {MAX_NUMBER_DIGITS})", path
            )
