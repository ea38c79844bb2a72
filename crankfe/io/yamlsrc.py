"""YAML with a line number for every key: the source map behind one-line error messages."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import CaseError
from .sidefile import check_regular
from .yaml_guard import Budget, YamlLimitError, compose, merged_size

__all__ = ["KeyPath", "Source", "load_source"]

KeyPath = tuple[str | int, ...]
MAX_YAML_BYTES = 16 * 1024**2  # a case file is a few kB


@dataclass(frozen=True)
class Source:
    """A parsed YAML file: its text, plain data, the 1-based line of every key path and
    the character span [start, end) in ``text`` of every scalar value."""

    file: str
    text: str
    data: Any
    lines: dict[KeyPath, int]
    spans: dict[KeyPath, tuple[int, int]] = field(default_factory=dict)

    def line_of(self, path: KeyPath) -> int:
        """Line of ``path``, or of its nearest ancestor that has one."""
        for n in range(len(path), -1, -1):
            if path[:n] in self.lines:
                return self.lines[path[:n]]
        return 1

    def display(self, path: KeyPath) -> str:
        """``crankfe.webs.overrides.3.width``; list indices print as ``mounts[0]``."""
        out, node = "", self.data
        for part in path:
            if isinstance(node, list) and isinstance(part, int):
                out += f"[{part}]"
                node = node[part] if 0 <= part < len(node) else None
            else:
                out += ("." if out else "") + str(part)
                node = node.get(part) if isinstance(node, dict) else None
        return out or "(document)"

    def error(self, path: KeyPath, message: str) -> CaseError:
        """A :class:`CaseError` pointing at ``path``."""
        return CaseError(self.file, self.line_of(path), self.display(path), message)


class _Builder:
    """Walks a composed YAML node tree into plain data, recording key lines."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.lines: dict[KeyPath, int] = {}
        self.spans: dict[KeyPath, tuple[int, int]] = {}
        self.constructor = yaml.SafeLoader("")
        self.budget = Budget()

    def build(self, node: yaml.Node, path: KeyPath) -> Any:
        self.budget.visit(node, path)  # aliases expand here: count and bound them
        if isinstance(node, yaml.MappingNode):
            return self._mapping(node, path)
        if isinstance(node, yaml.SequenceNode):
            out = []
            for i, item in enumerate(node.value):
                self.lines.setdefault((*path, i), item.start_mark.line + 1)
                out.append(self.build(item, (*path, i)))
            return out
        self.spans[path] = (node.start_mark.index, node.end_mark.index)
        return self.constructor.construct_object(node, deep=True)

    def _mapping(self, node: yaml.MappingNode, path: KeyPath) -> dict[Any, Any]:
        explicit: set[Any] = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self._key(key_node)
            if key in explicit:
                where = ".".join(str(p) for p in (*path, key))
                raise CaseError(self.file, key_node.start_mark.line + 1, where, "duplicate key")
            explicit.add(key)
        merged_size(node, node.start_mark.line + 1)  # bounded before flattening
        self.constructor.flatten_mapping(node)  # YAML merge keys (<<: *anchor) come first
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = self._key(key_node)
            here = (*path, key)  # (mypy reads d[(*a, b)] as Python 3.11's d[*a, b])
            self.lines[here] = key_node.start_mark.line + 1
            out[key] = self.build(value_node, here)
        return out

    def _key(self, node: yaml.Node) -> Any:
        if not isinstance(node, yaml.ScalarNode):
            raise CaseError(self.file, node.start_mark.line + 1, "(yaml)", "a key must be a scalar")
        self.budget.visit(node, ())
        key = self.constructor.construct_object(node)
        return node.value if isinstance(key, (float, bool)) or key is None else key


def _shown(root: yaml.Node, path: tuple[object, ...]) -> str:
    """``path`` displayed as :meth:`Source.display` does, from the node tree."""
    out = ""
    node: yaml.Node | None = root
    for part in path:
        if isinstance(node, yaml.SequenceNode) and isinstance(part, int):
            out += f"[{part}]"
            node = node.value[part] if 0 <= part < len(node.value) else None
        else:
            out += ("." if out else "") + str(part)
            pairs = node.value if isinstance(node, yaml.MappingNode) else []
            node = next((v for k, v in pairs if k.value == str(part)), None)
    return out or "(document)"


def load_source(path: str | Path) -> Source:
    """Read and parse a YAML file; every failure is a one-line :class:`CaseError`."""
    file = str(path)
    try:
        check_regular(Path(path), MAX_YAML_BYTES)
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError(file, 0, "(file)", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(file, 0, "(file)", f"cannot read: {exc}") from None
    try:
        root = compose(text)
    except YamlLimitError as exc:
        raise CaseError(file, exc.line, "(yaml)", str(exc)) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 0
        raise CaseError(file, line, "(yaml)", f"not valid YAML: {exc.problem or exc}") from None
    except yaml.YAMLError as exc:
        raise CaseError(file, 0, "(yaml)", f"not valid YAML: {exc}") from None
    if root is None:
        raise CaseError(file, 0, "(document)", "the file is empty")
    if not isinstance(root, yaml.MappingNode):
        raise CaseError(
            file,
            root.start_mark.line + 1,
            "(document)",
            "a case file must be a YAML mapping of keys (key: value)",
        )
    builder = _Builder(file)
    try:
        data = builder.build(root, ())
    except YamlLimitError as exc:
        key = _shown(root, exc.path) if exc.path else "(yaml)"
        raise CaseError(file, exc.line, key, str(exc)) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 0
        raise CaseError(file, line, "(yaml)", f"not valid YAML: {exc.problem or exc}") from None
    return Source(file, text, data, builder.lines, builder.spans)
