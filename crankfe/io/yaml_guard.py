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
MAX_NODES = 200_000  # nodes visited while building, aliases expanded
MAX_NUMBER_DIGITS = 40  # digits of a plain YAML integer (a float has 17 significant)

_INT_TAG = "tag:yaml.org,2002:int"


class YamlLimitError(ValueError):
    """A document over one of the limits; ``line`` is 1-based (0: unknown)."""

    def __init__(self, line: int, message: str) -> None:
        self.line = line
        super().__init__(message)


class _BoundedComposer(yaml.SafeLoader):
    """A SafeLoader whose composer refuses nesting deeper than :data:`MAX_DEPTH`."""

    _depth = 0

    def compose_node(self, parent, index):  # type: ignore[no-untyped-def]
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                mark = self.peek_event().start_mark
                raise YamlLimitError(mark.line + 1, f"nested deeper than {MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def compose(text: str) -> yaml.Node | None:
    """The node graph of ``text`` (one document), depth-bounded; YAML errors as PyYAML's."""
    loader = _BoundedComposer(text)
    try:
        return loader.get_single_node()
    finally:
        loader.dispose()


class Budget:
    """Counts the nodes a walk visits (aliases expanded) and its depth (alias cycles)."""

    def __init__(self) -> None:
        self.visited = 0

    def visit(self, node: yaml.Node, depth: int) -> None:
        """Account for one visit of ``node`` at ``depth``; raise :class:`YamlLimitError` if over."""
        self.visited += 1
        line = node.start_mark.line + 1
        if depth > MAX_DEPTH:
            raise YamlLimitError(line, f"nested deeper than {MAX_DEPTH} levels (an alias that "
                            "refers to itself?)")  # fmt: skip
        if self.visited > MAX_NODES:
            raise YamlLimitError(line, f"the aliases expand to more than {MAX_NODES} values")
        if isinstance(node, yaml.ScalarNode):
            _check_number(node, line)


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


def _check_number(node: yaml.ScalarNode, line: int) -> None:
    """Refuse an integer of more than :data:`MAX_NUMBER_DIGITS` digits before Python
    converts it (its time grows with the digits; beyond 4300 it raises ValueError)."""
    if node.tag == _INT_TAG:
        digits = sum(c.isdigit() for c in node.value)
        if digits > MAX_NUMBER_DIGITS:
            raise YamlLimitError(
                line, f"an integer of {digits} digits (at most {MAX_NUMBER_DIGITS})"
            )
